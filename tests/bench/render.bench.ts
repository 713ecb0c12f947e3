// Render costs, the paper's key claim: the groove is static, so one frame costs the same
// however long the groove behind the front is. One frame = BleedingView.update(1/60): step
// the (real, WASM) bleeding, put the new balls into tiles, draw each moving front's small
// block and redo the tiles a front hands over (no WebGL: polygonizing is CPU work).
// Against it, side by side (issue 9): today's tile strategy kept as a baseline
// (tests/bench/baseline: whole 24³ tiles through three's MarchingCubes, every tile a front
// touches redone every frame), a frame that re-polygonizes every tile (no frozen tiles),
// and the naive one-grid MarchingCubes use. The figures go to bench/results.json ("frame").
import { afterAll, bench, describe } from "vitest";
import { MarchingCubes } from "three/examples/jsm/objects/MarchingCubes.js";
import { Bleeding, initNode, Surface, type Vec3 } from "../../web/src/core/node.js";
import { BleedingView } from "../../web/src/render/BleedingView.js";
import { ISOLATION } from "../../web/src/render/field.js";
import { MeshBuffers, polygonize } from "../../web/src/render/polygonize.js";
import { heightField } from "../meshes.js";
import { BaselineBleedingView } from "./baseline/BleedingView.js";
import { recordResults } from "./results.js";
import { cpuMs, mainThreadMs } from "./timing.js";

await initNode();

/** A 1 m × 1 m plane at 45° (falling toward +z): the front runs straight down it at c1·e^(−c2/2) ≈ 2.7 cm/s. */
const plane = heightField(40, 0.5, (_x, z) => -z);
const surface = Surface.fromArrays(plane.positions, plane.indices);
const TOP: Vec3 = [0, 0.48, -0.48];
const FRAME = 1 / 60;
/** Timed frames per run: the groove grows by about 2.7 cm while it is measured. */
const FRAMES = 60;

interface Groove {
  bleeding: Bleeding;
  view: BleedingView | BaselineBleedingView;
}

/** A fresh bleeding whose `fronts` fronts (4 cm apart) have run `length` meters down `on`, still moving. */
function groove(length: number, fronts = 1, baseline = false, on = surface, top = TOP): Groove {
  const bleeding = new Bleeding(on);
  const View = baseline ? BaselineBleedingView : BleedingView;
  const view = new View(bleeding, { surface: on, maxStep: 0.25 });
  for (let i = 0; i < fronts; i++) view.addSource([top[0] + (i - (fronts - 1) / 2) * 0.04, top[1], top[2]]);
  while (bleeding.droplet(0).travelled < length) view.update(length > 0.2 ? 0.25 : 1 / 20);
  for (let i = 0; i < 3; i++) view.update(FRAME); // settle: the tiles the front left in the last big step freeze
  for (let i = 0; i < fronts; i++) {
    if (bleeding.droplet(i).stop !== null) throw new Error(`front ${i} stopped: ${bleeding.droplet(i).stop}`);
  }
  return { bleeding, view };
}

function free({ bleeding, view }: Groove): void {
  view.dispose();
  bleeding.free();
}

function describeGroove(length: number): string {
  const g = groove(length);
  const s = g.view.stats();
  free(g);
  return `${length * 100} cm groove: ${s.tiles} tiles, ${s.frozenTiles} frozen`;
}

const SHORT = 0.01;
const LONG = 0.5;
const short = describeGroove(SHORT);
const long = describeGroove(LONG);

/**
 * Mean ms of each named case's timed frames, measured here too for results.json as CPU
 * time (process.cpuUsage): the development machine is shared, and wall time there counts
 * whatever else runs; the table vitest prints is wall time.
 */
const timings = new Map<string, { ms: number; frames: number }>();

function meanMs(name: string): number {
  const t = timings.get(name);
  return t && t.frames > 0 ? t.ms / t.frames : Number.NaN;
}

