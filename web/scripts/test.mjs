// `npm test`: builds what is missing, then runs every check and test in order,
// and closes with the total count of tests that ran.
import { spawn } from "node:child_process";
import { existsSync } from "node:fs";
import { join } from "node:path";
import { CORE, ROOT, buildSite, ensureBuilt, npmBin, run } from "./toolchain.mjs";

const CHROMIUM = "/usr/bin/chromium";

/** The end-to-end test drives Debian's Chromium; install it when we may. */
function ensureChromium() {
  if (existsSync(CHROMIUM)) return;
  if (process.getuid?.() !== 0) throw new Error(`${CHROMIUM} is missing: install Debian's chromium package`);
  run("apt-get", ["update"]);
  run("apt-get", ["install", "-y", "--no-install-recommends", "chromium"]);
}

const totals = { passed: 0, failed: 0 };

/** Runs a test runner, echoing its output, and adds up what it says it ran. */
function runCounted(cmd, args, options = {}) {
  return new Promise((resolve, reject) => {
    const child = spawn(cmd, args, { cwd: ROOT, stdio: ["ignore", "pipe", "inherit"], ...options });
    let text = "";
    child.stdout.on("data", (chunk) => {
      process.stdout.write(chunk);
      text += chunk;
    });
    child.on("error", reject);
    child.on("close", (status) => {
      count(text.replace(/\x1b\[[0-9;]*m/g, ""));
      if (status === 0) resolve();
      else reject(new Error(`failed (exit ${status}): ${cmd} ${args.join(" ")}`));
    });
  });
}

function count(text) {
  for (const m of text.matchAll(/test result: \w+\. (\d+) passed; (\d+) failed/g)) {
    totals.passed += Number(m[1]);
    totals.failed += Number(m[2]);
  }
  const vitest = text.match(/Tests\s+(?:(\d+) failed \| )?(\d+) passed/);
  if (vitest) {
    totals.failed += Number(vitest[1] ?? 0);
    totals.passed += Number(vitest[2]);
  }
}

const vitest = (config) => runCounted(npmBin("vitest"), ["run", "--config", join(ROOT, "tests", ...config)]);

const stages = [
  ["build", () => (ensureBuilt(), buildSite())],
  ["cargo fmt", () => run("cargo", ["fmt", "--check"], { cwd: CORE })],
  [
    "cargo clippy (native, and the WASM build's SIMD code)",
    () => {
      run("cargo", ["clippy", "--all-targets", "--", "-D", "warnings"], { cwd: CORE });
      run("cargo", ["clippy", "--lib", "--target", "wasm32-unknown-unknown", "--", "-D", "warnings"], { cwd: CORE });
    },
  ],
  ["cargo test", () => runCounted("cargo", ["test"], { cwd: CORE })],
  ["tsc", () => run(npmBin("tsc"), ["--noEmit", "-p", join(ROOT, "tsconfig.json")])],
  ["prettier", () => run(npmBin("prettier"), ["--check", "web", "tests", "README.md"])],
  ["vitest (node)", () => vitest(["vitest.config.ts"])],
  ["chromium", () => ensureChromium()],
  ["vitest (e2e)", () => vitest(["e2e", "vitest.config.ts"])],
  ["vitest (package: packed, installed in a host, under a strict CSP)", () => vitest(["package", "vitest.config.ts"])],
];

/** Seconds each stage took, printed at the end: where a slow run spent its time. */
const took = [];
const seconds = (since) => Math.round((Date.now() - since) / 1000);

for (const [name, stage] of stages) {
  console.log(`\n=== ${name} ===`);
  const start = Date.now();
  try {
    await stage();
    took.push(`${name}: ${seconds(start)} s`);
  } catch (error) {
    console.error(`\nnpm test failed at "${name}": ${error.message}`);
    console.log(`total: ${totals.passed} passed, ${Math.max(1, totals.failed)} failed`);
    process.exit(1);
  }
}
console.log(`\nall ${stages.length} stages passed`);
console.log(took.map((line) => `  ${line}`).join("\n"));
console.log(`total: ${totals.passed} passed, ${totals.failed} failed`);
