// BleedingView against a scripted stand-in for the WASM Bleeding (no WASM, no WebGL:
// three's MarchingCubes and meshes run fine in node without a renderer).
import { describe, expect, it } from "vitest";
import { BufferGeometry, Mesh } from "three";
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
  readonly options: {
    ballRadius: number;
    ballSpacing: number;
    dropletRadius: number;
    c1: number;
    gravity: Vec3;
    widthModel?: "thin-film" | "fixed";
  } = { ballRadius: r, ballSpacing: r / 4, dropletRadius: 1.6 * r, c1: 0.04, gravity: [0, -1, 0] };
  /** The film section each source's balls report (width, depth in m), by source id; none: zeros. */
  sections: [number, number][] = [];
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
  private event(kind: "cut" | "drip" | "pool", stream: number, position: Vec3): void {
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
  /** No tools here: nothing is ever taken away. */
  takeRemovedBalls(): Float32Array {
    return new Float32Array(0);
  }
  /** Each ball as the core lays it: the source id, then BALL_STRIDE floats (centre, normal first). */
  takeAllNewBalls(): Float32Array {
    const out: number[] = [];
    this.sources.forEach((s, id) => {
      while ((s.sent + 1) * this.options.ballSpacing <= s.travelled + 1e-12) {
        s.sent++;
        const [width, depth] = this.sections[id] ?? [0, 0];
        const y = s.start[1] - s.sent * this.options.ballSpacing;
        const born = (s.sent * this.options.ballSpacing) / this.speed;
        const ball = [s.start[0], y, 0, 0, 0, 1, width, depth, 0.01, born];
        expect(ball).toHaveLength(BALL_STRIDE);
        out.push(id, ...ball);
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

/**
 * A view on a scripted bleeding. No frame budget (1e6 ms): what an update draws, and so
 * every count of polygonizations, does not depend on how busy the machine is.
 */
function makeView(length: number, stop: StopReason) {
  const bleeding = new ScriptedBleeding(length, stop);
  const view = new BleedingView(bleeding as unknown as Bleeding, { frameBudget: 1e6 });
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
    // "cubes": what is polygonized every frame (a front's block with something in it).
    if (o instanceof Mesh && o.name === "front") cubes += o.visible ? 1 : 0;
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
    // Tiles are redone once per stretch the front hands over, not every frame it is near.
    const busyFrames = perFrame.filter((n) => n > 0).length;
    expect(busyFrames).toBeLessThan(perFrame.length / 3);
    expect(running.polygonizations).toBeLessThan(8 * running.tiles); // every frame a tile is near the front: ~30×
    // Only the front's block is redrawn each frame; the rest are plain static meshes.
    const seen = countInstances(view);
    expect(seen.cubes).toBe(1);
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

  it("takes removed balls out and redoes only the tiles that held them; frozen tiles elsewhere stay frozen", () => {
    const { view } = makeView(0.1, "max-length");
    view.addSource([0, 0, 0]);
    for (let i = 0; i < 60 * 4; i++) view.update(1 / 60);
    const before = view.stats();
    expect(before.moving).toBe(0);
    expect(before.frozenTiles).toBe(before.tiles);
    // Suck up a 6 mm stretch of the groove: the balls of the view's own tiles there, by their core x, y, z.
    const picked = new Map<string, readonly number[]>();
    for (const tile of view.grid.tiles.values()) {
      for (const b of tile.balls) {
        if (b.origin && b.origin[1] < -0.03 && b.origin[1] > -0.036) picked.set(b.origin.join(), b.origin);
      }
    }
    expect(picked.size).toBeGreaterThan(8);
    const holding = new Set(
      [...view.grid.tiles.values()].filter((t) => t.balls.some((b) => picked.has(String(b.origin?.join())))),
    );
    const counts = new Map([...view.grid.tiles.values()].map((t) => [t, t.polygonizations]));
    const flat = new Float32Array(picked.size * SOURCE_BALL_STRIDE);
    [...picked.values()].forEach((o, i) => flat.set([0, o[0], o[1], o[2]], i * SOURCE_BALL_STRIDE));
    expect(view.removeBalls(flat)).toBe(picked.size);
    expect(view.stats().balls).toBe(before.balls - picked.size);
    for (let i = 0; view.busy && i < 100; i++) view.update(1 / 60); // within the frame budget: maybe over a few updates
    let redone = 0;
    for (const [tile, count] of counts) {
      if (holding.has(tile)) {
        expect(tile.polygonizations).toBe(count + 1);
        redone++;
      } else expect(tile.polygonizations).toBe(count);
      expect(tile.frozen).toBe(true);
      expect(tile.balls.some((b) => picked.has(String(b.origin?.join())))).toBe(false);
    }
    expect(redone).toBe(holding.size);
    expect(redone).toBeGreaterThan(0);
    expect(redone).toBeLessThan(view.grid.tiles.size / 2);
    // Balls named twice or not drawn are ignored.
    expect(view.removeBalls(flat)).toBe(0);
    view.dispose();
  });

  it("spreads a flood of new blood over updates within the frame budget, and draws all of it in the end", () => {
    const bleeding = new ScriptedBleeding(0.3, "max-length", 0.05);
    const view = new BleedingView(bleeding as unknown as Bleeding, { stepBleeding: false, frameBudget: 0 });
    view.addSource([0, 0, 0]);
    view.addSource([0.02, 0, 0]);
    bleeding.step(6); // both fronts run their 30 cm at once: 2 × 600 balls arrive in one update
    view.update(1 / 60);
    const first = view.stats();
    expect(view.backlog().queued).toBeGreaterThan(0);
    expect(first.balls).toBeLessThan(1200);
    let updates = 1;
    while (view.busy && updates < 2000) {
      view.update(1 / 60);
      updates++;
    }
    const done = view.stats();
    expect(updates).toBeGreaterThan(2);
    expect(done.balls).toBe(1202); // the two resting droplets too
    expect(view.backlog()).toEqual({ queued: 0, pendingTiles: 0 });
    expect(done.frozenTiles).toBe(done.tiles);
    view.dispose();
  });

  it("gives every groove vertex its blood's data in the color attribute: born s, depth mm, groove 1 / droplet 0", () => {
    const bleeding = new ScriptedBleeding(0.05, "max-length");
    bleeding.sections[0] = [0.003, 0.0006];
    const view = new BleedingView(bleeding as unknown as Bleeding, { frameBudget: 1e6 });
    view.addSource([0, 0, 0]);
    for (let i = 0; i < 45; i++) view.update(1 / 60);
    const front = meshesNamed(view, "front")[0];
    const droplet = colors(front.geometry).filter(([, , b]) => b < 0.05);
    expect(droplet.length).toBeGreaterThan(50);
    for (let i = 0; i < 60 * 3; i++) view.update(1 / 60);
    const tiles = meshesNamed(view, "frozen tile").flatMap((m) => colors(m.geometry));
    expect(tiles.length).toBeGreaterThan(300);
    let groove = 0;
    for (const [born, depth, b] of tiles) {
      expect(b).toBe(1);
      expect(born).toBeGreaterThanOrEqual(0);
      expect(born).toBeLessThanOrEqual(bleeding.time + 1e-6);
      if (depth > 0.55 && depth < 0.65) groove++; // 0.6 mm, as the core reported
    }
    expect(groove).toBeGreaterThan(tiles.length / 2);
    // Older blood upstream: born grows along the track (the front ran down −y).
    const byY = meshesNamed(view, "frozen tile").flatMap((m) => bornAlongY(m.geometry));
    const up = byY.filter(([y]) => y > -0.015).map(([, t]) => t);
    const down = byY.filter(([y]) => y < -0.035).map(([, t]) => t);
    expect(Math.max(...up)).toBeLessThan(Math.min(...down));
    view.dispose();
  });

  it("shapes the film from the core's per-ball width and depth: flatter than wide, wider where the flow is", () => {
    const bleeding = new ScriptedBleeding(0.05, "max-length");
    bleeding.options.widthModel = "thin-film";
    bleeding.sections[0] = [0.0024, 0.0005];
    bleeding.sections[1] = [0.0048, 0.0009];
    const view = new BleedingView(bleeding as unknown as Bleeding, { woundMarks: false, frameBudget: 1e6 });
    view.addSource([0, 0, 0]);
    view.addSource([0.03, 0, 0]);
    for (let i = 0; i < 60 * 3; i++) view.update(1 / 60);
    const measured = [0, 0.03].map((x0) => section(view, x0));
    for (const [i, [width, depth]] of bleeding.sections.entries()) {
      const m = measured[i];
      expect(m.vertices).toBeGreaterThan(100);
      expect(m.width / width).toBeGreaterThan(0.85);
      expect(m.width / width).toBeLessThan(1.2);
      expect(m.height / depth).toBeGreaterThan(0.8);
      expect(m.height / depth).toBeLessThan(1.35);
      expect(m.height).toBeLessThan(m.width / 3);
    }
    expect(measured[1].width).toBeGreaterThan(1.6 * measured[0].width);
    // Fixed: the paper's tube of ballRadius whatever the core reports.
    const fixed = new ScriptedBleeding(0.05, "max-length");
    fixed.options.widthModel = "fixed";
    fixed.sections[0] = [0.0024, 0.0005];
    const paper = new BleedingView(fixed as unknown as Bleeding, { woundMarks: false, frameBudget: 1e6 });
    paper.addSource([0, 0, 0]);
    for (let i = 0; i < 60 * 3; i++) paper.update(1 / 60);
    const tube = section(paper, 0);
    expect(tube.width / (2 * r)).toBeGreaterThan(0.9);
    expect(tube.width / (2 * r)).toBeLessThan(1.1);
    view.dispose();
    paper.dispose();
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

function meshesNamed(view: BleedingView, name: string): Mesh[] {
  const out: Mesh[] = [];
  view.traverse((o) => {
    if (o instanceof Mesh && o.name === name && o.visible) out.push(o);
  });
  return out;
}

/** The drawn vertices' color triples (one per triangle corner; a front's mesh is indexed). */
function colors(g: BufferGeometry): [number, number, number][] {
  const c = g.getAttribute("color");
  const n = Math.min(g.index ? g.index.count : c.count, g.drawRange.count);
  const at = (i: number) => (g.index ? g.index.getX(i) : i);
  return Array.from({ length: n }, (_, i) => [c.getX(at(i)), c.getY(at(i)), c.getZ(at(i))]);
}

function bornAlongY(g: BufferGeometry): [number, number][] {
  const p = g.getAttribute("position");
  const c = g.getAttribute("color");
  return Array.from({ length: p.count }, (_, i) => [p.getY(i), c.getX(i)]);
}

/** Across the groove at x0 (plane z = 0, normal +z), over its middle: full width at the tissue and height above it. */
function section(view: BleedingView, x0: number) {
  let half = 0;
  let height = 0;
  let vertices = 0;
  for (const mesh of meshesNamed(view, "frozen tile")) {
    const p = mesh.geometry.getAttribute("position");
    for (let i = 0; i < p.count; i++) {
      const [x, y, z] = [p.getX(i), p.getY(i), p.getZ(i)];
      if (Math.abs(x - x0) > 0.01 || y > -0.01 || y < -0.04 || z < 0) continue;
      vertices++;
      half = Math.max(half, Math.abs(x - x0));
      height = Math.max(height, z);
    }
  }
  return { width: 2 * half, height, vertices };
}
