// The "surface" section: a 1M-triangle organ loaded cold (each in a fresh node process) by
// Surface.fromBytes (WASM) and by the three.js stack, the native load, peak memory per
// triangle; then closest points and ray casts, ours against MeshBVH's on the same inputs.
import { execFileSync } from "node:child_process";
import { fileURLToPath } from "node:url";
import * as THREE from "three";
import { beforeAll, describe, expect, it } from "vitest";
import type { MeshBVH } from "three-mesh-bvh";
import { initNode, Surface } from "../../web/src/core/node.js";
import { f64File, native, nativeRun, SPHERE_PATH, sphereBytes, threeStack } from "./core-fixture.js";
import { timeMs } from "./timing.js";
import { recordResults } from "./results.js";
import { lcg } from "../random.js";

const COLD = fileURLToPath(new URL("./load-cold.mjs", import.meta.url));
const QUERIES = 2000;
const ROUNDS = 3;

const QUERY_ROUNDS = 15;

/**
 * The least disturbed run of each side over `QUERY_ROUNDS` rounds that alternate them (ours,
 * then MeshBVH's), after one untimed run of each: both warmed up (MeshBVH's JS optimized by
 * the JIT, our WASM tiered up), or the ratio measures the JIT. Alternating, a slow spell of
 * the shared machine falls on both sides alike (in blocks it fell on one: ratios swung 2x).
 */
function bestMsSideBySide(ours: () => void, theirs: () => void): { ours: number; theirs: number } {
  ours();
  theirs();
  const best = { ours: Infinity, theirs: Infinity };
  for (let round = 0; round < QUERY_ROUNDS; round++) {
    best.ours = Math.min(best.ours, timeMs(ours));
    best.theirs = Math.min(best.theirs, timeMs(theirs));
  }
  return best;
}

/** `count` queries in `ms` milliseconds, as queries a second. */
function perSecond(count: number, ms: number): number {
  return Math.round(count / (ms / 1000));
}

/**
 * Each side's best of `QUERY_ROUNDS` rounds in a row, the same batch again and again: all of
 * it in cache. Not the figure (nothing asks the same batch twice): beside the alternating
 * one, it shows how much of a side's time was cache misses, which on a shared host grow with
 * every millisecond the batch waits (README, Performance), so that a fall in a ratio can be
 * told from a change in the code.
 */
function bestMsInARow(run: () => void): number {
  let best = Infinity;
  for (let round = 0; round < QUERY_ROUNDS; round++) best = Math.min(best, timeMs(run));
  return best;
}

/** The native bench's query rates (`--queries-only`: the same queries as here, one batch each, best of 15). */
interface NativeQueries {
  closestQps: number;
  raycastQps: number;
}

/** The native bench's one cold load (`--load-only`), in ms. */
interface NativeLoad {
  triangles: number;
  parseMs: number;
  buildMs: number;
  nativeMs: number;
}

function cold(which: "ours" | "three"): { triangles: number; loadMs: number; initMs?: number; peakBytes?: number } {
  return JSON.parse(execFileSync(process.execPath, [COLD, which, SPHERE_PATH], { encoding: "utf8" }));
}

/** Picks timed against three.js's Raycaster on the drawn mesh (no BVH: every triangle tested). */
const PICKS = 10;

/**
 * Ms a pick, one ray a call: `Surface.rayCast` (what the stage asks on every pointer move)
 * against `Raycaster.intersectObject` on a Mesh of the same geometry, which the stage used
 * before (each side best of 3 alternating rounds; both hit every ray).
 */
function pickMs(surface: Surface, geometry: THREE.BufferGeometry, rays: Float64Array): { ours: number; mesh: number } {
  const mesh = new THREE.Mesh(geometry, new THREE.MeshBasicMaterial({ side: THREE.DoubleSide }));
  const raycaster = new THREE.Raycaster();
  const at = (i: number) => Array.from(rays.subarray(6 * i, 6 * i + 6));
  let hits = 0;
  const ours = () => {
    for (let i = 0; i < PICKS; i++) {
      const r = at(i);
      if (surface.rayCast([r[0], r[1], r[2]], [r[3], r[4], r[5]])) hits++;
    }
  };
  const theirs = () => {
    for (let i = 0; i < PICKS; i++) {
      raycaster.ray.origin.fromArray(rays, 6 * i);
      raycaster.ray.direction.fromArray(rays, 6 * i + 3).normalize();
      if (raycaster.intersectObject(mesh, false).length > 0) hits++;
    }
  };
  const best = { ours: Infinity, mesh: Infinity };
  for (let round = 0; round < 3; round++) {
    // Ours is far too quick to time once: a thousand passes a round.
    best.ours = Math.min(best.ours, timeMs(() => Array.from({ length: 1000 }, ours)) / 1000);
    best.mesh = Math.min(best.mesh, timeMs(theirs));
  }
  expect(hits).toBe(3 * 1001 * PICKS);
  return { ours: best.ours / PICKS, mesh: best.mesh / PICKS };
}

