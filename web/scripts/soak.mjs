// Soak test (not in CI): an hour of simulated bleeding on the default organ, a
// new cut every simulated second, 60 frames a second, every frame's new balls
// taken. Prints WASM memory and the cost of a frame as cuts pile up, and fails
// when either passes its documented bound (README, "Limits").
//
//   node web/scripts/soak.mjs [simulated-seconds]   (default 3600)
import { readFileSync } from "node:fs";
import { join } from "node:path";
import { performance } from "node:perf_hooks";
import { ROOT, ensureBuilt, main } from "./toolchain.mjs";

/** The documented bounds. */
const MAX_MEMORY_MB = 256;
/**
 * Frames cost what the wounds still bleeding cost (hanging drops letting go,
 * drops falling): it grows while new cuts outnumber clotted ones, then levels
 * off near T½/ln 2 bleeding wounds. The last ten minutes' frames cost at most
 * this many times the middle ten's.
 */
const MAX_FRAME_GROWTH = 3;

main("soak", () => ensureBuilt());
const core = await import(join(ROOT, "dist", "core", "node.js"));
await core.initNode();

const seconds = Number(process.argv[2] ?? 3600);
const surface = core.Surface.fromBytes(readFileSync(join(ROOT, "public", "organ.glb")));
const { bbox } = surface.info();
const bleeding = new core.Bleeding(surface);
const memory = () => core.wasmMemoryBytes() / 2 ** 20;

// A fixed sequence of cut points: deterministic runs.
let seed = 12345;
const random = () => (seed = (seed * 1103515245 + 12345) % 2 ** 31) / 2 ** 31;
const cutPoint = () => [0, 1, 2].map((k) => bbox.min[k] + random() * (bbox.max[k] - bbox.min[k]));

const windowSeconds = Math.min(600, Math.max(1, Math.floor(seconds / 6)));
const windows = [];
// Per simulated second, the mean frame cost; per window, the median of those
// (robust to the machine's other work preempting a few seconds).
let perSecond = [];
let taken = 0;
const median = (values) => values.toSorted((a, b) => a - b)[Math.floor(values.length / 2)];
for (let second = 0; second < seconds; second++) {
  bleeding.addSource(cutPoint());
  const start = performance.now();
  for (let f = 0; f < 60; f++) {
    bleeding.step(1 / 60);
    taken += bleeding.takeAllNewBalls().length / core.SOURCE_BALL_STRIDE;
  }
  perSecond.push((performance.now() - start) / 60);
  if ((second + 1) % windowSeconds === 0) {
    const row = {
      minute: (second + 1) / 60,
      cuts: bleeding.sourceCount,
      balls: bleeding.ballCount,
      memoryMB: memory(),
      frameMs: median(perSecond),
    };
    windows.push(row);
    console.log(
      `${row.minute.toFixed(0).padStart(4)} min  ${String(row.cuts).padStart(5)} cuts  ${String(row.balls).padStart(8)} balls  ` +
        `${row.memoryMB.toFixed(1).padStart(6)} MB  ${(row.frameMs * 1000).toFixed(1).padStart(7)} µs/frame`,
    );
    perSecond = [];
  }
}
const middle = windows[Math.floor((windows.length - 1) / 2)];
const growth = windows.at(-1).frameMs / middle.frameMs;
console.log(
  `balls taken: ${taken}; frame cost, last window / middle: ${growth.toFixed(2)}×; memory ${memory().toFixed(1)} MB`,
);
const failures = [];
if (memory() > MAX_MEMORY_MB) failures.push(`WASM memory ${memory().toFixed(1)} MB > ${MAX_MEMORY_MB} MB`);
if (growth > MAX_FRAME_GROWTH) failures.push(`frame cost grew ${growth.toFixed(2)}× > ${MAX_FRAME_GROWTH}×`);
if (taken !== bleeding.ballCount) failures.push(`took ${taken} balls, the bleeding holds ${bleeding.ballCount}`);
if (failures.length > 0) {
  console.error(`error: soak: ${failures.join("; ")}`);
  process.exit(1);
}
console.log("soak: within bounds");
