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

/** Numbers before each track's points in `traceMany`'s array: points, stop code, steps, length, time. */
export const TRACK_HEADER = 5;

let stopNames: (StopReason | null)[] | undefined;

/**
 * Descents from many starts at once: xyz per start in (a Float64Array crosses
 * into WASM as is), every track flat in one Float64Array out (see `tracksOf`).
 */
export function traceMany(
  surface: Surface,
  starts: Float64Array | ArrayLike<number>,
  options: TraceOptions = {},
): Float64Array {
  return raw.traceMany(surface.raw, Float64Array.from(starts), encodeOptions(options, "trace"));
}

/** The tracks of a `traceMany` array, decoded as `trace` returns them. */
export function tracksOf(flat: Float64Array): TraceResult[] {
  stopNames ??= JSON.parse(raw.stopNamesJson()) as (StopReason | null)[];
  const tracks: TraceResult[] = [];
  for (let i = 0; i < flat.length;) {
    const [count, code, steps, length, time] = flat.subarray(i, i + TRACK_HEADER);
    const at = i + TRACK_HEADER;
    const points = Array.from(
      { length: count },
      (_, k) => [flat[at + 3 * k], flat[at + 3 * k + 1], flat[at + 3 * k + 2]] as Vec3,
    );
    const speeds = Array.from(flat.subarray(at + 3 * count, at + 4 * count - 1));
    tracks.push({ start: points[0], points, speeds, length, time, stop: stopNames[code] ?? "flat", steps });
    i = at + 4 * count - 1;
  }
  return tracks;
}
