#!/usr/bin/env node
// Fuzzing campaign over the cargo-fuzz targets in wasm-core/fuzz (not part of npm test).
//
//   node web/scripts/fuzz.mjs [seconds-per-target] [target...] [--debug-assertions] [--keep-going] [-- libFuzzer args]
//
// Runs each target in turn (default: all of `cargo fuzz list`, 600 s each) as
//   cargo +nightly fuzz run TARGET fuzz/corpus/TARGET fuzz/seeds/TARGET -- \
//     -max_total_time=S -rss_limit_mb=2048 -timeout=10 -report_slow_units=1 -print_final_stats=1
// then prints, per target, the executions (libFuzzer's final stats) and whether it
// crashed (crash, timeout, OOM, leak), with the artifact path. Inputs slower than
// 1 s are listed too (libFuzzer writes them as slow-unit-* artifacts).
//   --debug-assertions  build with -a (overflow checks, debug_assert!)
//   --keep-going        -fork=1 and ignore crashes/timeouts/OOMs: collect them all
// Needs the nightly toolchain and cargo-fuzz (see wasm-core/fuzz/README.md).
// Exit status: 0 when no target found anything, 1 otherwise, 2 on a usage error.
import { spawn, spawnSync } from "node:child_process";
import { existsSync, mkdirSync, createWriteStream } from "node:fs";
import { dirname, join, relative } from "node:path";
import { fileURLToPath } from "node:url";

const root = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const core = join(root, "wasm-core");
const fuzzDir = join(core, "fuzz");

const argv = process.argv.slice(2);
const dash = argv.indexOf("--");
const extra = dash >= 0 ? argv.slice(dash + 1) : [];
const args = dash >= 0 ? argv.slice(0, dash) : argv;
const flags = new Set(args.filter((a) => a.startsWith("--")));
const words = args.filter((a) => !a.startsWith("--"));
for (const f of flags) {
  if (!["--debug-assertions", "--keep-going"].includes(f)) usage(`unknown option ${f}`);
}
let seconds = 600;
if (words.length && /^\d+$/.test(words[0])) seconds = Number(words.shift());
if (!(seconds > 0)) usage("seconds-per-target must be a positive integer");

function usage(message) {
  console.error(`fuzz.mjs: ${message}`);
  console.error(
    "usage: node web/scripts/fuzz.mjs [seconds-per-target] [target...] [--debug-assertions] [--keep-going] [-- libFuzzer args]",
  );
  process.exit(2);
}

const listed = spawnSync("cargo", ["+nightly", "fuzz", "list"], { cwd: core, encoding: "utf8" });
if (listed.status !== 0) {
  console.error(listed.stderr || listed.error?.message);
  console.error(
    "fuzz.mjs: `cargo +nightly fuzz list` failed; install with\n" +
      "  rustup toolchain install nightly --profile minimal && cargo install cargo-fuzz",
  );
  process.exit(2);
}
const all = listed.stdout.split(/\s+/).filter(Boolean);
const targets = words.length ? words : all;
for (const t of targets) if (!all.includes(t)) usage(`no target ${t} (targets: ${all.join(", ")})`);

const results = [];
for (const target of targets) results.push(await run(target));

console.log("\n== fuzz summary (" + seconds + " s per target) ==");
const rows = [["target", "seconds", "executions", "exec/s", "result", "artifacts"]];
for (const r of results) {
  rows.push([
    r.target,
    String(r.seconds),
    String(r.execs ?? "?"),
    String(r.rate ?? "?"),
    r.verdict,
    [...r.artifacts, ...r.slow.map((s) => `${s} (slow)`)].map((p) => relative(root, p)).join(" ") || "-",
  ]);
}
const widths = rows[0].map((_, i) => Math.max(...rows.map((row) => row[i].length)));
for (const row of rows) console.log(row.map((c, i) => (i === row.length - 1 ? c : c.padEnd(widths[i]))).join("  "));
process.exit(results.some((r) => r.verdict !== "ok" || r.slow.length) ? 1 : 0);

