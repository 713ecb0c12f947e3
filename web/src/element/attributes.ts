// The element's attributes, read and checked: a bad value is an "argument" error that
// names the attribute and what it got (shown in the element, sent as an "error" event).
import { bloodstreamError } from "../core/errors.js";
import { DEFAULT_MAX_BYTES } from "../core/fetch.js";
import type { Unit } from "../core/surface.js";

export type UnitsAttribute = Unit | "auto";
export type Loading = "lazy" | "eager";

const UNITS: readonly UnitsAttribute[] = ["auto", "m", "cm", "mm"];
const LOADING: readonly Loading[] = ["lazy", "eager"];

/** `units`: "auto" (the default) or m, cm, mm. */
export function unitsAttribute(value: string | null): UnitsAttribute {
  return oneOf("units", value, UNITS, "auto");
}

/** `loading`: "lazy" (the default: when the element comes near the viewport) or "eager". */
export function loadingAttribute(value: string | null): Loading {
  return oneOf("loading", value, LOADING, "lazy");
}

/** `max-bytes`: the most bytes the model (and each of its buffers) may have, default 256 MiB. */
export function maxBytesAttribute(value: string | null): number {
  if (value === null) return DEFAULT_MAX_BYTES;
  const n = Number(value);
  if (value.trim() === "" || !Number.isInteger(n) || n <= 0) {
    throw bloodstreamError("argument", `max-bytes must be a whole number of bytes above 0, got "${value}"`);
  }
  return n;
}

/** `ball-radius`: the groove's ball radius in meters, or undefined for the core's default. */
export function ballRadiusAttribute(value: string | null): number | undefined {
  if (value === null) return undefined;
  const n = Number(value);
  if (value.trim() === "" || !(n > 0) || !Number.isFinite(n)) {
    throw bloodstreamError("argument", `ball-radius must be a positive number of meters, got "${value}"`);
  }
  return n;
}

function oneOf<T extends string>(name: string, value: string | null, allowed: readonly T[], fallback: T): T {
  if (value === null) return fallback;
  if ((allowed as readonly string[]).includes(value)) return value as T;
  throw bloodstreamError("argument", `${name} must be ${allowed.map((a) => `"${a}"`).join(", ")}; got "${value}"`);
}
