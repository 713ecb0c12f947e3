// A recorded bleed re-run headless: a replay script (JSON) of timed cuts, gravity
// changes and tool actions (suction, gauze, pressure, clip, cautery, removing a cut),
// stepped at a fixed dt. The same model, script and dt give bit-identical events and
// ledger (the core is deterministic). (The demo's exercise log, JSON lines with every
// frame's dt, replays through web/src/exercise/replay.ts: `bloodstream simulate` reads both.)
import { bloodstreamError } from "./errors.js";
import { Bleeding, type BleedingEvent, type BleedingOptions, type FlowOptions, type Ledger } from "./stream.js";
import type { Surface } from "./surface.js";
import type { Vec3 } from "./types.js";

/** Where a suction or gauze works: its centre (m), radius (m), and the mL it may take. */
export interface ReachAction {
  at: Vec3;
  radius: number;
  /** Suction: its rate × the time it is held here; gauze: what it can still soak up. */
  ml: number;
}

/** One action at `time`: exactly one of cut, gravity, suction, gauze, press, release, clip, cautery, remove. */
export interface ReplayAction {
  /** Simulation seconds. */
  time: number;
  /** A cut here (meters) … */
  cut?: Vec3;
  /** … with this flow (else the options'). */
  flow?: FlowOptions;
  /** Or new gravity (the organ turned). */
  gravity?: Vec3;
  suction?: ReachAction;
  gauze?: ReachAction;
  /** Pressure on a source (the id its cut got: cuts are numbered as the core numbers streams). */
  press?: { source: number; factor: number };
  release?: number;
  clip?: number;
  cautery?: number;
  remove?: number;
}

const ACTIONS = ["cut", "gravity", "suction", "gauze", "press", "release", "clip", "cautery", "remove"] as const;

export interface ReplayScript {
  /** The model's SHA-256 (hex), checked when given: a replay is only meaningful on its model. */
  modelSha256?: string;
  /** The model's unit (default "m"). */
  units?: "m" | "cm" | "mm" | "auto";
  options?: BleedingOptions;
  /** Seconds to simulate, and the step (default 1/60). */
  duration: number;
  dt?: number;
  actions: ReplayAction[];
}

export interface ReplayResult {
  events: BleedingEvent[];
  ledger: Ledger;
  time: number;
}

const fail = (message: string) => bloodstreamError("argument", `replay script: ${message}`);

/** The script as JSON text, checked field by field (each error names the field). */
export function parseReplayScript(text: string): ReplayScript {
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (e) {
    throw fail(`not JSON (${(e as Error).message})`);
  }
  if (!isObject(value)) throw fail("must be an object");
  const known = new Set(["modelSha256", "units", "options", "duration", "dt", "actions"]);
  const unknown = Object.keys(value).find((k) => !known.has(k));
  if (unknown) throw fail(`unknown field "${unknown}"`);
  const { duration, dt = 1 / 60, actions, units, modelSha256, options } = value as Record<string, unknown>;
  if (typeof duration !== "number" || !(duration >= 0 && duration <= 86_400))
    throw fail("duration must be seconds in [0, 86400]");
  if (typeof dt !== "number" || !(dt > 0 && dt <= 1)) throw fail("dt must be seconds in (0, 1]");
  if (units !== undefined && !["m", "cm", "mm", "auto"].includes(units as string))
    throw fail(`units must be m, cm, mm or auto`);
  if (modelSha256 !== undefined && !/^[0-9a-f]{64}$/.test(String(modelSha256)))
    throw fail("modelSha256 must be 64 hex digits");
  if (options !== undefined && !isObject(options)) throw fail("options must be an object");
  if (!Array.isArray(actions)) throw fail("actions must be an array");
  return {
    duration,
    dt,
    units: units as ReplayScript["units"],
    modelSha256: modelSha256 as string | undefined,
    options: options as BleedingOptions | undefined,
    actions: actions.map(checkAction),
  };
}

