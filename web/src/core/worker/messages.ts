// What the page and the surface worker say to each other.
import type { ErrorKind } from "../errors.js";
import type { MeshArrays, SurfaceLimits, SurfaceParts } from "../surface.js";

/** Where a load is: fetching the bytes, building the surface (in the worker), adopting it (the page). */
export type LoadPhase = "fetch" | "build" | "adopt";

/** `fraction` ∈ [0, 1] of the phase; NaN while fetching bytes of unknown length. */
export interface LoadProgress {
  phase: LoadPhase;
  fraction: number;
}

/** The page asks: load this model (an absolute URL) with these limits. */
export interface ToWorker {
  url: string;
  limits: SurfaceLimits;
  maxBytes: number;
}

export type FromWorker =
  | { type: "progress"; progress: LoadProgress }
  /**
   * Built: the parts, the drawn mesh (what `surface.mesh()` gives) and the model file's
   * bytes (for the page's `onBytes`) travel as transferred buffers.
   */
  | { type: "built"; parts: SurfaceParts; mesh: MeshArrays; bytes: Uint8Array<ArrayBuffer> | null }
  /** The model could not be loaded: the core's error, to throw on the page. */
  | { type: "error"; kind: ErrorKind; message: string }
  /** The worker has no core (its WASM could not start): the page loads in place. */
  | { type: "unavailable"; message: string };
