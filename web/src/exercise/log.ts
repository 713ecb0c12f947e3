// The exercise's event log: JSON lines, one core call per line, in the order they were
// made, so a replay that makes the same calls on the same model gets the same blood,
// bit for bit (the core is deterministic; the demo's frame times are logged as steps).
//
// FOR THE CLI REPLAY (exercise-core): `bloodstream simulate MODEL --script LOG.jsonl`
// reads this format; `replayLog(surface, parseLog(text))` in ./replay.ts makes the calls
// with the core's public API and returns the totals to print (compare with the "end"
// line's). The format is defined here only: import LogLine / parseLog / LOG_VERSION.
//
// Every line has `t` (exercise seconds: the sum of the steps so far) and `tool`:
//   start    {version, model, modelSha256?, units, scenario?}     first line
//   layer    {layer, options}          a new Bleeding with these options (a cut after the
//                                      bleeding options changed starts one)
//   step     {dt: [s, …]}              every layer steps by each dt in turn
//   gravity  {gravity: [x, y, z]}      world down in the model's frame (the organ turned);
//                                      a layer takes it before its next step or cut when it
//                                      differs by more than GRAVITY_EPSILON2 (as the view does)
//   cut      {layer, source, position, flow, type, lengthMm}   addSource(position, flow);
//                                      `source` is the id it returned
//   hold     {held: "suction" | "gauze"}   the trainee pressed a held tool (no core call:
//                                      the tool-use count); `lift {}` when let go
//   suction  {layer, position, radius, maxMl, removedMl}       suction(position, radius, maxMl)
//            once per layer before each step while held on the tissue (that step's dt is
//            the suction time)
//   gauze    {layer, position, radius, capacityMl, soakedMl}   blot(position, radius, capacityMl)
//   press    {layer, source, factor}   press(source, factor) (pressure held on a source)
//   release  {layer, source}           release(source)
//   clip     {layer, source, position} clip(source)
//   cautery  {layer, source, position} cauterize(source)
//   remove   {layer, source}           removeSource(source) (undo / remove a cut)
//   end      {totals, ledger}          the demo's totals and the layers' summed ledger
// Positions are meters in the model's frame; volumes mL; `layer` counts from 0.
import type { BleedingOptions, FlowOptions, Ledger } from "../core/stream.js";
import type { Unit } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import type { BleedType } from "./presets.js";

/** 2: `lostMl` leaves out the blood of undone cuts (version 1 counted it; both are read). */
export const LOG_VERSION = 2;

/**
 * The blood the trainee lost, mL: what bled, less what went with cuts taken away (an
 * undone cut never happened). A version 1 log counted all that bled.
 */
export function bloodLost(ledger: Ledger, version = LOG_VERSION): number {
  return version >= 2 ? ledger.bled - ledger.removed : ledger.bled;
}

/** The view takes a new gravity when it moved by more than this (squared length). */
export const GRAVITY_EPSILON2 = 1e-18;

/** What an exercise adds up (mL, seconds, counts); the summary shows these. */
export interface Totals {
  /** mL lost from the wounds (`bloodLost`: undone cuts' blood left out). */
  lostMl: number;
  /** mL the suction took. */
  suctionedMl: number;
  /** mL the gauze soaked up. */
  gauzeMl: number;
  /** Seconds the suction was held on the tissue. */
  suctionSeconds: number;
  /** Tool uses: a held tool counts once per press. */
  actions: Record<string, number>;
}

interface Line<T extends string> {
  t: number;
  tool: T;
}

export type LogLine =
  | (Line<"start"> & {
      version: number;
      model: string;
      modelSha256?: string;
      /** The model's unit as loaded (the demo logs the one it chose; "auto" guesses again). */
      units: Unit | "auto";
      scenario?: string;
    })
  | (Line<"layer"> & { layer: number; options: BleedingOptions })
  | (Line<"step"> & { dt: number[] })
  | (Line<"gravity"> & { gravity: Vec3 })
  | (Line<"cut"> & {
      layer: number;
      source: number;
      position: Vec3;
      flow: FlowOptions;
      type: BleedType;
      lengthMm: number;
    })
  | (Line<"hold"> & { held: "suction" | "gauze" })
  | Line<"lift">
  | (Line<"suction"> & { layer: number; position: Vec3; radius: number; maxMl: number; removedMl: number })
  | (Line<"gauze"> & { layer: number; position: Vec3; radius: number; capacityMl: number; soakedMl: number })
  | (Line<"press"> & { layer: number; source: number; factor: number })
  | (Line<"release"> & { layer: number; source: number })
  | (Line<"clip" | "cautery"> & { layer: number; source: number; position: Vec3 })
  | (Line<"remove"> & { layer: number; source: number })
  | (Line<"end"> & { totals: Totals; ledger: Ledger });

