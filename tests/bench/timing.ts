// How the bench times a run: wall time for whole-batch runs on an idle machine, CPU time
// (process.cpuUsage, user + system) where the machine is shared and wall time would count
// whatever else runs.

/** Milliseconds `run` takes (once: these are long, whole-batch runs). */
export function timeMs(run: () => void): number {
  const t0 = performance.now();
  run();
  return performance.now() - t0;
}

/** CPU ms (user + system) of this process since `start` (a `process.cpuUsage()`). */
function cpuMsSince(start: NodeJS.CpuUsage): number {
  const used = process.cpuUsage(start);
  return (used.user + used.system) / 1000;
}

/** CPU ms (user + system) that `run` takes. */
export function cpuMs(run: () => void): number {
  const t0 = process.cpuUsage();
  run();
  return cpuMsSince(t0);
}

/**
 * An upper bound of the main thread's own ms in `run`: process CPU time also counts V8's
 * helper threads (concurrent GC marking, background JIT compiles, which do not block the
 * page: a catch-up update measured 66 ms of process CPU in 34 ms of wall time), and wall
 * time counts what other processes took; the main thread's own time is at most either.
 */
export function mainThreadMs(run: () => void): { ms: number; processCpuMs: number } {
  const [t0, c0] = [performance.now(), process.cpuUsage()];
  run();
  const processCpuMs = cpuMsSince(c0);
  return { ms: Math.min(performance.now() - t0, processCpuMs), processCpuMs };
}