function checkAction(a: unknown, i: number): ReplayAction {
  const where = `actions[${i}]`;
  if (!isObject(a)) throw fail(`${where} must be an object`);
  const unknown = Object.keys(a).find(
    (k) => k !== "time" && k !== "flow" && !(ACTIONS as readonly string[]).includes(k),
  );
  if (unknown) throw fail(`${where} has an unknown field "${unknown}"`);
  const { time, cut, flow, gravity } = a as Record<string, unknown>;
  if (typeof time !== "number" || !(time >= 0)) throw fail(`${where}.time must be seconds >= 0`);
  const given = ACTIONS.filter((k) => a[k] !== undefined);
  if (given.length !== 1) throw fail(`${where} needs exactly one of ${ACTIONS.join(", ")}`);
  for (const [name, v] of [
    ["cut", cut],
    ["gravity", gravity],
  ] as const) {
    if (
      v !== undefined &&
      !(Array.isArray(v) && v.length === 3 && v.every((c) => typeof c === "number" && Number.isFinite(c)))
    ) {
      throw fail(`${where}.${name} must be three finite numbers`);
    }
  }
  if (flow !== undefined && (cut === undefined || !isObject(flow)))
    throw fail(`${where}.flow must be an object, with a cut`);
  const tool = checkTool(a, where);
  return {
    time,
    cut: cut as Vec3 | undefined,
    gravity: gravity as Vec3 | undefined,
    flow: flow as FlowOptions | undefined,
    ...tool,
  };
}

/** The tool action of `a`, if it has one, its numbers checked (the core checks their ranges). */
function checkTool(a: Record<string, unknown>, where: string): Partial<ReplayAction> {
  const number = (v: unknown, name: string) => {
    if (typeof v !== "number" || !Number.isFinite(v)) throw fail(`${where}.${name} must be a finite number`);
    return v;
  };
  for (const name of ["suction", "gauze"] as const) {
    const v = a[name];
    if (v === undefined) continue;
    if (!isObject(v)) throw fail(`${where}.${name} must be {at, radius, ml}`);
    const at = v.at;
    if (!(Array.isArray(at) && at.length === 3 && at.every((c) => typeof c === "number" && Number.isFinite(c))))
      throw fail(`${where}.${name}.at must be three finite numbers`);
    return { [name]: { at: at as Vec3, radius: number(v.radius, `${name}.radius`), ml: number(v.ml, `${name}.ml`) } };
  }
  if (a.press !== undefined) {
    if (!isObject(a.press)) throw fail(`${where}.press must be {source, factor}`);
    return {
      press: { source: number(a.press.source, "press.source"), factor: number(a.press.factor, "press.factor") },
    };
  }
  for (const name of ["release", "clip", "cautery", "remove"] as const) {
    if (a[name] !== undefined) return { [name]: number(a[name], name) };
  }
  return {};
}

/** Does one action on `bleeding`. */
export function applyAction(bleeding: Bleeding, a: ReplayAction): void {
  if (a.cut) bleeding.addSource(a.cut, a.flow ?? {});
  else if (a.gravity) bleeding.setGravity(a.gravity);
  else if (a.suction) bleeding.suction(a.suction.at, a.suction.radius, a.suction.ml);
  else if (a.gauze) bleeding.blot(a.gauze.at, a.gauze.radius, a.gauze.ml);
  else if (a.press) bleeding.press(a.press.source, a.press.factor);
  else if (a.release !== undefined) bleeding.release(a.release);
  else if (a.clip !== undefined) bleeding.clip(a.clip);
  else if (a.cautery !== undefined) bleeding.cauterize(a.cautery);
  else if (a.remove !== undefined) bleeding.removeSource(a.remove);
}

function isObject(v: unknown): v is Record<string, unknown> {
  return typeof v === "object" && v !== null && !Array.isArray(v);
}

/** Runs the script on `surface`: every event in order, and the final ledger. */
export function simulate(surface: Surface, script: ReplayScript): ReplayResult {
  const bleeding = new Bleeding(surface, script.options ?? {});
  try {
    const actions = [...script.actions].sort((a, b) => a.time - b.time);
    const dt = script.dt ?? 1 / 60;
    const steps = Math.round(script.duration / dt);
    const events: BleedingEvent[] = [];
    let next = 0;
    for (let k = 0; k <= steps; k++) {
      // Actions due by this step's start happen before it.
      while (next < actions.length && actions[next].time <= k * dt + 1e-12) {
        applyAction(bleeding, actions[next++]);
      }
      if (k < steps) bleeding.step(dt);
      events.push(...bleeding.takeEvents());
    }
    return { events, ledger: bleeding.ledger(), time: bleeding.time };
  } finally {
    bleeding.free();
  }
}
