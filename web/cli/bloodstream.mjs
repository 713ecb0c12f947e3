#!/usr/bin/env node
// `npx bloodstream`: builds on first use, then runs the compiled CLI.
import { existsSync } from "node:fs";
import { spawnSync } from "node:child_process";
import { fileURLToPath } from "node:url";

const main = new URL("../dist/cli/main.js", import.meta.url);
if (!existsSync(fileURLToPath(main))) {
  const build = fileURLToPath(new URL("../scripts/build.mjs", import.meta.url));
  const result = spawnSync(process.execPath, [build], { stdio: ["ignore", process.stderr, process.stderr] });
  if (result.status !== 0) {
    console.error("error: could not build the bloodstream CLI (see above)");
    process.exit(2);
  }
}
const { runCli } = await import(main.href);
process.exitCode = await runCli(process.argv.slice(2));
