/** What kind of failure: the core's kinds, plus "io" for files and fetches. */
export type ErrorKind = "format" | "unsupported" | "invalid" | "argument" | "limit" | "io";

/** Every error bloodstream throws is an `Error` with `name` "BloodstreamError" and a `kind`. */
export interface BloodstreamError extends Error {
  kind: ErrorKind;
}

/** A typed error, as the core throws them (they cross the WASM boundary as plain `Error`s). */
export function bloodstreamError(kind: ErrorKind, message: string): BloodstreamError {
  return Object.assign(new Error(message), { name: "BloodstreamError", kind });
}

export function isBloodstreamError(e: unknown): e is BloodstreamError {
  return e instanceof Error && e.name === "BloodstreamError" && typeof (e as { kind?: unknown }).kind === "string";
}

/** The readable message of anything thrown (core errors are `Error`s with the core's message). */
export function errorMessage(e: unknown): string {
  if (e instanceof Error) return e.message;
  if (typeof e === "string") return e;
  try {
    return JSON.stringify(e);
  } catch {
    return String(e);
  }
}
