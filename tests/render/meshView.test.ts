// The three.js add-on on someone else's Mesh, with the real WASM core (no WebGL needed):
// any geometry (indexed or not) under any world transform bleeds toward world-down, the
// blood follows the mesh, units say what a scene unit is, events tell what happened, and
// dispose frees the WASM memory it made.
import { afterEach, beforeAll, describe, expect, it } from "vitest";
import { Group, Mesh, MeshBasicMaterial, PlaneGeometry, Points, Raycaster, Vector3, type BufferGeometry } from "three";
import { initCore, type StopReason } from "../../web/src/core/node.js";
import { BleedingView, type MeshBleedingOptions } from "../../web/src/render/BleedingView.js";
import { surfaceFromMesh } from "../../web/src/render/meshSurface.js";
import { BLEEDING_EVENTS } from "../../web/src/render/events.js";

beforeAll(() => initCore());

const views: BleedingView[] = [];
afterEach(() => {
  for (const view of views.splice(0)) view.dispose();
});

const DOWN = new Vector3(0, -1, 0);

/**
 * A 20 cm square plate (in the plane z = 0 of its geometry) tilted 45° about x, in a parent
 * that is moved, turned about y and scaled by `scale`: a slope somewhere in the scene.
 */
function tiltedPlate(geometry: BufferGeometry, scale = 1) {
  const parent = new Group();
  parent.position.set(1, 2, -3);
  parent.rotation.y = 0.7;
  parent.scale.setScalar(scale);
  const mesh = new Mesh(geometry, new MeshBasicMaterial());
  mesh.rotation.x = -Math.PI / 4;
  parent.add(mesh);
  parent.updateMatrixWorld(true);
  return { parent, mesh };
}

function plate(size = 0.2): BufferGeometry {
  return new PlaneGeometry(size, size, 16, 16);
}

/** The world direction blood takes on the mesh's plane: gravity projected onto it. */
function downhill(mesh: Mesh): Vector3 {
  const n = new Vector3(0, 0, 1).transformDirection(mesh.matrixWorld);
  return DOWN.clone().addScaledVector(n, -DOWN.dot(n)).normalize();
}

function make(mesh: Mesh, options: MeshBleedingOptions = {}): BleedingView {
  const view = new BleedingView(mesh, options);
  views.push(view);
  return view;
}

/** The source's front droplet, in world coordinates. */
function frontWorld(view: BleedingView, source: number): Vector3 {
  return view.localToWorld(new Vector3(...view.bleeding.droplet(source).position));
}

function run(view: BleedingView, seconds: number): void {
  for (let t = 0; t < seconds; t += 1 / 20) view.update(1 / 20);
}

describe("BleedingView on a Mesh", () => {
  it("bleeds downhill in the world on indexed and non-indexed geometry under any world transform", () => {
    let checked = 0;
    for (const geometry of [plate(), plate().toNonIndexed()]) {
      const { mesh } = tiltedPlate(geometry);
      const view = make(mesh);
      expect(view.parent).toBe(mesh);
      const cut = mesh.localToWorld(new Vector3(0, 0.05, 0));
      const id = view.cut(cut);
      const start = frontWorld(view, id);
      expect(start.distanceTo(cut)).toBeLessThan(1e-5);
      run(view, 1);
      const moved = frontWorld(view, id).sub(start);
      // 45°: c1·e^(−c2/2) ≈ 2.7 cm/s, straight down the slope in world space.
      expect(moved.length()).toBeGreaterThan(0.02);
      expect(moved.clone().normalize().dot(downhill(mesh))).toBeGreaterThan(0.999);
      expect(view.stats().balls).toBeGreaterThan(40);
      checked++;
    }
    expect(checked).toBe(2);
  });

  it("follows the mesh: blood laid moves with it, new blood runs toward the new down", () => {
    const { parent, mesh } = tiltedPlate(plate());
    const view = make(mesh);
    const first = view.cut(mesh.localToWorld(new Vector3(-0.05, 0.05, 0)));
    run(view, 0.5);
    const laid = new Vector3(...view.bleeding.droplet(first).position); // view frame
    // Turn the plate over about world y (and move it): its slope now falls the other way.
    parent.rotation.y += Math.PI;
    parent.position.x += 0.5;
    parent.updateMatrixWorld(true);
    run(view, 0.05);
    // The blood already laid is where it was on the plate, wherever the plate went.
    const expected = mesh.localToWorld(laid.clone().multiply(view.scale));
    expect(view.localToWorld(laid.clone()).distanceTo(expected)).toBeLessThan(1e-9);
    const second = view.cut(mesh.localToWorld(new Vector3(0.05, 0.05, 0)));
    const start = frontWorld(view, second);
    run(view, 1);
    const moved = frontWorld(view, second).sub(start);
    expect(moved.length()).toBeGreaterThan(0.02);
    expect(moved.normalize().dot(downhill(mesh))).toBeGreaterThan(0.999);
  });

  it("takes the mesh's world scale and the scene's units: blood is real-size in the scene", () => {
    // The same 20 cm plate three ways: meters; millimetres scaled by 0.001 into a meter scene;
    // millimetres in a millimetre scene.
    const cases = [
      { geometry: plate(0.2), scale: 1, units: "m" as const, worldRadius: 0.002 },
      { geometry: plate(200), scale: 0.001, units: "m" as const, worldRadius: 0.002 },
      { geometry: plate(200), scale: 1, units: "mm" as const, worldRadius: 2 },
      { geometry: plate(200), scale: 1, units: "auto" as const, worldRadius: 2 },
    ];
    for (const c of cases) {
      const { mesh } = tiltedPlate(c.geometry, c.scale);
      const view = make(mesh, { units: c.units });
      const { bbox } = view.surface!.info();
      expect(bbox.max[0] - bbox.min[0]).toBeCloseTo(0.2, 6); // the surface is in meters
      expect(view.ballRadius).toBe(0.002);
      const worldScale = view.getWorldScale(new Vector3()).x;
      expect(view.ballRadius * worldScale).toBeCloseTo(c.worldRadius, 9);
    }
  });

  it("sends start and stop (reason, length, time) events from the real core", () => {
    const { mesh } = tiltedPlate(plate());
    const view = make(mesh, { bleeding: { maxSteps: 10_000 } });
    const events: { type: string; detail: unknown }[] = [];
    for (const type of BLEEDING_EVENTS) view.addEventListener(type, (e) => events.push({ type, detail: e.detail }));
    view.cut(mesh.localToWorld(new Vector3(0, 0.09, 0)));
    expect(events.map((e) => e.type)).toEqual(["start"]);
    run(view, 12); // 19 cm down a 20 cm slope: it runs off the edge
    const stop = events.find((e) => e.type === "stop")?.detail as
      { reason: StopReason; length: number; time: number } | undefined;
    expect(stop).toBeDefined();
    expect(stop!.reason).toBe("boundary");
    expect(stop!.length).toBeGreaterThan(0.18);
    expect(stop!.length).toBeLessThan(0.2);
    const speed = 0.04 * Math.exp(-0.8 / 2);
    expect(stop!.time).toBeGreaterThan((0.9 * stop!.length) / speed);
    expect(stop!.time).toBeLessThan((1.1 * stop!.length) / speed);
  });

  it("frees its Surface and Bleeding on dispose and leaves the mesh", () => {
    const { mesh } = tiltedPlate(plate());
    const view = new BleedingView(mesh);
    view.cut(mesh.localToWorld(new Vector3()));
    run(view, 0.2);
    const surface = view.surface!;
    view.dispose();
    expect(mesh.children).not.toContain(view);
    expect(() => surface.info()).toThrow();
    expect(() => view.bleeding.droplet(0)).toThrow();
  });

  it("refuses what it cannot bleed on, naming it", () => {
    const points = new Points(plate());
    expect(() => new BleedingView(points as unknown as Mesh)).toThrow(/a THREE\.Mesh or a Bleeding, got Points/);
    expect(() => surfaceFromMesh(points as unknown as Mesh)).toThrow(/needs a THREE\.Mesh, got Points/);
    const empty = new Mesh(new PlaneGeometry().deleteAttribute("position"));
    expect(() => new BleedingView(empty)).toThrow(/no 3D position attribute/);
    const flat = tiltedPlate(plate(), 0).mesh;
    expect(() => new BleedingView(flat)).toThrow(/world scale is 0/);
  });
});

