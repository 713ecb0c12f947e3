// `npm test`: builds what is missing, then runs every check and test in order.
import { existsSync } from "node:fs";
import { join } from "node:path";
import { CORE, ROOT, ensureBuilt, npmBin, run } from "./toolchain.mjs";

const CHROMIUM = "/usr/bin/chromium";

/** The end-to-end test drives Debian's Chromium; install it when we may. */
function ensureChromium() {
  if (existsSync(CHROMIUM)) return;
  if (process.getuid?.() !== 0) throw new Error(`${CHROMIUM} is missing: install Debian's chromium package`);
  run("apt-get", ["update"]);
  run("apt-get", ["install", "-y", "--no-install-recommends", "chromium"]);
}

const stages = [
  ["build", () => ensureBuilt()],
  ["cargo fmt", () => run("cargo", ["fmt", "--check"], { cwd: CORE })],
  ["cargo clippy", () => run("cargo", ["clippy", "--all-targets", "--", "-D", "warnings"], { cwd: CORE })],
  ["cargo test", () => run("cargo", ["test"], { cwd: CORE })],
  ["tsc", () => run(npmBin("tsc"), ["--noEmit", "-p", join(ROOT, "tsconfig.json")])],
  ["prettier", () => run(npmBin("prettier"), ["--check", "web", "tests"])],
  ["vitest (node)", () => run(npmBin("vitest"), ["run", "--config", join(ROOT, "tests", "vitest.config.ts")])],
  ["chromium", () => ensureChromium()],
  ["vitest (e2e)", () => run(npmBin("vitest"), ["run", "--config", join(ROOT, "tests", "e2e", "vitest.config.ts")])],
];

for (const [name, stage] of stages) {
  console.log(`\n=== ${name} ===`);
  try {
    stage();
  } catch (error) {
    console.error(`\nnpm test failed at "${name}": ${error.message}`);
    process.exit(1);
  }
}
console.log(`\nall ${stages.length} stages passed`);
