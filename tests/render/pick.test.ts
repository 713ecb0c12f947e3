// Picking (what a click or a pointer move lands on): the stage casts the camera's ray
// through the surface's BVH in the model's frame. It must land where three.js's own
// Raycaster, testing the drawn triangles one by one, lands: same hits and misses, same
// points, in a frame that is moved, turned and nested as the stage's model is.
import { beforeAll, describe, expect, it } from "vitest";
import { DoubleSide, Group, Mesh, MeshBasicMaterial, Ray, Raycaster, Vector3 } from "three";
import { initNode, Surface } from "../../web/src/core/node.js";
import { geometryFromMesh } from "../../web/src/render/surfaceGeometry.js";
import { pickSurface } from "../../web/src/render/pick.js";
import { bowl } from "../meshes.js";
import { lcg } from "../random.js";

beforeAll(initNode);

describe("picking through the surface's BVH", () => {
  it("lands where three.js's Raycaster lands on the drawn mesh, in a turned and moved frame", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    const organ = new Group();
    organ.rotation.set(0.4, 1.1, -0.3);
    const model = new Group();
    model.position.set(0.3, -0.2, 0.1);
    model.rotation.set(-0.2, 0.5, 0.7);
    organ.add(model);
    const mesh = new Mesh(geometryFromMesh(surface.mesh()), new MeshBasicMaterial({ side: DoubleSide }));
    model.add(mesh);
    organ.updateMatrixWorld(true);

    const next = lcg(7);
    const raycaster = new Raycaster();
    let hits = 0;
    let misses = 0;
    for (let i = 0; i < 300; i++) {
      // From 0.5 m around the bowl's centre toward a point of its box (some beside the bowl).
      const from = new Vector3(next() - 0.5, next() - 0.5, next() - 0.5).normalize().multiplyScalar(0.5);
      const aim = new Vector3(0.3 * (next() - 0.5), 0.1 * next(), 0.3 * (next() - 0.5));
      const origin = model.localToWorld(from);
      const ray = new Ray(origin, model.localToWorld(aim).sub(origin).normalize());
      raycaster.ray.copy(ray);
      const theirs = raycaster.intersectObject(mesh, false)[0];
      const ours = pickSurface(surface, model, ray);
      expect(ours === null).toBe(theirs === undefined);
      if (!ours || !theirs) {
        misses++;
        continue;
      }
      hits++;
      // The drawn mesh is the surface's positions in float32.
      expect(ours.world.distanceTo(theirs.point)).toBeLessThan(1e-6);
      expect(ours.local.distanceTo(model.worldToLocal(theirs.point.clone()))).toBeLessThan(1e-6);
      // The smooth normal, in the world: close to the hit face's (turned into the world) on this smooth bowl.
      const face = theirs.face!.normal.clone().transformDirection(mesh.matrixWorld);
      expect(Math.abs(ours.normal.dot(face))).toBeGreaterThan(0.99);
      expect(ours.normal.length()).toBeCloseTo(1, 9);
    }
    expect(hits).toBeGreaterThan(100);
    expect(misses).toBeGreaterThan(10);
    surface.free();
  });
});

describe("Surface.rayCast", () => {
  it("gives rayCasts' hit with the smooth normal there, null for a miss, and refuses a bad ray", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    const rays = [0.03, 1, 0.02, 0, -1, 0, 5, 1, 5, 0, -1, 0];
    const batch = surface.rayCasts(new Float64Array(rays));
    const hit = surface.rayCast([0.03, 1, 0.02], [0, -1, 0])!;
    expect([hit.distance, ...hit.position]).toEqual(Array.from(batch.subarray(0, 4)));
    // The same point found from its position (its barycentrics again, so to rounding).
    surface.closestPoint(hit.position).normal.forEach((n, k) => expect(hit.normal[k]).toBeCloseTo(n, 12));
    expect(surface.rayCast([5, 1, 5], [0, -1, 0])).toBeNull();
    // Within a distance too short to reach the bowl: no hit.
    expect(surface.rayCast([0.03, 1, 0.02], [0, -1, 0], 0.5)).toBeNull();
    expect(() => surface.rayCast([0, 1, 0], [0, 0, 0])).toThrow(/ray direction must be finite and not zero/);
    expect(() => surface.rayCast([0, NaN, 0], [0, -1, 0])).toThrow(/ray origin must be three finite numbers/);
    surface.free();
  });
});