export type LogTool = LogLine["tool"];

/** A line as given to `ExerciseLog.add`: without `t` (the log stamps it). */
export type NewLogLine = LogLine extends infer L ? (L extends LogLine ? Omit<L, "t"> : never) : never;

/** Fields each line must have, besides t and tool (a check, not a schema library). */
const FIELDS: Record<LogTool, string[]> = {
  start: ["version", "model", "units"],
  layer: ["layer", "options"],
  step: ["dt"],
  gravity: ["gravity"],
  cut: ["layer", "source", "position", "flow"],
  hold: ["held"],
  lift: [],
  suction: ["layer", "position", "radius", "maxMl"],
  gauze: ["layer", "position", "radius", "capacityMl"],
  press: ["layer", "source", "factor"],
  release: ["layer", "source"],
  clip: ["layer", "source"],
  cautery: ["layer", "source"],
  remove: ["layer", "source"],
  end: ["totals"],
};

/** Steps are batched into one line of at most this many. */
const STEPS_PER_LINE = 120;

/** Records an exercise as it happens; `text()` is the downloadable log. */
export class ExerciseLog {
  readonly lines: LogLine[] = [];
  private time = 0;
  private steps: number[] | null = null;

  /** Exercise seconds: the sum of the steps logged. */
  get t(): number {
    return this.time;
  }

  /** Logs one step of every layer by `dt` seconds. */
  step(dt: number): void {
    if (!this.steps || this.steps.length >= STEPS_PER_LINE) {
      this.steps = [];
      this.lines.push({ t: this.time, tool: "step", dt: this.steps });
    }
    this.steps.push(dt);
    this.time += dt;
  }

  /** Logs a call (its `t` is now). */
  add(line: NewLogLine): LogLine {
    const full = { t: this.time, ...line } as LogLine;
    this.lines.push(full);
    this.steps = null;
    return full;
  }

  /** JSON lines, one per entry, newline-terminated. */
  text(): string {
    return this.lines.map((l) => JSON.stringify(l)).join("\n") + "\n";
  }
}

export class LogError extends Error {
  override name = "LogError";
}

/** Parses a log's JSON lines; throws a LogError naming the line and what is wrong. */
export function parseLog(text: string): LogLine[] {
  const lines: LogLine[] = [];
  text.split("\n").forEach((raw, i) => {
    if (raw.trim() === "") return;
    const where = `log line ${i + 1}`;
    let value: unknown;
    try {
      value = JSON.parse(raw);
    } catch (e) {
      throw new LogError(`${where}: not JSON (${(e as Error).message})`);
    }
    if (typeof value !== "object" || value === null || Array.isArray(value))
      throw new LogError(`${where}: not an object`);
    const line = value as Record<string, unknown>;
    const tool = line.tool as LogTool;
    if (typeof tool !== "string" || !(tool in FIELDS)) {
      throw new LogError(
        `${where}: unknown tool ${JSON.stringify(line.tool)} (known: ${Object.keys(FIELDS).join(", ")})`,
      );
    }
    if (typeof line.t !== "number" || !(line.t >= 0)) throw new LogError(`${where}: t must be seconds >= 0`);
    const missing = FIELDS[tool].find((f) => line[f] === undefined);
    if (missing) throw new LogError(`${where}: a "${tool}" line needs "${missing}"`);
    if (
      tool === "step" &&
      !(Array.isArray(line.dt) && line.dt.every((d) => typeof d === "number" && d >= 0 && d <= 1))
    ) {
      throw new LogError(`${where}: dt must be a list of seconds in [0, 1]`);
    }
    for (const f of ["position", "gravity"]) {
      const v = line[f];
      if (
        v !== undefined &&
        !(Array.isArray(v) && v.length === 3 && v.every((c) => typeof c === "number" && Number.isFinite(c)))
      ) {
        throw new LogError(`${where}: ${f} must be three finite numbers`);
      }
    }
    lines.push(line as unknown as LogLine);
  });
  if (lines[0]?.tool !== "start") throw new LogError('log: the first line must be a "start" line');
  const version = (lines[0] as { version: number }).version;
  if (!(Number.isInteger(version) && version >= 1 && version <= LOG_VERSION))
    throw new LogError(`log: version ${version}, this reader knows 1 to ${LOG_VERSION}`);
  return lines;
}