describe("BleedingView.pick", () => {
  it("picks what three.js's Raycaster picks on the host's mesh, in millimetres under a scaled parent", () => {
    const { parent, mesh } = tiltedPlate(plate(200), 0.001);
    const view = make(mesh, { units: "mm" });
    const raycaster = new Raycaster();
    let hits = 0;
    for (let i = 0; i <= 40; i++) {
      // Straight down onto the tilted plate, across it and past its edges (some miss).
      const x = -160 + 8 * i;
      raycaster.ray.set(parent.localToWorld(new Vector3(x, 300, 20)), DOWN);
      const theirs = raycaster.intersectObject(mesh, false)[0];
      const ours = view.pick(raycaster.ray);
      expect(ours === null).toBe(theirs === undefined);
      if (!ours || !theirs) continue;
      hits++;
      expect(ours.world.distanceTo(theirs.point)).toBeLessThan(1e-7);
      // In the view's frame, meters: where a cut there starts.
      expect(ours.local.distanceTo(view.worldToLocal(theirs.point.clone()))).toBeLessThan(1e-6);
      expect(Math.abs(ours.normal.dot(new Vector3(0, 0, 1).transformDirection(mesh.matrixWorld)))).toBeCloseTo(1, 9);
    }
    expect(hits).toBeGreaterThan(20);
    expect(hits).toBeLessThan(41);
  });
});

describe("BleedingView draws what the core reports", () => {
  /** A bowl y = 20 (x² + z²) over a 10 cm square, normals up. */
  function bowlMesh(): Mesh {
    const geometry = new PlaneGeometry(0.1, 0.1, 30, 30);
    geometry.rotateX(-Math.PI / 2);
    const p = geometry.attributes.position;
    for (let i = 0; i < p.count; i++) p.setY(i, 20 * (p.getX(i) ** 2 + p.getZ(i) ** 2));
    const mesh = new Mesh(geometry, new MeshBasicMaterial());
    mesh.updateMatrixWorld(true);
    return mesh;
  }

  it("draws the pool the core fills at the bottom of a bowl, as large as its wetted area", () => {
    const mesh = bowlMesh();
    const view = new BleedingView(mesh, { bleeding: { rate: 120, clotHalfLife: 0 } });
    views.push(view);
    const pools: unknown[] = [];
    view.addEventListener("pool", (e) => pools.push(e.detail));
    const id = view.cut(new Vector3(0.03, 0.1, 0.01));
    for (let i = 0; i < 6 * 20; i++) view.update(1 / 20);
    expect(pools).toHaveLength(1);
    const pool = view.bleeding.pool(id);
    expect(pool?.area).toBeGreaterThan(0);
    const stats = view.stats();
    expect(stats.pools).toBe(1);
    // The drawn pool's balls cover the core's area at one ball per (0.6 r)².
    const r = view.ballRadius;
    expect(stats.balls).toBeGreaterThan(0.8 * ((pool?.area ?? 0) / (0.6 * r) ** 2));
  }, 60_000);
});