/** Timed frames only; each run (warm-up, then measurement) starts from a fresh groove. */
function frameBench(
  length: number,
  frame: (g: Groove) => void,
  make = () => groove(length),
  name = "",
  frames = FRAMES,
) {
  let current: Groove | null = null;
  return {
    fn: () => {
      const ms = cpuMs(() => frame(current!));
      const t = timings.get(name) ?? { ms: 0, frames: 0 };
      t.ms += ms;
      t.frames++;
      timings.set(name, t);
    },
    options: {
      time: 0,
      iterations: frames,
      warmupTime: 0,
      warmupIterations: 5,
      setup: () => {
        if (current) free(current);
        current = make();
        timings.delete(name); // only the last run (after the warm-up) counts
      },
      teardown: () => {
        if (current) free(current);
        current = null;
      },
    },
  };
}

const incremental = (g: Groove) => g.view.update(FRAME);

/** The naive pass: after the view's frame, every tile it did not redo is polygonized again (no frozen tiles). */
const scratch = new MeshBuffers();
function everyTile(g: Groove): void {
  const view = g.view as BleedingView;
  const grid = view.grid;
  const done = new Map([...grid.tiles.values()].map((t) => [t, t.polygonizations]));
  view.update(FRAME);
  const last = grid.size - 3;
  for (const tile of grid.tiles.values()) {
    if (tile.polygonizations !== done.get(tile)) continue; // the view just did this one
    tile.used = grid.frame; // keeps its field: this pass pays only for polygonizing
    scratch.reset();
    polygonize(
      grid.fieldOf(tile),
      { iso: ISOLATION, cellSize: grid.cellSize, cells: [1, last, 1, last, 1, last] },
      scratch,
    );
  }
}

describe("one frame of BleedingView (1/60 s, one moving front, r = 2 mm)", () => {
  const a = frameBench(SHORT, incremental);
  const b = frameBench(LONG, incremental);
  const c = frameBench(LONG, everyTile);
  bench(`(a) ${short}, frozen tiles kept`, a.fn, a.options);
  bench(`(b) ${long}, frozen tiles kept`, b.fn, b.options);
  bench(`(c) ${long}, naive: every tile re-polygonized`, c.fn, c.options);
});

const FRONTS = [1, 5, 20] as const;
const FRONT_GROOVE = 0.02;
/** Rounds per front count: each a fresh groove of ours, then of the baseline; the best round of each is the figure. */
const FRONT_ROUNDS = 5;
const FRONT_FRAMES = 30;

/** Mean CPU ms of `frames` frames of a fresh groove (its making not counted). */
function roundMs(make: () => Groove, frames: number): number {
  const g = make();
  let ms = 0;
  for (let i = 0; i < frames; i++) ms += cpuMs(() => incremental(g));
  free(g);
  return ms / frames;
}

/**
 * Best round of each, the two alternating round by round: the machine is shared, and a
 * disturbance then falls on both sides alike instead of on one side's only run.
 */
const bestMs = new Map<string, number>();
function keepBest(name: string, ms: number): void {
  bestMs.set(name, Math.min(bestMs.get(name) ?? Infinity, ms));
}

describe("fronts side by side, 2 cm grooves (issue 9): sparse blocks vs today's tiles (baseline)", () => {
  for (const n of FRONTS) {
    bench(
      `${n} front(s): one round (${FRONT_FRAMES} frames) of sparse blocks, then one of the baseline (today's tiles)`,
      () => {
        keepBest(
          `ours ${n}`,
          roundMs(() => groove(FRONT_GROOVE, n), FRONT_FRAMES),
        );
        keepBest(
          `baseline ${n}`,
          roundMs(() => groove(FRONT_GROOVE, n, true), FRONT_FRAMES),
        );
      },
      {
        time: 0,
        iterations: FRONT_ROUNDS,
        warmupTime: 0,
        warmupIterations: 1,
        setup: () => {
          bestMs.delete(`ours ${n}`); // the warm-up round does not count
          bestMs.delete(`baseline ${n}`);
        },
      },
    );
  }
});

/** A 4 m × 4 m plane at 45°: room for one front to lay 10,000 balls (5 m) and keep moving. */
const bigPlane = heightField(40, 2, (_x, z) => -z);
const big = Surface.fromArrays(bigPlane.positions, bigPlane.indices);
const BIG_TOP: Vec3 = [0, 1.98, -1.98];
const BALLS = [100, 1000, 2000, 10000] as const;
/** The groove that holds `balls` balls behind its still moving front. */
function grooveOf(balls: number): Groove {
  const probe = new Bleeding(big);
  const spacing = probe.options.ballSpacing;
  probe.free();
  const g = groove(balls * spacing, 1, false, big, BIG_TOP);
  return g;
}
const ballCount = new Map<number, number>();
let bytesPerBall = Number.NaN;

