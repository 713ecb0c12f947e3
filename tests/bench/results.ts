// The figures `npm run bench` writes to bench/results.json, so runs can be compared. Each
// bench records its own section, whole, with the time it was measured; sections from other
// benches in the file are kept (a partial run, `--core-only`, leaves the others as they were).
// Each section also says which machine measured it: the ratios against the JavaScript stack
// move with the host (a CPU on which V8's JIT code runs faster narrows them).
import { existsSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { cpus, totalmem } from "node:os";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

export const RESULTS_PATH = join(dirname(fileURLToPath(import.meta.url)), "..", "..", "bench", "results.json");

type Section = Record<string, unknown>;

const CPU0_CACHES = "/sys/devices/system/cpu/cpu0/cache";

/** The CPU's data cache sizes (Linux's sysfs, e.g. "L1 48K, L2 2048K, L3 491520K"), or "" where unknown. */
function cacheSizes(): string {
  const sizes: string[] = [];
  try {
    for (let i = 0; existsSync(join(CPU0_CACHES, `index${i}`)); i++) {
      const read = (name: string) => readFileSync(join(CPU0_CACHES, `index${i}`, name), "utf8").trim();
      if (read("type") !== "Instruction") sizes.push(`L${read("level")} ${read("size")}`);
    }
  } catch {
    return ""; // another layout: the host is described without its caches
  }
  return sizes.join(", ");
}

/** The machine the figures come from: CPU, cores, caches, memory, Node and V8. */
export function hostDescription(): string {
  const cpu = cpus();
  const memory = `${(totalmem() / 2 ** 30).toFixed(1)} GiB`;
  const caches = cacheSizes();
  const engine = `node ${process.version} (V8 ${process.versions.v8})`;
  return [cpu[0]?.model ?? "unknown CPU", `${cpu.length} logical cores`, caches, memory, engine]
    .filter((part) => part !== "")
    .join(", ");
}

/**
 * `section` of bench/results.json becomes `values`, when they were measured and on which
 * host (creating the file): replaced, not merged, so no figure of an earlier run lingers
 * beside this run's.
 */
export function recordResults(section: string, values: Section): void {
  const all: Record<string, Section> = existsSync(RESULTS_PATH) ? JSON.parse(readFileSync(RESULTS_PATH, "utf8")) : {};
  all[section] = { ...values, measuredAt: new Date().toISOString(), host: hostDescription() };
  mkdirSync(dirname(RESULTS_PATH), { recursive: true });
  writeFileSync(RESULTS_PATH, `${JSON.stringify(all, null, 2)}\n`);
}
