// BleedingView against a scripted stand-in for the WASM Bleeding (no WASM, no WebGL:
// three's MarchingCubes and meshes run fine in node without a renderer).
import { describe, expect, it } from "vitest";
import { Mesh } from "three";
import { MarchingCubes } from "three/examples/jsm/objects/MarchingCubes.js";
import type { Bleeding, DropletState } from "../../web/src/core/stream.js";
import type { StopReason, Vec3 } from "../../web/src/core/types.js";
import { BleedingView } from "../../web/src/render/BleedingView.js";

const r = 0.002;

/**
 * Fronts that run straight down the plane z = 0 at `speed`, laying balls every r/4, stopping
 * after `length`; `unit` model units per meter (1000: the same, in millimetres).
 */
class ScriptedBleeding {
  sources: { start: Vec3; travelled: number; sent: number; stop: StopReason | null }[] = [];
  gravity: Vec3 = [0, -1, 0];
  constructor(
    readonly length: number,
    readonly stopAs: StopReason,
    readonly speed = 0.04,
    readonly unit = 1,
  ) {}
  addSource(at: Vec3): number {
    this.sources.push({ start: [at[0], at[1], 0], travelled: 0, sent: 0, stop: null });
    return this.sources.length - 1;
  }
  get sourceCount(): number {
    return this.sources.length;
  }
  step(dt: number): void {
    for (const s of this.sources) {
      if (s.stop) continue;
      s.travelled = Math.min(this.length, s.travelled + this.speed * dt);
      if (s.travelled >= this.length) s.stop = this.stopAs;
    }
  }
  setGravity(g: Vec3): void {
    this.gravity = g;
  }
  takeNewBalls(id: number): Float32Array {
    const s = this.sources[id];
    const spacing = (r * this.unit) / 4;
    const out: number[] = [];
    while ((s.sent + 1) * spacing <= s.travelled + 1e-12) {
      s.sent++;
      out.push(s.start[0], s.start[1] - s.sent * spacing, 0, 0, 0, 1);
    }
    return Float32Array.from(out);
  }
  droplet(id: number): DropletState {
    const s = this.sources[id];
    const moving = s.stop === null;
    return {
      position: [s.start[0], s.start[1] - s.travelled, 0],
      velocity: moving ? [0, -this.speed, 0] : [0, 0, 0],
      speed: moving ? this.speed : 0,
      normal: [0, 0, 1],
      radius: 1.6 * r * this.unit,
      travelled: s.travelled,
      stop: s.stop,
    };
  }
  clear(): void {
    this.sources = [];
  }
}

function makeView(length: number, stop: StopReason) {
  const bleeding = new ScriptedBleeding(length, stop);
  const view = new BleedingView(bleeding as unknown as Bleeding, { ballRadius: r, bleedRate: 2e-8 });
  return { bleeding, view };
}

/** The same bleeding in a model of `unit` units per meter, with the view's defaults. */
function makeScaledView(length: number, stop: StopReason, unit: number) {
  const bleeding = new ScriptedBleeding(length * unit, stop, 0.04 * unit, unit);
  const view = new BleedingView(bleeding as unknown as Bleeding, { unitsPerMeter: unit });
  return { bleeding, view };
}

function countInstances(view: BleedingView) {
  let cubes = 0;
  let frozen = 0;
  let wounds = 0;
  let drops = 0;
  view.traverse((o) => {
    if (o instanceof MarchingCubes) cubes++;
    else if (o instanceof Mesh && o.name === "frozen tile") frozen++;
    else if (o.name === "wound") wounds++;
    else if (o.name === "drop") drops++;
  });
  return { cubes, frozen, wounds, drops };
}

