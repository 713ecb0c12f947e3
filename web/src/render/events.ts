// What BleedingView tells its listeners (three's EventDispatcher): the same names and the
// same `detail` as <bloodstream-organ>'s DOM events, so one handler serves both.
//
//   view.addEventListener("stop", (e) => console.log(e.detail.reason, e.detail.length));
//
// Positions are in the view's own frame: meters, the frame of the Surface it bleeds on.
import type { Object3DEventMap } from "three";
import type { ErrorKind } from "../core/errors.js";
import type { StopReason, Vec3 } from "../core/types.js";

/** A cut started bleeding. */
export interface StartDetail {
  source: number;
  /** The surface point it bleeds from. */
  position: Vec3;
  normal: Vec3;
}

/** A stream's front droplet stopped. */
export interface StopDetail {
  source: number;
  reason: StopReason;
  /** Length of the track, meters. */
  length: number;
  /** Seconds from the cut to the stop (bleeding time: pauses do not count). */
  time: number;
  position: Vec3;
}

/** Blood keeps coming where a front stopped at a minimum or a flat: a pool starts there. */
export interface PoolDetail {
  source: number;
  position: Vec3;
}

/** Drops left a mesh boundary where a front stopped. */
export interface DripDetail {
  source: number;
  position: Vec3;
  /** Drops that left in this update (usually 1). */
  drops: number;
}

/**
 * Bleeding or drawing failed: the view stops (the rest of the page carries on). `kind` is
 * the core's (a BloodstreamError's), or "internal" for anything else.
 */
export interface ErrorDetail {
  message: string;
  kind: ErrorKind | "internal";
  error: unknown;
}

export interface BleedingEventDetails {
  start: StartDetail;
  stop: StopDetail;
  pool: PoolDetail;
  drip: DripDetail;
  error: ErrorDetail;
}

export type BleedingEventType = keyof BleedingEventDetails;

/** The event names, in the order a stream goes through them. */
export const BLEEDING_EVENTS: readonly BleedingEventType[] = ["start", "stop", "pool", "drip", "error"];

/** BleedingView's events: three's own (added, removed, …) and the bleeding's, each with a `detail`. */
export type BleedingViewEventMap = Object3DEventMap & {
  [K in BleedingEventType]: { detail: BleedingEventDetails[K] };
};
