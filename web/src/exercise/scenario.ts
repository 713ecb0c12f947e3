// Exercise scenarios: a small JSON format, checked field by field so that a wrong file
// says what is wrong and where. Example (public/scenarios/two-bleeders.json):
//
//   {
//     "name": "Two bleeders",
//     "description": "…what the trainee is asked to do…",
//     "model": "organ.glb",            // next to the page (public/), no folders above it
//     "units": "auto",                 // m | cm | mm | auto (default auto)
//     "turn": { "pitch": 0, "roll": 0 },   // degrees (default 0)
//     "timeLimit": 180,                // seconds from the first cut
//     "cuts": [
//       { "at": [0.01, 0.02, 0.03], "type": "venous", "rate": 12, "time": 0 }
//     ]
//   }
//
// A cut's `at` is a point in the model's frame (meters, after units): the bleed starts at
// the surface point closest to it. `type` is capillary, venous or arterial-pulsatile (its
// preset gives the pulsation, and the rate unless `rate`, mL/min, is given); `time` is
// seconds after the exercise starts (default 0).
import type { Unit } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import { BLEED_TYPES, isBleedType, type BleedType } from "./presets.js";

export interface ScenarioCut {
  at: Vec3;
  type: BleedType;
  /** mL/min; the preset's when absent. */
  rate?: number;
  /** Seconds after the start. */
  time: number;
}

export interface Scenario {
  name: string;
  description: string;
  model: string;
  units: Unit | "auto";
  turn: { pitch: number; roll: number };
  /** Seconds from the first cut. */
  timeLimit: number;
  cuts: ScenarioCut[];
}

/** The scenarios in public/scenarios/, by file name (without .json), in the picker's order. */
export const BUILT_IN_SCENARIOS = ["single-ooze", "two-bleeders", "arterial-pulse"] as const;

export class ScenarioError extends Error {
  override name = "ScenarioError";
}

const MAX_CUTS = 32;
const MAX_TIME = 3600;
const MAX_RATE = 600;
const UNITS = ["m", "cm", "mm", "auto"];
/** A model file next to the page or in a folder below it: no "..", no scheme, no absolute path. */
const MODEL_PATH = /^(?!.*\.\.)[\w-][\w .-]*(\/[\w-][\w .-]*)*\.(glb|gltf|stl|obj)$/i;

/** Parses and checks a scenario; throws a ScenarioError naming the file (`what`) and the field. */
export function parseScenario(text: string, what = "scenario"): Scenario {
  const fail = (message: string): never => {
    throw new ScenarioError(`${what}: ${message}`);
  };
  let value: unknown;
  try {
    value = JSON.parse(text);
  } catch (e) {
    return fail(`not JSON (${(e as Error).message})`);
  }
  const o = object(value, "the scenario", fail);
  known(o, ["name", "description", "model", "units", "turn", "timeLimit", "cuts"], "", fail);
  const name = text_(o.name, "name", fail);
  const description = o.description === undefined ? "" : text_(o.description, "description", fail);
  const model = text_(o.model, "model", fail);
  if (!MODEL_PATH.test(model)) {
    fail(
      `model must be a .glb, .gltf, .stl or .obj file next to the page (no "..", no URL), got ${JSON.stringify(model)}`,
    );
  }
  const units = o.units ?? "auto";
  if (typeof units !== "string" || !UNITS.includes(units))
    fail(`units must be one of ${UNITS.join(", ")}, got ${show(units)}`);
  const turn = o.turn === undefined ? {} : object(o.turn, "turn", fail);
  known(turn, ["pitch", "roll"], "turn.", fail);
  const pitch = number(turn.pitch ?? 0, "turn.pitch (degrees)", -90, 90, fail);
  const roll = number(turn.roll ?? 0, "turn.roll (degrees)", -180, 180, fail);
  const timeLimit = number(o.timeLimit, "timeLimit (seconds)", 1, MAX_TIME, fail);
  if (!Array.isArray(o.cuts)) return fail("cuts must be an array of cuts");
  if (o.cuts.length === 0) fail("cuts is empty: a scenario needs at least one cut");
  if (o.cuts.length > MAX_CUTS) fail(`cuts has ${o.cuts.length} cuts, at most ${MAX_CUTS}`);
  const cuts = o.cuts.map((c, i) => cut(c, `cuts[${i}]`, fail));
  return { name, description, model, units: units as Scenario["units"], turn: { pitch, roll }, timeLimit, cuts };
}

type Fail = (message: string) => never;

function cut(value: unknown, where: string, fail: Fail): ScenarioCut {
  const c = object(value, where, fail);
  known(c, ["at", "type", "rate", "time"], `${where}.`, fail);
  const at = c.at;
  if (!(Array.isArray(at) && at.length === 3 && at.every((v) => typeof v === "number" && Number.isFinite(v)))) {
    fail(`${where}.at must be a point [x, y, z] (meters, the model's frame), got ${show(at)}`);
  }
  if (!isBleedType(c.type)) fail(`${where}.type must be one of ${BLEED_TYPES.join(", ")}, got ${show(c.type)}`);
  const rate = c.rate === undefined ? undefined : number(c.rate, `${where}.rate (mL/min)`, 0, MAX_RATE, fail);
  const time = number(c.time ?? 0, `${where}.time (seconds)`, 0, MAX_TIME, fail);
  return { at: at as Vec3, type: c.type as BleedType, ...(rate === undefined ? {} : { rate }), time };
}

function object(value: unknown, what: string, fail: Fail): Record<string, unknown> {
  if (typeof value !== "object" || value === null || Array.isArray(value))
    fail(`${what} must be an object, got ${show(value)}`);
  return value as Record<string, unknown>;
}

function known(o: Record<string, unknown>, names: string[], prefix: string, fail: Fail): void {
  const unknown = Object.keys(o).find((k) => !names.includes(k));
  if (unknown !== undefined) fail(`unknown field "${prefix}${unknown}" (known: ${names.join(", ")})`);
}

function text_(value: unknown, what: string, fail: Fail): string {
  if (typeof value !== "string" || value.trim() === "") fail(`${what} must be a non-empty string, got ${show(value)}`);
  return value as string;
}

function number(value: unknown, what: string, min: number, max: number, fail: Fail): number {
  if (typeof value !== "number" || !Number.isFinite(value) || value < min || value > max) {
    fail(`${what} must be a number in [${min}, ${max}], got ${show(value)}`);
  }
  return value as number;
}

function show(value: unknown): string {
  return value === undefined ? "nothing" : JSON.stringify(value);
}

/** Fetches and checks a scenario; a missing file or a bad one is a ScenarioError naming it. */
export async function fetchScenario(url: URL): Promise<Scenario> {
  const what = url.pathname.split("/").pop() ?? String(url);
  let response: Response;
  try {
    response = await fetch(url);
  } catch (e) {
    throw new ScenarioError(`${what}: could not be fetched (${(e as Error).message})`);
  }
  if (!response.ok) throw new ScenarioError(`${what}: HTTP ${response.status}`);
  return parseScenario(await response.text(), what);
}
