import { raw } from "./wasm.js";
import { encodeOptions, vec3Arg } from "./options.js";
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
  /** Mean speed (m/s) on each segment: the terminal speed in the closed form; the inertial droplet starts at rest. */
  speeds: number[];
  length: number;
  /** Sum of segment length / speed, seconds. */
  time: number;
  stop: StopReason;
  /** Moves of the walk up to where it stopped (a maxTime cut included). */
  steps: number;
}

/** The whole descent from the surface point closest to `at`. */
export function trace(surface: Surface, at: Vec3, options: TraceOptions = {}): TraceResult {
  const [x, y, z] = vec3Arg(at, "trace start");
  return JSON.parse(raw.trace(surface.raw, x, y, z, encodeOptions(options, "trace"))) as TraceResult;
}
