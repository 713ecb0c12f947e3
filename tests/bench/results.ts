// The figures `npm run bench` writes to bench/results.json, so runs can be compared. Each
// bench records its own section; sections from other benches in the file are kept.
import { existsSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

export const RESULTS_PATH = join(dirname(fileURLToPath(import.meta.url)), "..", "..", "bench", "results.json");

type Section = Record<string, unknown>;

/** Merge `values` into `section` of bench/results.json (creating the file). */
export function recordResults(section: string, values: Section): void {
  const all: Record<string, Section> = existsSync(RESULTS_PATH) ? JSON.parse(readFileSync(RESULTS_PATH, "utf8")) : {};
  all[section] = { ...(all[section] ?? {}), ...values };
  mkdirSync(dirname(RESULTS_PATH), { recursive: true });
  writeFileSync(RESULTS_PATH, `${JSON.stringify(all, null, 2)}\n`);
}
