// BleedingView against a scripted stand-in for the WASM Bleeding (no WASM, no WebGL:
// three's MarchingCubes and meshes run fine in node without a renderer).
import { describe, expect, it } from "vitest";
import { Mesh } from "three";
import { MarchingCubes } from "three/examples/jsm/objects/MarchingCubes.js";
import {
  BALL_STRIDE,
  SOURCE_BALL_STRIDE,
  type Bleeding,
  type BleedingEvent,
  type DropletState,
  type FallingDrop,
  type PoolShape,
} from "../../web/src/core/stream.js";
import type { StopReason, Vec3 } from "../../web/src/core/types.js";
import { BleedingView } from "../../web/src/render/BleedingView.js";
import { BLEEDING_EVENTS } from "../../web/src/render/events.js";

const r = 0.002;

/** A pool's wetted area stops growing at this, m² (a disc of 1.2 cm radius). */
const POOL_AREA = Math.PI * 0.012 ** 2;

/**
 * Fronts that run straight down the plane z = 0 at `speed`, laying balls every r/4, stopping
 * after `length`. The view reads the ball radius, spacing and droplet radius from `options`.
 * What the core reports past the stop is scripted too: a pool whose area grows to POOL_AREA,
 * or a drop letting go every half second and falling (the physics is the core's, tested there).
 */
class ScriptedBleeding {
  sources: { start: Vec3; travelled: number; sent: number; stop: StopReason | null; stopped: number }[] = [];
  time = 0;
  events: BleedingEvent[] = [];
  /** Drops let go while true. */
  dripping = true;
  gravity: Vec3 = [0, -1, 0];
  readonly options = { ballRadius: r, ballSpacing: r / 4, dropletRadius: 1.6 * r, c1: 0.04, gravity: [0, -1, 0] };
  constructor(
    readonly length: number,
    readonly stopAs: StopReason,
    readonly speed = 0.04,
  ) {}
  addSource(at: Vec3): number {
    this.sources.push({ start: [at[0], at[1], 0], travelled: 0, sent: 0, stop: null, stopped: 0 });
    this.event("cut", this.sources.length - 1, [at[0], at[1], 0]);
    return this.sources.length - 1;
  }
  get sourceCount(): number {
    return this.sources.length;
  }
  step(dt: number): void {
    const before = this.time;
    this.time += dt;
    this.sources.forEach((s, id) => {
      if (s.stop) {
        const drops = (t: number) => Math.floor((t - s.stopped) / 0.5);
        if (s.stop === "boundary" && drops(this.time) > drops(before)) this.event("drip", id, this.end(s));
        return;
      }
      s.travelled = Math.min(this.length, s.travelled + this.speed * dt);
      if (s.travelled >= this.length) {
        s.stop = this.stopAs;
        s.stopped = this.time;
        if (s.stop === "minimum") this.event("pool", id, this.end(s));
      }
    });
  }
  private end(s: { start: Vec3; travelled: number }): Vec3 {
    return [s.start[0], s.start[1] - s.travelled, 0];
  }
  private event(kind: BleedingEvent["kind"], stream: number, position: Vec3): void {
    this.events.push({ time: this.time, kind, stream, source: stream, position, volume: 0.05 });
  }
  takeEvents(): BleedingEvent[] {
    return this.events.splice(0);
  }
  pool(id: number): PoolShape | null {
    const s = this.sources[id];
    if (s.stop !== "minimum") return null;
    const area = Math.min(POOL_AREA, 2e-5 * (this.time - s.stopped));
    return { level: 0, depth: 0.001, area, volume: area * 1e3, full: area >= POOL_AREA };
  }
  /** Drops let go every 0.5 s at the stop and fall for 0.3 s. */
  fallingDrops(): FallingDrop[] {
    const out: FallingDrop[] = [];
    for (const s of this.sources) {
      if (s.stop !== "boundary" || !this.dripping) continue;
      const since = (this.time - s.stopped) % 0.5;
      if (this.time - s.stopped < 0.5 || since > 0.3) continue;
      const [x, y] = this.end(s);
      out.push({ position: [x, y - 4.9 * since * since, 0], velocity: [0, -9.81 * since, 0], volume: 0.05 });
    }
    return out;
  }
  setGravity(g: Vec3): void {
    this.gravity = g;
  }
  /** Each ball as the core lays it: the source id, then BALL_STRIDE floats (centre, normal first). */
  takeAllNewBalls(): Float32Array {
    const out: number[] = [];
    this.sources.forEach((s, id) => {
      while ((s.sent + 1) * this.options.ballSpacing <= s.travelled + 1e-12) {
        s.sent++;
        const ball = new Array(BALL_STRIDE).fill(0);
        ball.splice(0, 6, s.start[0], s.start[1] - s.sent * this.options.ballSpacing, 0, 0, 0, 1);
        out.push(id, ...ball.slice(0, BALL_STRIDE));
      }
    });
    expect(BALL_STRIDE + 1).toBe(SOURCE_BALL_STRIDE);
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
      radius: this.options.dropletRadius,
      travelled: s.travelled,
      stop: s.stop,
    } as DropletState;
  }
  clear(): void {
    this.sources = [];
    this.events = [];
  }
}

