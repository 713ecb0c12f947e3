// Closest points and ray casts through the BVH find what testing every face finds, on the
// default organ (a real CT liver): the core's pruning (in WASM, two boxes of a pair tested in
// the lanes of one SIMD vector) never drops the box that holds the answer. The reference is
// three.js's own Triangle and Ray geometry, face by face.
import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import * as THREE from "three";
import { afterAll, beforeAll, describe, expect, it } from "vitest";
import { initNode, Surface } from "../../web/src/core/node.js";
import { lcg } from "../random.js";

const ORGAN = fileURLToPath(new URL("../../public/organ.glb", import.meta.url));
const QUERIES = 120;

/** The default organ, and its faces as three.js triangles (the reference every query is checked against). */
function loadOrgan() {
  const surface = Surface.fromBytes(readFileSync(ORGAN));
  const { positions, indices } = surface.mesh();
  const corner = (f: number, c: number) => new THREE.Vector3().fromArray(positions, 3 * indices[3 * f + c]);
  const triangles = Array.from(
    { length: indices.length / 3 },
    (_, f) => new THREE.Triangle(corner(f, 0), corner(f, 1), corner(f, 2)),
  );
  const box = new THREE.Box3().setFromArray(positions);
  return { surface, triangles, box, size: box.getSize(new THREE.Vector3()).length() };
}

/** A random point of a random face. */
function onSurface(triangles: THREE.Triangle[], next: () => number): THREE.Vector3 {
  const t = triangles[Math.floor(next() * triangles.length)];
  let [u, v] = [next(), next()];
  if (u + v > 1) [u, v] = [1 - u, 1 - v];
  return new THREE.Vector3()
    .addScaledVector(t.a, 1 - u - v)
    .addScaledVector(t.b, u)
    .addScaledVector(t.c, v);
}

let organ: ReturnType<typeof loadOrgan>;

beforeAll(async () => {
  await initNode();
  organ = loadOrgan();
});

afterAll(() => organ?.surface.free());

describe("queries against every face", () => {
  it("closestPoints finds the nearest face's distance, near the surface and anywhere in the box", () => {
    const { surface, triangles, box, size } = organ;
    const next = lcg(7);
    const points: THREE.Vector3[] = [];
    for (let i = 0; i < QUERIES; i++) {
      const p = onSurface(triangles, next);
      points.push(p.add(new THREE.Vector3(next() - 0.5, next() - 0.5, next() - 0.5).multiplyScalar(0.04 * size)));
    }
    const span = box.getSize(new THREE.Vector3());
    for (let i = 0; i < QUERIES / 4; i++) {
      points.push(new THREE.Vector3(next(), next(), next()).multiply(span).add(box.min));
    }
    const asked = new Float64Array(points.flatMap((p) => p.toArray()));
    const answers = surface.closestPoints(asked);
    // Without normals: the same points, three numbers each (only the snap to an edge or
    // vertex within 1e-9 of a face can move one, by as little).
    const positions = surface.closestPoints(asked, { normals: false });
    expect(positions.length).toBe(3 * points.length);
    const q = new THREE.Vector3();
    let checked = 0;
    points.forEach((p, i) => {
      const at = new THREE.Vector3().fromArray(answers, 6 * i);
      const found = p.distanceTo(at);
      let nearest = Infinity;
      for (const t of triangles) nearest = Math.min(nearest, p.distanceTo(t.closestPointToPoint(p, q)));
      expect(found, `point ${i}`).toBeCloseTo(nearest, 12);
      expect(Math.abs(found - nearest), `point ${i}`).toBeLessThanOrEqual(1e-9 * size);
      const alone = new THREE.Vector3().fromArray(positions, 3 * i);
      expect(alone.distanceTo(at), `point ${i} without normals`).toBeLessThanOrEqual(1e-9 * size);
      checked++;
    });
    expect(checked).toBe(QUERIES + QUERIES / 4);
  });

  it("rayCasts finds the first face along each ray, and misses where every face is missed", () => {
    const { surface, triangles, box, size } = organ;
    const next = lcg(11);
    const centre = box.getCenter(new THREE.Vector3());
    const span = box.getSize(new THREE.Vector3());
    const rays: THREE.Ray[] = [];
    for (let i = 0; i < QUERIES; i++) {
      // Picking rays from one model size outside toward a point on the organ, and rays in
      // random directions from random points of the box (some miss).
      const target = onSurface(triangles, next);
      const origin =
        i % 2 === 0
          ? target.clone().addScaledVector(target.clone().sub(centre).normalize(), size)
          : new THREE.Vector3(next(), next(), next()).multiply(span).add(box.min);
      const direction =
        i % 2 === 0 ? target.clone().sub(origin) : new THREE.Vector3(next() - 0.5, next() - 0.5, next() - 0.5);
      rays.push(new THREE.Ray(origin, direction));
    }
    const hits = surface.rayCasts(
      new Float64Array(rays.flatMap((r) => [...r.origin.toArray(), ...r.direction.toArray()])),
    );
    const at = new THREE.Vector3();
    let [hit, missed] = [0, 0];
    rays.forEach((ray, i) => {
      const length = ray.direction.length();
      const unit = new THREE.Ray(ray.origin, ray.direction.clone().normalize());
      let first = Infinity;
      for (const t of triangles) {
        if (unit.intersectTriangle(t.a, t.b, t.c, false, at)) first = Math.min(first, at.distanceTo(ray.origin));
      }
      if (first === Infinity) {
        expect(hits[4 * i], `ray ${i}`).toBeNaN();
        missed++;
      } else {
        // distance is in ray lengths
        expect(Math.abs(hits[4 * i] * length - first), `ray ${i}`).toBeLessThanOrEqual(1e-9 * size);
        hit++;
      }
    });
    expect(hit).toBeGreaterThan(QUERIES / 2);
    expect(missed).toBeGreaterThan(0);
  });
});
