// `npm run bench`: the figures of issue 9, measured side by side, printed as a table and
// written to bench/results.json (sections "surface" and "walk" from the core, "frame" from
// the render bench), so runs can be compared. A few minutes; not part of `npm test`.
//
//   1. the bench organ (1,002,528 triangles) is generated into tests/output/bench/;
//   2. the native bench (cargo example) loads it, traces 2,000 starts, queries it;
//   3. vitest's bench mode runs tests/bench/*.bench.ts (render: the "frame" section);
//   4. tests/bench/*.figures.ts load it cold in WASM and with the three.js stack, compare
//      queries with MeshBVH and the WASM walk with the native one; browser.figures.ts runs
//      the built site (dist/site) in headless Chromium (the "browser" section).
import { existsSync, mkdirSync, readFileSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import { spawnSync } from "node:child_process";
import { CORE, ROOT, buildSite, ensureBuilt, main, npmBin, run } from "./toolchain.mjs";

const OUT = join(ROOT, "tests", "output", "bench");
const SPHERE = join(OUT, "sphere-1m.glb");
const RESULTS = join(ROOT, "bench", "results.json");
const TRACES = "2000";

function nativeBench() {
  run("cargo", ["build", "--release", "--example", "bench"], { cwd: CORE });
  const exe = join(CORE, "target", "release", "examples", "bench");
  const result = spawnSync(exe, [SPHERE, TRACES, OUT], { encoding: "utf8" });
  if (result.status !== 0) throw new Error(`native bench failed: ${result.stderr}`);
  writeFileSync(join(OUT, "native.json"), result.stdout);
}

/** One table of every recorded figure, section by section. */
function printTable() {
  if (!existsSync(RESULTS)) return;
  const all = JSON.parse(readFileSync(RESULTS, "utf8"));
  const rows = [];
  for (const [section, values] of Object.entries(all)) {
    for (const [key, value] of Object.entries(values)) {
      rows.push(`${section.padEnd(8)} ${key.padEnd(24)} ${typeof value === "object" ? JSON.stringify(value) : value}`);
    }
  }
  console.log(`\n${"section".padEnd(8)} ${"figure".padEnd(24)} value\n${rows.join("\n")}\n(${RESULTS})`);
}

main("npm run bench", () => {
  ensureBuilt();
  buildSite();
  mkdirSync(OUT, { recursive: true });
  if (!existsSync(SPHERE)) run(process.execPath, [join(ROOT, "web", "scripts", "bench-sphere.mjs"), SPHERE]);
  nativeBench();
  const only = process.argv.includes("--core-only");
  if (!only) run(npmBin("vitest"), ["bench", "--run", "--config", join(ROOT, "tests", "vitest.config.ts")]);
  run(npmBin("vitest"), ["run", "--config", join(ROOT, "tests", "bench", "core-figures.config.ts")]);
  printTable();
});
