/** A point or vector in world (or model) space, meters. */
export type Vec3 = [number, number, number];

/** Why a walk or a front stopped. "overhang" (the front hangs under a face that faces down) and "dry" (a stream with no wound behind it spent its blood) happen only to bleeding fronts. */
export type StopReason = "minimum" | "flat" | "boundary" | "max-steps" | "max-length" | "max-time" | "overhang" | "dry";

export type SpeedModel = "closed-form" | "inertial";

/** The paper's speed law: v = c1·exp(-c2/(k+1)), k = tan(dip). */
export interface SpeedOptions {
  /** m/s: the speed on a vertical face. */
  c1?: number;
  /** How strongly gentle slopes slow the blood. */
  c2?: number;
  /** "closed-form" (the paper's) or "inertial" (relaxes toward it). */
  speedModel?: SpeedModel;
  /** 1/s: how fast the inertial model reaches terminal speed. */
  drag?: number;
}
