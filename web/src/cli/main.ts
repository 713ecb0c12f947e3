// `bloodstream info FILE`, `bloodstream trace FILE --at X,Y,Z` (JSON on stdout) and
// `bloodstream simulate FILE --script S.json` (JSON lines: every event, then the
// ledger) or `--script LOG.jsonl` (an exercise log the demo downloaded: its totals
// replayed, exit 1 when they differ from the log's); bad input exits 2 with one
// `error:` line on stderr.
import { createHash } from "node:crypto";
import {
  DEFAULT_MAX_BYTES,
  initNode,
  parseReplayScript,
  simulate,
  Surface,
  trace,
  type SurfaceOptions,
  type TraceOptions,
} from "../core/node.js";
import { parseArgs, parseNumber, parseVec3, UsageError } from "./args.js";
import { readModel, readSibling } from "./files.js";
import { isExerciseLog, replayExerciseLog, ReplayMismatch } from "./replay.js";

const USAGE = `usage:
  bloodstream info FILE [--units m|cm|mm|auto] [--weld T] [--max-bytes N] [--max-triangles N]
  bloodstream trace FILE --at X,Y,Z [--gravity X,Y,Z] [--c1 V] [--c2 V]
                    [--speed-model closed-form|inertial] [--drag V]
                    [--max-steps N] [--max-length M] [--max-time S]
                    [--units m|cm|mm|auto] [--weld T] [--max-bytes N] [--max-triangles N]
  bloodstream simulate FILE --script S.json [--units m|cm|mm|auto] [--max-bytes N]
                    replays timed cuts, gravity changes and tools: one JSON event per
                    line (cut, stop, pool, spill, drip, land, floor, lost, drain, clot,
                    suction, gauze, pressure, release, clip, cautery, remove, reform,
                    rejoin), then {"ledger": …} (mL) and the simulated time.
                    S.jsonl: an exercise log (the demo's download): prints its replayed
                    {"totals", "ledger", "time", "logged"}; exit 1 if they differ.
Lengths are meters: a model in other --units is scaled to meters (--at too is in meters).
FILE is .glb, .gltf (external buffers read only from its folder), .stl or .obj.`;

const VALUE_OPTIONS = new Set([
  "at",
  "gravity",
  "c1",
  "c2",
  "speed-model",
  "drag",
  "max-steps",
  "max-length",
  "max-time",
  "weld",
  "max-bytes",
  "max-triangles",
  "units",
  "script",
]);
const FLAGS = new Set(["help"]);
const LOAD_OPTIONS = new Set(["weld", "max-bytes", "max-triangles", "units"]);

export async function runCli(argv: string[]): Promise<number> {
  try {
    const args = parseArgs(argv, VALUE_OPTIONS, FLAGS);
    if (args.options.has("help") || args.command === "help") {
      console.log(USAGE);
      return 0;
    }
    await initNode();
    if (args.command === "simulate") {
      for (const line of simulateFile(args.positionals, args.options)) console.log(JSON.stringify(line));
      return 0;
    }
    console.log(JSON.stringify(execute(args.command, args.positionals, args.options)));
    return 0;
  } catch (error) {
    const message = error instanceof Error ? error.message : String(error);
    console.error(`error: ${message.split("\n")[0]}`);
    if (error instanceof UsageError) console.error(USAGE);
    return error instanceof ReplayMismatch ? 1 : 2;
  }
}

function execute(command: string | undefined, positionals: string[], options: Map<string, string>): unknown {
  if (command !== "info" && command !== "trace") {
    throw new UsageError(command ? `unknown command "${command}"` : "missing command");
  }
  if (positionals.length !== 1) throw new UsageError(`${command} takes one FILE`);
  const unused = command === "info" ? [...options.keys()].find((name) => !LOAD_OPTIONS.has(name)) : undefined;
  if (unused) throw new UsageError(`info does not take --${unused}`);
  const surface = loadSurface(positionals[0], options);
  try {
    return command === "info" ? surface.info() : traceFrom(surface, options);
  } finally {
    surface.free();
  }
}

/** `simulate`: the script's events, then its ledger. The model must match the script's hash if it gives one. */
function simulateFile(positionals: string[], options: Map<string, string>): unknown[] {
  if (positionals.length !== 1) throw new UsageError("simulate takes one FILE");
  const path = options.get("script");
  if (path === undefined) throw new UsageError("simulate needs --script S.json");
  const unused = [...options.keys()].find((name) => !["script", "units", "max-bytes"].includes(name));
  if (unused) throw new UsageError(`simulate does not take --${unused}`);
  const text = new TextDecoder().decode(readModel(path, 64 * 1024 * 1024));
  const file = positionals[0];
  const bytes = readModel(file, optionalNumber(options)("max-bytes") ?? DEFAULT_MAX_BYTES);
  const hash = createHash("sha256").update(bytes).digest("hex");
  const load = (recorded: { modelSha256?: string; units?: SurfaceOptions["units"] }) => {
    if (recorded.modelSha256 && recorded.modelSha256 !== hash) {
      throw new Error(`the script was recorded on another model (sha256 ${recorded.modelSha256}, ${file} has ${hash})`);
    }
    return Surface.fromBytes(bytes, {
      units: units(options.get("units")) ?? recorded.units,
      resolve: (p, byteLength) => readSibling(file, p, byteLength),
    });
  };
  if (isExerciseLog(text)) return [replayExerciseLog(text, load)];
  const script = parseReplayScript(text);
  const surface = load(script);
  try {
    const result = simulate(surface, script);
    return [...result.events, { ledger: result.ledger, time: result.time }];
  } finally {
    surface.free();
  }
}

function loadSurface(file: string, options: Map<string, string>): Surface {
  const number = optionalNumber(options);
  const bytes = readModel(file, number("max-bytes") ?? DEFAULT_MAX_BYTES);
  return Surface.fromBytes(bytes, {
    weldTolerance: number("weld"),
    maxTriangles: number("max-triangles"),
    units: units(options.get("units")),
    resolve: (path, byteLength) => readSibling(file, path, byteLength),
  });
}

function units(text: string | undefined): SurfaceOptions["units"] {
  if (text === undefined || ["m", "cm", "mm", "auto"].includes(text)) return text as SurfaceOptions["units"];
  throw new UsageError(`--units must be m, cm, mm or auto, got "${text}"`);
}

function optionalNumber(options: Map<string, string>): (name: string) => number | undefined {
  return (name) => {
    const text = options.get(name);
    return text === undefined ? undefined : parseNumber(name, text);
  };
}

function traceFrom(surface: Surface, options: Map<string, string>): unknown {
  const at = options.get("at");
  if (at === undefined) throw new UsageError("trace needs --at X,Y,Z");
  return trace(surface, parseVec3("at", at), traceOptions(options));
}

function traceOptions(options: Map<string, string>): TraceOptions {
  const number = optionalNumber(options);
  const gravity = options.get("gravity");
  const model = options.get("speed-model");
  if (model !== undefined && model !== "closed-form" && model !== "inertial") {
    throw new UsageError(`--speed-model must be closed-form or inertial, got "${model}"`);
  }
  return {
    gravity: gravity === undefined ? undefined : parseVec3("gravity", gravity),
    c1: number("c1"),
    c2: number("c2"),
    speedModel: model,
    drag: number("drag"),
    maxSteps: number("max-steps"),
    maxLength: number("max-length"),
    maxTime: number("max-time"),
  };
}
