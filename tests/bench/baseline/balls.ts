// Baseline for the frame bench (issue 9): the tile strategy as it was before the sparse
// rewrite, kept verbatim (imports adjusted) so the bench can run both side by side.
// The field balls BleedingView lays, shaped from what the core gives (pure math, no
// three.js): groove balls along the track, the front droplet (moving: stretched with its
// speed and wobbling; at rest: round) and the balls of a pool's sheet. field.ts has the weights.
import type { DropletState } from "../../../web/src/core/stream.js";
import type { Vec3 } from "../../../web/src/core/types.js";
import { GROOVE_SUPPORT, blobWeight, grooveWeight, offsetAlongNormal, sheetWeight, type FieldBall } from "./field.js";

/** How the groove sits on the tissue (BleedingView's options of these names). */
export interface GrooveShape {
  ballRadius: number;
  normalOffset: number;
  flatten: number;
}

/** How the moving droplet deforms (BleedingView's options of these names). */
export interface DropletShape {
  normalOffset: number;
  wobble: number;
  elongation: number;
  referenceSpeed: number;
}

/** A groove ball on surface point `p` (normal `n`), `spacing` after the previous one. */
export function grooveBall(p: Vec3, n: Vec3, spacing: number, shape: GrooveShape): FieldBall {
  const r = shape.ballRadius;
  // Squashed along the normal (stretch < 1): the groove is r wide either side, flatten·r high.
  const c = offsetAlongNormal(p, n, shape.normalOffset * shape.flatten * r);
  return {
    x: c[0],
    y: c[1],
    z: c[2],
    radius: GROOVE_SUPPORT * r,
    weight: grooveWeight(spacing, r),
    axis: normalized(n),
    stretch: shape.flatten,
  };
}

/** The core's front droplet radius when it gives one, else `fallback`. */
export function dropletRadius(d: DropletState, fallback: number): number {
  return Number.isFinite(d.radius) && d.radius > 0 ? d.radius : fallback;
}

/**
 * The moving front droplet of radius `radius`: a larger ball, stretched along its motion
 * with speed, wobbling a little over `time` (seconds; `phase` keeps sources out of step).
 */
export function movingDropletBall(
  d: DropletState,
  radius: number,
  time: number,
  phase: number,
  o: DropletShape,
): FieldBall {
  const wobble = o.wobble;
  const speedRatio = Math.min(1, d.speed / o.referenceSpeed);
  let stretch = 1 + o.elongation * speedRatio;
  stretch *= 1 + wobble * speedRatio * Math.sin(2 * Math.PI * 2.9 * time + 1.7 * phase);
  stretch = Math.max(1, stretch);
  const size = 1 + wobble * Math.sin(2 * Math.PI * 4.3 * time + phase);
  // Keep the volume: the longer it gets, the thinner.
  const iso = (radius * size) / Math.sqrt(stretch);
  const support = 1.6 * iso;
  const axis = unitOr(d.velocity, [1, 0, 0]);
  // The centre trails the front a little, so the bulge leads with a rounded nose.
  const c = offsetAlongNormal(d.position, d.normal, o.normalOffset * iso);
  const back = 0.45 * (stretch - 1) * iso;
  return {
    x: c[0] - axis[0] * back,
    y: c[1] - axis[1] * back,
    z: c[2] - axis[2] * back,
    radius: support,
    weight: blobWeight(iso, support),
    axis,
    stretch,
  };
}

/** The droplet come to rest: a round static ball of radius `radius` on the tissue. */
export function restingDropletBall(d: DropletState, radius: number, normalOffset: number): FieldBall {
  const support = 1.6 * radius;
  const c = offsetAlongNormal(d.position, d.normal, normalOffset * radius);
  return { x: c[0], y: c[1], z: c[2], radius: support, weight: blobWeight(radius, support) };
}

/** Weight of a pool's balls `spacing` apart: a sheet 0.55·r thick either side, for groove radius `r`. */
export function poolBallWeight(spacing: number, r: number): number {
  return sheetWeight(spacing, GROOVE_SUPPORT * r, 0.55 * r);
}

/** A ball of a pool's sheet on surface point `p` (normal `n`), barely lifted off the tissue. */
export function poolBall(p: Vec3, n: Vec3, r: number, weight: number): FieldBall {
  const c = offsetAlongNormal(p, n, 0.15 * r);
  return { x: c[0], y: c[1], z: c[2], radius: GROOVE_SUPPORT * r, weight };
}

export function normalized(v: Vec3): Vec3 {
  const l = Math.hypot(v[0], v[1], v[2]) || 1;
  return [v[0] / l, v[1] / l, v[2] / l];
}

/** `v` scaled to unit length, or `fallback` when it is (nearly) zero. */
function unitOr(v: Vec3, fallback: Vec3): Vec3 {
  const l = Math.hypot(v[0], v[1], v[2]);
  return l > 1e-9 ? [v[0] / l, v[1] / l, v[2] / l] : fallback;
}
