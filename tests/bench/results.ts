// The figures `npm run bench` writes to bench/results.json, so runs can be compared. Each
// bench records its own section, whole, with the time it was measured; sections from other
// benches in the file are kept (a partial run, `--core-only`, leaves the others as they were).
import { existsSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

export const RESULTS_PATH = join(dirname(fileURLToPath(import.meta.url)), "..", "..", "bench", "results.json");

type Section = Record<string, unknown>;

/**
 * `section` of bench/results.json becomes `values` and when they were measured (creating the
 * file): replaced, not merged, so no figure of an earlier run lingers beside this run's.
 */
export function recordResults(section: string, values: Section): void {
  const all: Record<string, Section> = existsSync(RESULTS_PATH) ? JSON.parse(readFileSync(RESULTS_PATH, "utf8")) : {};
  all[section] = { ...values, measuredAt: new Date().toISOString() };
  mkdirSync(dirname(RESULTS_PATH), { recursive: true });
  writeFileSync(RESULTS_PATH, `${JSON.stringify(all, null, 2)}\n`);
}