describe("BleedingView", () => {
  it("draws a groove whose tiles freeze behind the front, with a bounded cost per frame", () => {
    const { view } = makeView(0.2, "max-length");
    view.addSource([0, 0, 0]);
    const perFrame: number[] = [];
    for (let i = 0; i < 240; i++) {
      view.update(1 / 60);
      perFrame.push(view.stats().polygonized);
    }
    const running = view.stats();
    expect(running.moving).toBe(1);
    expect(running.balls).toBeGreaterThan(250);
    expect(running.frozenTiles).toBeGreaterThan(running.tiles / 2);
    expect(Math.max(...perFrame)).toBeLessThanOrEqual(16);
    // Only the blocks near the front are MarchingCubes; the rest are plain static meshes.
    const seen = countInstances(view);
    expect(seen.cubes).toBeLessThanOrEqual(16);
    expect(seen.frozen).toBeGreaterThan(3);
    expect(seen.wounds).toBe(1);
    for (let i = 0; i < 200; i++) view.update(1 / 60);
    const done = view.stats();
    expect(done.moving).toBe(0);
    expect(done.frozenTiles).toBe(done.tiles);
    view.update(1 / 60);
    expect(view.stats().polygonized).toBe(0);
    expect(countInstances(view).cubes).toBe(0);
    view.dispose();
  });

  it("pools where the front stops at a minimum, growing to a limit, then goes static", () => {
    const { view } = makeView(0.01, "minimum");
    view.addSource([0, 0, 0]);
    let balls = 0;
    for (let i = 0; i < 60 * 20; i++) view.update(1 / 60);
    const growing = view.stats();
    expect(growing.pools).toBe(1);
    expect(growing.balls).toBeGreaterThan(50);
    balls = growing.balls;
    for (let i = 0; i < 60 * 200; i++) view.update(1 / 20);
    const full = view.stats();
    expect(full.balls).toBeGreaterThan(balls);
    for (let i = 0; i < 100; i++) view.update(1 / 20);
    expect(view.stats().balls).toBe(full.balls); // at its maximum radius: no more balls
    expect(view.stats().frozenTiles).toBe(view.stats().tiles);
    view.dispose();
  });

  it("drips off a mesh boundary: drops fall and disappear", () => {
    const { view } = makeView(0.01, "boundary");
    view.addSource([0, 0, 0]);
    let maxDrops = 0;
    for (let i = 0; i < 60 * 30; i++) {
      view.update(1 / 60);
      maxDrops = Math.max(maxDrops, view.stats().drops);
    }
    expect(maxDrops).toBeGreaterThan(0);
    expect(view.stats().pools).toBe(0);
    view.setGravity([0, -1, 0]);
    view.bleedRate = 0;
    for (let i = 0; i < 60 * 5; i++) view.update(1 / 60);
    expect(view.stats().drops).toBe(0);
    view.dispose();
  });

  it("runs any number of sources and clears them all on reset", () => {
    const { bleeding, view } = makeView(0.05, "max-length");
    view.addSource([0, 0, 0]);
    view.addSource([0.03, 0, 0]);
    bleeding.addSource([-0.03, 0, 0]); // added behind the view's back: picked up on update
    for (let i = 0; i < 60; i++) view.update(1 / 60);
    expect(view.stats().sources).toBe(3);
    expect(countInstances(view).wounds).toBe(3);
    view.reset();
    expect(view.stats().sources).toBe(0);
    expect(view.stats().tiles).toBe(0);
    expect(countInstances(view)).toEqual({ cubes: 0, frozen: 0, wounds: 0, drops: 0 });
    view.dispose();
  });

  it("bleeds a model in millimetres as it bleeds the same model in meters", () => {
    for (const stop of ["minimum", "boundary"] as const) {
      const meters = makeScaledView(0.01, stop, 1);
      const mm = makeScaledView(0.01, stop, 1000);
      meters.view.addSource([0, 0, 0]);
      mm.view.addSource([0, 0, 0]);
      let drops = 0;
      for (let i = 0; i < 600; i++) {
        meters.view.update(1 / 20);
        mm.view.update(1 / 20);
        const a = meters.view.stats();
        const b = mm.view.stats();
        // The same but for rounding: a pool ball or a drop may come one frame apart.
        expect({ moving: b.moving, pools: b.pools }).toEqual({ moving: a.moving, pools: a.pools });
        expect(Math.abs(b.balls - a.balls)).toBeLessThanOrEqual(1);
        expect(Math.abs(b.drops - a.drops)).toBeLessThanOrEqual(1);
        expect(Math.abs(b.tiles - a.tiles)).toBeLessThanOrEqual(2);
        drops = Math.max(drops, b.drops);
      }
      const end = mm.view.stats();
      expect(end.pools).toBe(stop === "minimum" ? 1 : 0);
      expect(end.balls).toBeGreaterThan(stop === "minimum" ? 50 : 20);
      if (stop === "boundary") expect(drops).toBeGreaterThan(0);
      meters.view.dispose();
      mm.view.dispose();
    }
  });

  it("clamps the step: one huge frame moves the blood by at most maxStep", () => {
    const { bleeding, view } = makeView(1, "max-length");
    view.addSource([0, 0, 0]);
    view.update(5);
    expect(bleeding.sources[0].travelled).toBeCloseTo(0.04 / 20, 12);
    view.update(Number.NaN);
    expect(bleeding.sources[0].travelled).toBeCloseTo(0.04 / 20, 12);
    view.dispose();
  });
});
