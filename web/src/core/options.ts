import { bloodstreamError } from "./errors.js";

/**
 * An options object as the core's JSON. JSON would turn NaN and Infinity into
 * `null` (which the core would also refuse, without the value), so they are
 * refused here with the option's name and value. Absent options are defaults.
 */
export function encodeOptions(options: object | undefined, what: string): string {
  if (options === undefined) return "{}";
  if (options === null || typeof options !== "object" || Array.isArray(options)) {
    throw bloodstreamError("argument", `${what} options must be an object, got ${describe(options)}`);
  }
  const plain: Record<string, unknown> = {};
  for (const [name, value] of Object.entries(options)) {
    if (value === undefined || typeof value === "function") continue;
    const values = Array.isArray(value) ? value : [value];
    if (values.some(isNotFinite)) {
      throw bloodstreamError("argument", `option ${name} must be finite, got ${describe(value)}`);
    }
    plain[name] = value;
  }
  return JSON.stringify(plain);
}

const isNotFinite = (v: unknown) => v === null || v === undefined || (typeof v === "number" && !Number.isFinite(v));

function describe(value: unknown): string {
  if (Array.isArray(value)) return `[${value.map(describe).join(", ")}]`;
  return typeof value === "string" ? JSON.stringify(value) : String(value);
}

/** A point or vector argument: three finite numbers, or an argument error naming it. */
export function vec3Arg(v: unknown, what: string): [number, number, number] {
  const ok = Array.isArray(v) || ArrayBuffer.isView(v);
  const a = ok ? Array.from(v as ArrayLike<unknown>) : [];
  if (a.length !== 3 || a.some((c) => typeof c !== "number" || !Number.isFinite(c))) {
    throw bloodstreamError("argument", `${what} must be three finite numbers [x, y, z], got ${describe(ok ? a : v)}`);
  }
  return a as [number, number, number];
}
