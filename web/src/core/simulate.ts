// A recorded bleed re-run headless: a replay script (JSON) of timed cuts and
// gravity changes, stepped at a fixed dt. The same model, script and dt give
// bit-identical events and ledger (the core is deterministic).
import { bloodstreamError } from "./errors.js";
import { Bleeding, type BleedingEvent, type BleedingOptions, type FlowOptions, type Ledger } from "./stream.js";
import type { Surface } from "./surface.js";
import type { Vec3 } from "./types.js";

export interface ReplayAction {
  /** Simulation seconds. */
  time: number;
  /** A cut here (meters) … */
  cut?: Vec3;
  /** … with this flow (else the options'). */
  flow?: FlowOptions;
  /** Or new gravity (the organ turned). */
  gravity?: Vec3;
}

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
  const unknown = Object.keys(a).find((k) => !["time", "cut", "flow", "gravity"].includes(k));
  if (unknown) throw fail(`${where} has an unknown field "${unknown}"`);
  const { time, cut, flow, gravity } = a as Record<string, unknown>;
  if (typeof time !== "number" || !(time >= 0)) throw fail(`${where}.time must be seconds >= 0`);
  if ((cut === undefined) === (gravity === undefined)) throw fail(`${where} needs exactly one of cut and gravity`);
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
  return {
    time,
    cut: cut as Vec3 | undefined,
    gravity: gravity as Vec3 | undefined,
    flow: flow as FlowOptions | undefined,
  };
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
        const a = actions[next++];
        if (a.cut) bleeding.addSource(a.cut, a.flow ?? {});
        else if (a.gravity) bleeding.setGravity(a.gravity);
      }
      if (k < steps) bleeding.step(dt);
      events.push(...bleeding.takeEvents());
    }
    return { events, ledger: bleeding.ledger(), time: bleeding.time };
  } finally {
    bleeding.free();
  }
}