describe("one moving front in front of a groove of N balls: the cost must not grow with N", () => {
  for (const n of BALLS) {
    const run = frameBench(
      0,
      incremental,
      () => {
        const g = grooveOf(n);
        ballCount.set(n, (g.view as BleedingView).stats().balls);
        if (n === 10000) {
          const m = (g.view as BleedingView).memory();
          bytesPerBall = (m.vertexBytes + m.fieldBytes + m.ballBytes) / (g.view as BleedingView).stats().balls;
        }
        return g;
      },
      `balls ${n}`,
    );
    bench(`${n} balls`, run.fn, run.options);
  }
});

/** Rounds of the growth figure: each a fresh groove of each size in turn. */
const GROWTH_ROUNDS = 5;
const GROWTH_BALLS = [100, 1000, 10000] as const;

describe("growth: one moving front before 100, 1,000 and 10,000 balls, round by round", () => {
  bench(
    `one round (${FRAMES} frames) before each groove: 100, 1,000, then 10,000 balls`,
    () => {
      for (const n of GROWTH_BALLS)
        keepBest(
          `grown ${n}`,
          roundMs(() => grooveOf(n), FRAMES),
        );
    },
    {
      time: 0,
      iterations: GROWTH_ROUNDS,
      warmupTime: 0,
      warmupIterations: 1,
      setup: () => GROWTH_BALLS.forEach((n) => bestMs.delete(`grown ${n}`)), // the warm-up round does not count
    },
  );
});

/**
 * The naive use of three's MarchingCubes a user would write: one block over the whole
 * groove's bounding cube, every frame reset, addBall for each ball and the droplet,
 * update. Resolution 128 (about 7 mm cells over the 1 m groove's bounding cube: coarser than
 * the film itself; matching our 0.57 mm cells would take ~1,500³ samples).
 */
function naiveOneGrid(g: Groove, state: { cubes: MarchingCubes; balls: Float32Array; min: Vec3; size: number }): void {
  g.bleeding.step(FRAME);
  const fresh = g.bleeding.takeAllNewBalls();
  const { cubes, min, size } = state;
  const all = new Float32Array(state.balls.length + fresh.length);
  all.set(state.balls);
  all.set(fresh, state.balls.length);
  state.balls = all;
  cubes.reset();
  const strength = 0.5 / (cubes.resolution / 2);
  for (let i = 0; i + 11 <= all.length; i += 11) {
    cubes.addBall(
      (all[i + 1] - min[0]) / size,
      (all[i + 2] - min[1]) / size,
      (all[i + 3] - min[2]) / size,
      strength,
      12,
    );
  }
  const d = g.bleeding.droplet(0).position;
  cubes.addBall((d[0] - min[0]) / size, (d[1] - min[1]) / size, (d[2] - min[2]) / size, 2 * strength, 12);
  cubes.update();
}

describe("2,000 balls: ours vs the naive one-grid three.js MarchingCubes", () => {
  let state: Parameters<typeof naiveOneGrid>[1] | null = null;
  const naive = frameBench(
    0,
    (g) => naiveOneGrid(g, state!),
    () => {
      const g = grooveOf(2000);
      const balls = new Float32Array(0);
      // What the naive renderer holds: every ball the core laid (the view's own copy is not used).
      const bleeding = new Bleeding(big);
      bleeding.addSource(BIG_TOP);
      let all = new Float32Array(0);
      while (bleeding.droplet(0).travelled < g.bleeding.droplet(0).travelled) {
        bleeding.step(0.25);
        const more = bleeding.takeAllNewBalls();
        const next = new Float32Array(all.length + more.length);
        next.set(all);
        next.set(more, all.length);
        all = next;
      }
      bleeding.free();
      let lo: Vec3 = [Infinity, Infinity, Infinity];
      let hi: Vec3 = [-Infinity, -Infinity, -Infinity];
      for (let i = 0; i + 11 <= all.length; i += 11) {
        lo = [0, 1, 2].map((k) => Math.min(lo[k], all[i + 1 + k])) as Vec3;
        hi = [0, 1, 2].map((k) => Math.max(hi[k], all[i + 1 + k])) as Vec3;
      }
      const size = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) * 1.2 + 0.02;
      const min: Vec3 = [lo[0] - 0.01, lo[1] - 0.1 * size, lo[2] - 0.01];
      const cubes = new MarchingCubes(128, g.view.material, false, false, 200000);
      state = { cubes, balls: all.length > 0 ? all : balls, min, size };
      return g;
    },
    "naive 2000",
    10,
  );
  bench("naive: one MarchingCubes(128) over the groove, addBall per ball, update per frame", naive.fn, naive.options);
});

