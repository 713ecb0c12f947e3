// How the bench times a run: wall time for whole-batch runs on an idle machine, CPU time
// (process.cpuUsage, user + system) where the machine is shared and wall time would count
// whatever else runs.

/** Milliseconds `run` takes (once: these are long, whole-batch runs). */
export function timeMs(run: () => void): number {
  const t0 = performance.now();
  run();
  return performance.now() - t0;
}

/** CPU ms (user + system) that `run` takes. */
export function cpuMs(run: () => void): number {
  const t0 = process.cpuUsage();
  run();
  const used = process.cpuUsage(t0);
  return (used.user + used.system) / 1000;
}