/** Deterministic points in a box. */
function pointsIn(min: number[], max: number[], count: number, seed = 11): Float64Array {
  const next = lcg(seed);
  return Float64Array.from({ length: 3 * count }, (_, i) => min[i % 3] + next() * (max[i % 3] - min[i % 3]));
}

/**
 * Closest points a second, ours and MeshBVH's, side by side; `inARow`: also each side's in a row
 * (`bestMsInARow`). Ours answer what `closestPointToPoint` does, the point (its distance and face
 * are at hand in both), unless `normals`: then with the smooth normal there as well.
 */
function closestQps(surface: Surface, bvh: MeshBVH, points: Float64Array, { inARow = false, normals = false } = {}) {
  const count = points.length / 3;
  const target = { point: new THREE.Vector3(), distance: 0, faceIndex: 0 };
  const p = new THREE.Vector3();
  const ours = () => surface.closestPoints(points, { normals });
  const theirs = () => {
    for (let i = 0; i < count; i++) bvh.closestPointToPoint(p.fromArray(points, 3 * i), target);
  };
  const ms = bestMsSideBySide(ours, theirs);
  const rate = (spent: number) => perSecond(count, spent);
  const row = inARow ? { oursInARow: rate(bestMsInARow(ours)), bvhInARow: rate(bestMsInARow(theirs)) } : {};
  return { ours: rate(ms.ours), bvh: rate(ms.theirs), ...row };
}

beforeAll(initNode);

