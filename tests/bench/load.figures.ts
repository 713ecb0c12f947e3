// The "surface" section: a 1M-triangle organ loaded cold (each in a fresh node process) by
// Surface.fromBytes (WASM) and by the three.js stack, the native load, peak memory per
// triangle; then closest points and ray casts, ours against MeshBVH's on the same inputs.
import { execFileSync } from "node:child_process";
import { fileURLToPath } from "node:url";
import * as THREE from "three";
import { beforeAll, describe, expect, it } from "vitest";
import { initNode, Surface } from "../../web/src/core/node.js";
import { native, SPHERE_PATH, sphereBytes, threeStack, timeMs } from "./core-fixture.js";
import { recordResults } from "./results.js";

const COLD = fileURLToPath(new URL("./load-cold.mjs", import.meta.url));
const QUERIES = 2000;
const ROUNDS = 3;

/** The least disturbed of `ROUNDS` runs. */
const bestMs = (run: () => void) => Math.min(...Array.from({ length: ROUNDS }, () => timeMs(run)));

function cold(which: "ours" | "three"): { triangles: number; loadMs: number; peakBytes?: number } {
  return JSON.parse(execFileSync(process.execPath, [COLD, which, SPHERE_PATH], { encoding: "utf8" }));
}

/** Deterministic points in a box (exact integer LCG). */
function pointsIn(min: number[], max: number[], count: number, seed = 11): Float64Array {
  let s = seed;
  const next = () => (s = (Math.imul(s, 1103515245) + 12345) >>> 1) / 2 ** 31;
  return Float64Array.from({ length: 3 * count }, (_, i) => min[i % 3] + next() * (max[i % 3] - min[i % 3]));
}

beforeAll(initNode);

describe("surface figures", () => {
  it("loads cold against the three.js stack, then answers queries against MeshBVH", async () => {
    // Alternating fresh processes, best of ROUNDS each: the machine is shared, and a
    // disturbed round should not decide the ratio.
    const runs = Array.from({ length: ROUNDS }, () => [cold("ours"), cold("three")] as const);
    const best = (k: 0 | 1) => runs.map((r) => r[k]).reduce((a, b) => (b.loadMs < a.loadMs ? b : a));
    const [ours, three] = [best(0), best(1)];
    const figures = native();
    expect(ours.triangles).toBe(figures.triangles);

    const surface = Surface.fromBytes(sphereBytes());
    const { bbox } = surface.info();
    const { bvh } = await threeStack(sphereBytes());
    const points = pointsIn(bbox.min, bbox.max, QUERIES);
    const closestOursMs = bestMs(() => surface.closestPoints(points));
    const target = { point: new THREE.Vector3(), distance: 0, faceIndex: 0 };
    const p = new THREE.Vector3();
    const closestBvhMs = bestMs(() => {
      for (let i = 0; i < QUERIES; i++) bvh.closestPointToPoint(p.fromArray(points, 3 * i), target);
    });
    // Rays from each point through the centre: every one hits.
    const centre = bbox.min.map((m, k) => (m + bbox.max[k]) / 2);
    const rays = new Float64Array(6 * QUERIES);
    for (let i = 0; i < QUERIES; i++) {
      for (let k = 0; k < 3; k++) {
        rays[6 * i + k] = points[3 * i + k];
        rays[6 * i + 3 + k] = centre[k] - points[3 * i + k];
      }
    }
    let hitsOurs = 0;
    const raycastOursMs = bestMs(() => {
      const hits = surface.rayCasts(rays);
      hitsOurs = 0;
      for (let i = 0; i < QUERIES; i++) if (!Number.isNaN(hits[4 * i])) hitsOurs++;
    });
    const ray = new THREE.Ray();
    let hitsBvh = 0;
    const raycastBvhMs = bestMs(() => {
      hitsBvh = 0;
      for (let i = 0; i < QUERIES; i++) {
        ray.origin.fromArray(rays, 6 * i);
        ray.direction.fromArray(rays, 6 * i + 3).normalize();
        if (bvh.raycastFirst(ray, THREE.DoubleSide)) hitsBvh++;
      }
    });
    surface.free();
    expect(hitsOurs).toBe(QUERIES);
    expect(hitsBvh).toBe(QUERIES);

    const qps = (ms: number) => Math.round(QUERIES / (ms / 1000));
    const surfaceFigures = {
      triangles: ours.triangles,
      oursColdMs: Math.round(ours.loadMs),
      threeColdMs: Math.round(three.loadMs),
      speedup: +(three.loadMs / ours.loadMs).toFixed(2),
      nativeMs: Math.round(figures.nativeMs),
      nativeSpeedup: +(three.loadMs / figures.nativeMs).toFixed(2),
      bytesPerTriangle: Math.round((ours.peakBytes ?? 0) / ours.triangles),
      closestOursQps: qps(closestOursMs),
      closestBvhQps: qps(closestBvhMs),
      closestSpeedup: +(closestBvhMs / closestOursMs).toFixed(2),
      raycastOursQps: qps(raycastOursMs),
      raycastBvhQps: qps(raycastBvhMs),
      raycastSpeedup: +(raycastBvhMs / raycastOursMs).toFixed(2),
      nativeParseMs: Math.round(figures.parseMs),
      nativeBuildMs: Math.round(figures.buildMs),
      nativeClosestQps: figures.closestQps,
      nativeRaycastQps: figures.raycastQps,
    };
    recordResults("surface", surfaceFigures);
    console.table(surfaceFigures);
  });
});
