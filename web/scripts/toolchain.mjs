// Installs what a fresh machine lacks and rebuilds what is stale. No npm deps:
// this runs before `npm ci` may have happened.
import { execFileSync, spawnSync } from "node:child_process";
import { existsSync, readFileSync, readdirSync, statSync, mkdirSync, cpSync } from "node:fs";
import { join, dirname } from "node:path";
import { fileURLToPath } from "node:url";

export const ROOT = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
export const CORE = join(ROOT, "wasm-core");
export const PKG = join(ROOT, "web", "src", "wasm", "pkg");
const WASM_TARGET = "wasm32-unknown-unknown";
const BIN = join(ROOT, "node_modules", ".bin");

/** Runs a command in the foreground; throws with the command line if it fails. */
export function run(cmd, args, options = {}) {
  const result = spawnSync(cmd, args, { stdio: "inherit", cwd: ROOT, ...options });
  if (result.error) throw new Error(`${cmd}: ${result.error.message}`);
  if (result.status !== 0) throw new Error(`failed (exit ${result.status}): ${cmd} ${args.join(" ")}`);
}

export function npmBin(name) {
  return join(BIN, name);
}

function output(cmd, args) {
  try {
    return execFileSync(cmd, args, { encoding: "utf8", stdio: ["ignore", "pipe", "ignore"] });
  } catch {
    return "";
  }
}

export function ensureNodeModules() {
  if (!existsSync(join(ROOT, "node_modules", ".package-lock.json"))) run("npm", ["ci", "--no-audit", "--no-fund"]);
}

function ensureWasmTarget() {
  if (!output("rustup", ["target", "list", "--installed"]).split("\n").includes(WASM_TARGET)) {
    run("rustup", ["target", "add", WASM_TARGET]);
  }
}

/** The wasm-bindgen version Cargo.lock pins; the CLI must match it exactly. */
export function lockedWasmBindgenVersion() {
  const lock = readFileSync(join(CORE, "Cargo.lock"), "utf8");
  const match = lock.match(/name = "wasm-bindgen"\nversion = "([^"]+)"/);
  if (!match) throw new Error("wasm-core/Cargo.lock does not name wasm-bindgen");
  return match[1];
}

function ensureWasmBindgenCli() {
  const version = lockedWasmBindgenVersion();
  if (output("wasm-bindgen", ["--version"]).trim() === `wasm-bindgen ${version}`) return;
  // --locked fails here: the CLI's lock names a crate version this registry lacks.
  run("cargo", ["install", "wasm-bindgen-cli", "--version", version]);
}

function newestMtime(path) {
  const stat = statSync(path);
  if (!stat.isDirectory()) return stat.mtimeMs;
  return Math.max(stat.mtimeMs, ...readdirSync(path).map((name) => newestMtime(join(path, name))));
}

function isStale(output, inputs) {
  if (!existsSync(output)) return true;
  const built = statSync(output).mtimeMs;
  return inputs.some((input) => existsSync(input) && newestMtime(input) > built);
}

const WASM_OUT = join(PKG, "bloodstream_core_bg.wasm");
const WASM_OPT_FEATURES = [
  "--enable-bulk-memory",
  "--enable-nontrapping-float-to-int",
  "--enable-sign-ext",
  "--enable-mutable-globals",
  "--enable-reference-types",
  "--enable-multivalue",
  "--enable-simd",
];

function buildWasm() {
  const inputs = [join(CORE, "src"), join(CORE, "Cargo.toml"), join(CORE, "Cargo.lock"), join(CORE, ".cargo")];
  if (!isStale(WASM_OUT, inputs)) return;
  run("cargo", ["build", "--release", "--lib", "--target", WASM_TARGET], { cwd: CORE });
  const built = join(CORE, "target", WASM_TARGET, "release", "bloodstream_core.wasm");
  run("wasm-bindgen", ["--target", "web", "--out-dir", PKG, built]);
  // The chunk runners stay functions (see surface/chunks.rs): inlined into their one caller,
  // a build phase would be one long call again, all of it in V8's baseline code.
  const keepChunks = ["--no-inline", "--pass-arg=no-inline@*surface::chunks::*"];
  run(npmBin("wasm-opt"), [...keepChunks, "-O3", ...WASM_OPT_FEATURES, WASM_OUT, "-o", WASM_OUT]);
}

/** The package's built files (what `npm pack` ships) and, in dist/site, the demo site. */
export const DIST = join(ROOT, "dist");
const SRC = join(ROOT, "web", "src");
const LIBRARY = ["core", "render", "stage", "element", "cli", "exercise"].map((dir) => join(SRC, dir));

/** The package's modules: core, add-on, stage, element and CLI compiled to JavaScript + .d.ts, next to a copy of the wasm. */
function buildModules() {
  const entry = join(DIST, "cli", "bin.js");
  const config = join(ROOT, "web", "tsconfig.build.json");
  if (!isStale(entry, [...LIBRARY, WASM_OUT, config])) return;
  run(npmBin("tsc"), ["-p", config]);
  mkdirSync(join(DIST, "wasm"), { recursive: true });
  cpSync(PKG, join(DIST, "wasm", "pkg"), { recursive: true });
}

/** The prebuilt element for plain pages: one ES module importing only "three", its .wasm beside it. */
function buildElementBundle() {
  const out = join(DIST, "bloodstream-organ.js");
  const config = join(ROOT, "web", "vite.element.config.ts");
  if (!isStale(out, [...LIBRARY, WASM_OUT, config])) return;
  run(npmBin("vite"), ["build", "--config", config]);
}

/** The demo site (`npm run build`): dist/site, relative paths, works from any folder. */
export function buildSite() {
  const out = join(DIST, "site", "index.html");
  const inputs = [SRC, join(ROOT, "web", "index.html"), join(ROOT, "web", "element.html"), join(ROOT, "public")];
  const config = join(ROOT, "web", "vite.config.ts");
  if (!isStale(out, [...inputs, WASM_OUT, config])) return;
  run(npmBin("vite"), ["build", "--config", config]);
}

/** Everything `npm start`, `npm test` and the package need, built only when missing or stale. */
export function ensureBuilt() {
  ensureNodeModules();
  ensureWasmTarget();
  ensureWasmBindgenCli();
  buildWasm();
  buildModules();
  buildElementBundle();
}

/** Runs a script's body; a failure is one `error:` line, not a stack trace. */
export function main(name, body) {
  try {
    body();
  } catch (error) {
    console.error(`error: ${name}: ${error.message}`);
    process.exit(1);
  }
}