/** Catching up: 20 s of five fronts' blood reaches the view in one update (the core stepped elsewhere). */
const catchUp = { balls: 0, updates: 0, longestMs: 0, longestProcessCpuMs: 0 };
describe("catching up: 20 s of 5 fronts' blood at once, drawn within the frame budget", () => {
  let g: Groove | null = null;
  bench(
    "updates until every ball is drawn",
    () => {
      const view = g!.view as BleedingView;
      g!.bleeding.step(20);
      let updates = 0;
      let [longest, longestProcessCpu] = [0, 0];
      do {
        // What blocks the page is the main thread's time (see `mainThreadMs`).
        const { ms, processCpuMs } = mainThreadMs(() => view.update(FRAME));
        longest = Math.max(longest, ms);
        longestProcessCpu = Math.max(longestProcessCpu, processCpuMs);
        updates++;
      } while ((view.backlog().queued > 0 || view.backlog().pendingTiles > 0) && updates < 10000);
      Object.assign(catchUp, {
        balls: view.stats().balls,
        updates,
        longestMs: longest,
        longestProcessCpuMs: longestProcessCpu,
      });
    },
    {
      time: 0,
      iterations: 1,
      warmupIterations: 0,
      setup: () => {
        const bleeding = new Bleeding(surface);
        const view = new BleedingView(bleeding, { surface, stepBleeding: false });
        for (let i = 0; i < 5; i++) view.addSource([TOP[0] + (i - 2) * 0.04, TOP[1], TOP[2]]);
        view.update(FRAME);
        g = { bleeding, view };
      },
      teardown: () => {
        if (g) free(g);
        g = null;
      },
    },
  );
});

afterAll(() => {
  const round = (x: number, d = 3) => Number(x.toFixed(d));
  const best = (name: string) => bestMs.get(name) ?? Number.NaN;
  const byFronts = (prefix: string) =>
    Object.fromEntries(FRONTS.map((n) => [String(n), round(best(`${prefix} ${n}`))]));
  // Best rounds of each size, alternating (sub-millisecond frames: a single run of each,
  // minutes apart, swung the growth between 0.97 and 1.77 with no change in between).
  const msByBalls = Object.fromEntries(GROWTH_BALLS.map((n) => [String(n), round(best(`grown ${n}`))]));
  const values = {
    msByFronts: byFronts("ours"),
    baselineMsByFronts: byFronts("baseline"),
    speedupAt20: round(best("baseline 20") / best("ours 20"), 2),
    msByBalls,
    ballsHeld: Object.fromEntries([...ballCount].map(([k, v]) => [String(k), v])),
    growth: round(best("grown 10000") / best("grown 100"), 2),
    msAt2000: round(meanMs("balls 2000")),
    naiveMsAt2000: round(meanMs("naive 2000")),
    speedupVsNaive: round(meanMs("naive 2000") / meanMs("balls 2000"), 1),
    bytesPerBall: Math.round(bytesPerBall),
    catchUpBalls: catchUp.balls,
    catchUpUpdates: catchUp.updates,
    catchUpLongestUpdateMs: round(catchUp.longestMs, 1),
    catchUpLongestUpdateProcessCpuMs: round(catchUp.longestProcessCpuMs, 1),
  };
  if (Object.values(values).some((v) => typeof v === "number" && !Number.isFinite(v))) {
    console.warn("frame bench: some figures are missing (a filtered run?); results.json not updated", values);
    return;
  }
  recordResults("frame", values);
  console.log("frame:", JSON.stringify(values));
});