function run(target) {
  const corpus = join(fuzzDir, "corpus", target);
  const seeds = join(fuzzDir, "seeds", target);
  const artifacts = join(fuzzDir, "artifacts", target);
  mkdirSync(corpus, { recursive: true });
  mkdirSync(artifacts, { recursive: true });
  const cargoArgs = ["+nightly", "fuzz", "run"];
  if (flags.has("--debug-assertions")) cargoArgs.push("--debug-assertions");
  cargoArgs.push(target, corpus);
  if (existsSync(seeds)) cargoArgs.push(seeds);
  const libfuzzer = [
    `-max_total_time=${seconds}`,
    "-rss_limit_mb=2048",
    "-timeout=10",
    "-report_slow_units=1",
    "-print_final_stats=1",
  ];
  if (flags.has("--keep-going")) libfuzzer.push("-fork=1", "-ignore_crashes=1", "-ignore_timeouts=1", "-ignore_ooms=1");
  cargoArgs.push("--", ...libfuzzer, ...extra);
  // Not in artifacts/: cargo fuzz takes the newest file there for the failing input.
  mkdirSync(join(fuzzDir, "logs"), { recursive: true });
  const log = join(fuzzDir, "logs", `${target}.log`);
  console.log(`\n== ${target}: cargo ${cargoArgs.join(" ")}\n   (log: ${relative(root, log)})`);
  const out = createWriteStream(log);
  const started = Date.now();
  return new Promise((resolve) => {
    const child = spawn("cargo", cargoArgs, { cwd: core, stdio: ["ignore", "pipe", "pipe"] });
    let text = "";
    const take = (chunk) => {
      const s = chunk.toString();
      text += s;
      out.write(s);
      // Progress lines go to the terminal as they come, shortened.
      for (const line of s.split("\n")) {
        if (
          /^(#\d+\s+(INITED|DONE|pulse)|==\d+==|SUMMARY|Test unit written|artifact_prefix|Slowest unit|error)/.test(
            line,
          )
        ) {
          console.log(`   ${line.slice(0, 160)}`);
        }
      }
    };
    child.stdout.on("data", take);
    child.stderr.on("data", take);
    child.on("close", (code, signal) => {
      out.end();
      resolve(summarize(target, text, code, signal, (Date.now() - started) / 1000));
    });
  });
}

function summarize(target, text, code, signal, wall) {
  const stat = (name) => text.match(new RegExp(`stat::${name}:\\s+(\\d+)`))?.[1];
  // Fork mode prints no final stats; the last status line has the count.
  const status = [...text.matchAll(/^#(\d+)\s+\S+.*?exec\/s:\s*(\d+)/gm)].at(-1);
  const execs = stat("number_of_executed_units") ?? status?.[1];
  const rate = stat("average_exec_per_sec") ?? status?.[2];
  const artifacts = [...new Set([...text.matchAll(/Test unit written to (\S+)/g)].map((m) => m[1]))].filter(
    (p) => !/slow-unit-/.test(p),
  );
  const slow = [...new Set([...text.matchAll(/Test unit written to (\S*slow-unit-\S+)/g)].map((m) => m[1]))];
  let verdict = "ok";
  if (/ERROR: libFuzzer: timeout/.test(text)) verdict = "timeout";
  else if (/ERROR: libFuzzer: out-of-memory|malloc\(\d+\) exceeds|rss limit/.test(text)) verdict = "oom";
  else if (/ERROR: LeakSanitizer/.test(text)) verdict = "leak";
  else if (/panicked at|ERROR: libFuzzer: deadly signal|ERROR: AddressSanitizer/.test(text)) verdict = "crash";
  else if (code !== 0) verdict = `exit ${code ?? signal}`;
  if (flags.has("--keep-going")) {
    const crashes = text.match(/oom\/timeout\/crash:\s*(\d+)\/(\d+)\/(\d+)/g)?.at(-1);
    if (crashes && !/ 0\/0\/0$/.test(crashes)) verdict = crashes;
  }
  const r = { target, seconds, wall, execs, rate, verdict, artifacts, slow };
  const panic = text.match(/panicked at ([^\n]+)\n([^\n]*)/);
  console.log(
    `-- ${target}: ${execs ?? "?"} executions in ${wall.toFixed(0)} s, ${verdict}` +
      (artifacts.length ? `, artifact ${artifacts.map((p) => relative(root, p)).join(", ")}` : "") +
      (panic ? `\n   panic at ${panic[1]} ${panic[2]}` : ""),
  );
  for (const s of slow) console.log(`   slow input (> 1 s): ${relative(root, s)}`);
  return r;
}