describe("surface figures", () => {
  it("loads cold against the three.js stack, then answers queries against MeshBVH", async () => {
    // Alternating fresh processes (WASM, three.js, native), best of ROUNDS each: the machine
    // is shared, and a disturbed round should not decide the ratio.
    const runs = Array.from(
      { length: ROUNDS },
      () => [cold("ours"), cold("three"), nativeRun<NativeLoad>("--load-only")] as const,
    );
    const best = (k: 0 | 1) => runs.map((r) => r[k]).reduce((a, b) => (b.loadMs < a.loadMs ? b : a));
    const [ours, three] = [best(0), best(1)];
    const nativeLoad = runs.map((r) => r[2]).reduce((a, b) => (b.nativeMs < a.nativeMs ? b : a));
    const figures = native();
    expect(ours.triangles).toBe(figures.triangles);
    expect(nativeLoad.triangles).toBe(figures.triangles);

    const surface = Surface.fromBytes(sphereBytes());
    const { bbox } = surface.info();
    const { geometry, bvh } = await threeStack(sphereBytes());
    // The native bench's own queries (bench.rs writes them), so that ours in WASM, MeshBVH's
    // and the native ones answer the very same. Closest points where they are asked for (a
    // cut, a tool tip, a drop): near the surface, a random point of a random face moved by
    // up to ±2% of the model's size per axis. Points spread through the box are a second
    // figure: inside a closed organ they are far from every face at once, the worst case.
    const nearPoints = f64File("closest.f64");
    expect(nearPoints.length).toBe(3 * QUERIES);
    // The native queries take turns with ours (a fresh native process before, between and
    // after ours; the best of its three), so that their ratio is measured side by side.
    const nativeQueries = [nativeRun<NativeQueries>("--queries-only")];
    const near = closestQps(surface, bvh, nearPoints, { inARow: true });
    const nearWithNormals = closestQps(surface, bvh, nearPoints, { normals: true });
    nativeQueries.push(nativeRun<NativeQueries>("--queries-only"));
    const spread = closestQps(surface, bvh, pointsIn(bbox.min, bbox.max, QUERIES));
    // Picking rays: from one model size outside, along the outward direction from the
    // centre, aimed at a random point of a random face (so every ray hits).
    const rays = f64File("rays.f64");
    expect(rays.length).toBe(6 * QUERIES);
    let [hitsOurs, hitsBvh] = [0, 0];
    const ray = new THREE.Ray();
    const castOurs = () => {
      const hits = surface.rayCasts(rays);
      hitsOurs = 0;
      for (let i = 0; i < QUERIES; i++) if (!Number.isNaN(hits[4 * i])) hitsOurs++;
    };
    const castBvh = () => {
      hitsBvh = 0;
      for (let i = 0; i < QUERIES; i++) {
        ray.origin.fromArray(rays, 6 * i);
        ray.direction.fromArray(rays, 6 * i + 3).normalize();
        if (bvh.raycastFirst(ray, THREE.DoubleSide)) hitsBvh++;
      }
    };
    const raycastMs = bestMsSideBySide(castOurs, castBvh);
    const raycastInARowMs = { ours: bestMsInARow(castOurs), theirs: bestMsInARow(castBvh) };
    nativeQueries.push(nativeRun<NativeQueries>("--queries-only"));
    const nativeClosestQps = Math.max(...nativeQueries.map((q) => q.closestQps));
    const nativeRaycastQps = Math.max(...nativeQueries.map((q) => q.raycastQps));
    const pick = pickMs(surface, geometry, rays);
    surface.free();
    expect(hitsOurs).toBe(QUERIES);
    expect(hitsBvh).toBe(QUERIES);

    const qps = (ms: number) => perSecond(QUERIES, ms);
    const surfaceFigures = {
      triangles: ours.triangles,
      oursColdMs: Math.round(ours.loadMs),
      threeColdMs: Math.round(three.loadMs),
      speedup: +(three.loadMs / ours.loadMs).toFixed(2),
      nativeMs: Math.round(nativeLoad.nativeMs),
      nativeSpeedup: +(three.loadMs / nativeLoad.nativeMs).toFixed(2),
      bytesPerTriangle: Math.round((ours.peakBytes ?? 0) / ours.triangles),
      oursInitMs: Math.round(ours.initMs ?? 0),
      closestOursQps: near.ours,
      closestBvhQps: near.bvh,
      closestSpeedup: +(near.ours / near.bvh).toFixed(2),
      // The same batch in a row, each side alone (all in cache): see `bestMsInARow`.
      closestOursInARowQps: near.oursInARow,
      closestBvhInARowQps: near.bvhInARow,
      closestPoints:
        "near the surface: a random point of a random face, each coordinate moved by up to ±2% of the model size; the point, as closestPointToPoint answers",
      // The same, ours with the smooth normal at each point too (which MeshBVH does not give).
      closestWithNormalsOursQps: nearWithNormals.ours,
      closestWithNormalsBvhQps: nearWithNormals.bvh,
      closestWithNormalsSpeedup: +(nearWithNormals.ours / nearWithNormals.bvh).toFixed(2),
      closestInBoxOursQps: spread.ours,
      closestInBoxBvhQps: spread.bvh,
      closestInBoxSpeedup: +(spread.ours / spread.bvh).toFixed(2),
      raycastRays: "picking: from one model size outside, toward a random point of a random face",
      raycastOursQps: qps(raycastMs.ours),
      raycastBvhQps: qps(raycastMs.theirs),
      raycastSpeedup: +(raycastMs.theirs / raycastMs.ours).toFixed(2),
      raycastOursInARowQps: qps(raycastInARowMs.ours),
      raycastBvhInARowQps: qps(raycastInARowMs.theirs),
      pickRays: `one ray a call, as a click or pointer move asks (the first ${PICKS} picking rays)`,
      pickOursMs: +pick.ours.toFixed(4),
      pickMeshMs: +pick.mesh.toFixed(1),
      pickSpeedup: Math.round(pick.mesh / pick.ours),
      // The native bench's own load, best of its 3 rounds in one process (after the first,
      // the allocator reuses memory the last round freed: not cold).
      nativeInProcessMs: Math.round(figures.nativeMs),
      nativeParseMs: Math.round(nativeLoad.parseMs),
      nativeBuildMs: Math.round(nativeLoad.buildMs),
      // The same queries natively, one batch each as here, best of as many rounds, in a
      // process of their own (no MeshBVH between its rounds to take the caches: not a ratio).
      nativeClosestQps: Math.round(nativeClosestQps),
      nativeRaycastQps: Math.round(nativeRaycastQps),
    };
    recordResults("surface", surfaceFigures);
    console.table(surfaceFigures);
  });
});