function makeView(length: number, stop: StopReason) {
  const bleeding = new ScriptedBleeding(length, stop);
  const view = new BleedingView(bleeding as unknown as Bleeding);
  return { bleeding, view };
}

/** Every event the view sends, in order. */
function record(view: BleedingView) {
  const events: { type: string; detail: unknown }[] = [];
  for (const type of BLEEDING_EVENTS) view.addEventListener(type, (e) => events.push({ type, detail: e.detail }));
  return events;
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

  it("draws the pool the core fills where the front stops, growing with its area, then goes static", () => {
    const { view } = makeView(0.01, "minimum");
    const events = record(view);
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
    expect(view.stats().balls).toBe(full.balls); // the core's pool stopped growing: no more balls
    expect(view.stats().frozenTiles).toBe(view.stats().tiles);
    expect(view.busy).toBe(false);
    // One start, one stop (1 cm at 4 cm/s: 0.25 s, within a frame), one pool; nothing else.
    expect(events.map((e) => e.type)).toEqual(["start", "stop", "pool"]);
    expect(events[0].detail).toEqual({ source: 0, position: [0, 0, 0], normal: [0, 0, 1] });
    const stop = events[1].detail as { reason: string; length: number; time: number; position: Vec3 };
    expect(stop).toMatchObject({ source: 0, reason: "minimum", length: 0.01, position: [0, -0.01, 0] });
    expect(stop.time).toBeGreaterThanOrEqual(0.25 - 1e-9);
    expect(stop.time).toBeLessThan(0.25 + 1 / 60 + 1e-9);
    expect(events[2].detail).toEqual({ source: 0, position: [0, -0.01, 0] });
    view.dispose();
  });

  it("draws the drops the core lets fall from a boundary, and forwards its drip events", () => {
    const { bleeding, view } = makeView(0.01, "boundary");
    const events = record(view);
    view.addSource([0, 0, 0]);
    let maxDrops = 0;
    for (let i = 0; i < 60 * 30; i++) {
      view.update(1 / 60);
      maxDrops = Math.max(maxDrops, view.stats().drops);
    }
    expect(maxDrops).toBeGreaterThan(0);
    expect(view.stats().pools).toBe(0);
    const drips = events.filter((e) => e.type === "drip");
    expect(events.slice(0, 2).map((e) => [e.type, (e.detail as { reason?: string }).reason])).toEqual([
      ["start", undefined],
      ["stop", "boundary"],
    ]);
    expect(drips.length).toBeGreaterThan(0);
    expect(drips.length).toBe(events.length - 2);
    for (const drip of drips) expect(drip.detail).toMatchObject({ source: 0, drops: 1 });
    bleeding.dripping = false; // the core has no drop in the air: none is drawn
    view.update(1 / 60);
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

  it("clamps the step: one huge frame moves the blood by at most maxStep", () => {
    const { bleeding, view } = makeView(1, "max-length");
    view.addSource([0, 0, 0]);
    view.update(5);
    expect(bleeding.sources[0].travelled).toBeCloseTo(0.04 / 20, 12);
    view.update(Number.NaN);
    expect(bleeding.sources[0].travelled).toBeCloseTo(0.04 / 20, 12);
    view.dispose();
  });

  it("reads the ball radius, spacing and droplet size from the Bleeding it draws", () => {
    const bleeding = new ScriptedBleeding(0.05, "max-length");
    Object.assign(bleeding.options, { ballRadius: 0.004, ballSpacing: 0.0008, dropletRadius: 0.007 });
    const view = new BleedingView(bleeding as unknown as Bleeding);
    expect([view.ballRadius, view.ballSpacing]).toEqual([0.004, 0.0008]);
    expect(view.grid.cellSize).toBeCloseTo(0.004 / 3.5, 12);
    view.dispose();
  });

  it("turns a failing bleeding into an error event, stops, and runs again after reset", () => {
    const { bleeding, view } = makeView(0.05, "max-length");
    const events = record(view);
    view.addSource([0, 0, 0]);
    const step = bleeding.step;
    bleeding.step = () => {
      throw Object.assign(new Error("balls held would pass maxBalls"), { name: "BloodstreamError", kind: "limit" });
    };
    expect(() => view.update(1 / 60)).not.toThrow();
    expect(view.failed).toBe(true);
    expect(events.map((e) => e.type)).toEqual(["start", "error"]);
    expect(events[1].detail).toMatchObject({ kind: "limit", message: "balls held would pass maxBalls" });
    view.update(1 / 60); // stopped: no second error
    expect(events).toHaveLength(2);
    bleeding.step = step;
    view.reset();
    view.addSource([0, 0, 0]);
    view.update(1 / 60);
    expect([view.failed, view.stats().sources]).toEqual([false, 1]);
    view.dispose();
  });
});
