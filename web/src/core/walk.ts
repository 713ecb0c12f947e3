import { raw } from "./wasm.js";
import type { Surface } from "./surface.js";
import type { SpeedOptions, StopReason, Vec3 } from "./types.js";

export interface TraceOptions extends SpeedOptions {
  /** World gravity, default (0, -1, 0). */
  gravity?: Vec3;
  maxSteps?: number;
  /** Meters. */
  maxLength?: number;
  /** Seconds. */
  maxTime?: number;
}

export interface TraceResult {
  /** The surface point closest to the requested start. */
  start: Vec3;
  /** A point at every face/edge change, starting with `start`. */
  points: Vec3[];
  /** Terminal speed (m/s) on each segment. */
  speeds: number[];
  length: number;
  /** Sum of segment length / speed, seconds. */
  time: number;
  stop: StopReason;
  steps: number;
}

/** The whole descent from the surface point closest to `at`. */
export function trace(surface: Surface, at: Vec3, options: TraceOptions = {}): TraceResult {
  return JSON.parse(raw.trace(surface.raw, at[0], at[1], at[2], JSON.stringify(options))) as TraceResult;
}
