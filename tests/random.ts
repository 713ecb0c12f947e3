// Deterministic inputs for tests and benchmarks.

/** A deterministic generator in [0, 1) (exact integer LCG). */
export function lcg(seed: number): () => number {
  let s = seed;
  return () => (s = (Math.imul(s, 1103515245) + 12345) >>> 1) / 2 ** 31;
}
