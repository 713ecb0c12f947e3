// The "walk" section: the native bench's 2,000 traces (closest point + whole descent)
// run again in WASM through traceMany on the very same starts; the tracks must be
// identical to the last bit, and crossings (walk steps) per second are compared, the
// native walk (the bench binary, `--walk-only`) and the WASM one taking turns.
import { describe, expect, it } from "vitest";
import { initNode, Surface, traceMany } from "../../web/src/core/node.js";
import { f64File, native, nativeRun, sphereBytes, type NativeFigures } from "./core-fixture.js";
import { recordResults } from "./results.js";
import { cpuMs, timeMs } from "./timing.js";

/**
 * Tracks compared number by number: point counts, stops, steps and every point must be
 * bit-identical; speeds (and the time summed from them) come from `exp`, which native
 * libm and WASM's compiled libm may round differently in the last bit: their largest
 * relative difference is reported instead.
 */
function compareTracks(
  got: Float64Array,
  expected: Float64Array,
): { identicalTracks: boolean; speedsMaxRelDiff: number } {
  let identical = got.length === expected.length;
  let worst = 0;
  for (let i = 0; identical && i < got.length;) {
    const n = got[i];
    const end = i + 5 + 4 * n - 1;
    for (let j = i; j < end; j++) {
      const [a, b] = [got[j], expected[j]];
      if (Object.is(a, b)) continue;
      const timed = j === i + 4 || j >= i + 5 + 3 * n; // time, or a speed
      if (timed) worst = Math.max(worst, Math.abs(a - b) / Math.abs(b));
      else identical = false;
    }
    i = end;
  }
  return { identicalTracks: identical, speedsMaxRelDiff: worst };
}

/** Rounds of native and WASM walks, alternating: both see the same machine, minute by minute. */
const ROUNDS = 3;
/**
 * Walks per round on each side: the native `--walk-only` run times the best of its
 * WALK_ROUNDS (2, examples/bench.rs), so WASM walks as often; with one walk a round, its
 * best came from half as many tries as native's (ratios 0.51-0.87 run to run).
 */
const WALKS_PER_ROUND = 2;

/** The native bench's walk of the same starts (`--walk-only`: loads once, best of its rounds). */
interface NativeWalk {
  crossings: number;
  walkMs: number;
  walkCpuMs: number;
}

/** Sum of the steps of every track in a traceMany array. */
function crossings(flat: Float64Array): number {
  let total = 0;
  for (let i = 0; i < flat.length;) {
    const points = flat[i];
    total += flat[i + 2];
    i += 5 + 4 * points - 1;
  }
  return total;
}

describe("walk figures", () => {
  it("traces the native bench's starts in WASM with identical tracks", async () => {
    await initNode();
    const figures = native();
    const walkOnly = figures as NativeFigures & {
      nativeClosestMs: number;
      nativeWalkOnlyCrossingsPerSec: number;
      nativeSidewaysCrossingsPerSec: number;
    };
    const starts = f64File("starts.f64");
    const expected = f64File("tracks.f64");
    const surface = Surface.fromBytes(sphereBytes());
    let tracks: Float64Array = new Float64Array();
    // CPU times compared (the machine is shared: wall time counts whatever else runs).
    const best = { cpu: Infinity, wall: Infinity, nativeCpu: Infinity, nativeWall: Infinity };
    for (let round = 0; round < ROUNDS; round++) {
      const nativeWalk = nativeRun<NativeWalk>("--walk-only", starts.length / 3);
      expect(nativeWalk.crossings).toBe(figures.crossings);
      best.nativeCpu = Math.min(best.nativeCpu, nativeWalk.walkCpuMs);
      best.nativeWall = Math.min(best.nativeWall, nativeWalk.walkMs);
      for (let walk = 0; walk < WALKS_PER_ROUND; walk++) {
        let wall = 0;
        best.cpu = Math.min(
          best.cpu,
          cpuMs(() => (wall = timeMs(() => (tracks = traceMany(surface, starts))))),
        );
        best.wall = Math.min(best.wall, wall);
      }
    }
    surface.free();
    const { identicalTracks, speedsMaxRelDiff } = compareTracks(tracks, expected);
    const steps = crossings(tracks);
    expect(steps).toBe(figures.crossings);
    const perSec = (ms: number) => Math.round(steps / (ms / 1000));
    const [wasmCrossingsPerSec, nativeCrossingsPerSec] = [perSec(best.cpu), perSec(best.nativeCpu)];
    const walk = {
      triangles: figures.triangles,
      traces: starts.length / 3,
      crossings: steps,
      nativeCrossingsPerSec,
      // The native traces' time less their closest points (timed alone, same starts,
      // same order): the walk itself.
      nativeClosestMs: walkOnly.nativeClosestMs,
      nativeWalkOnlyCrossingsPerSec: walkOnly.nativeWalkOnlyCrossingsPerSec,
      // The same starts with gravity along −x (CPU time, native bench): the −y figure
      // runs down the bench sphere's meridians, edge by edge, into its 708-face pole.
      nativeSidewaysCrossingsPerSec: walkOnly.nativeSidewaysCrossingsPerSec,
      wasmCrossingsPerSec,
      ratio: +(wasmCrossingsPerSec / nativeCrossingsPerSec).toFixed(2),
      timing: `CPU time, best of ${ROUNDS} rounds of ${WALKS_PER_ROUND} walks a side, native and WASM alternating`,
      nativeWallCrossingsPerSec: perSec(best.nativeWall),
      wasmWallCrossingsPerSec: perSec(best.wall),
      identicalTracks,
      speedsMaxRelDiff,
    };
    recordResults("walk", walk);
    console.table(walk);
  });
});
