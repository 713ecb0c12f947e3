// The field balls BleedingView lays, shaped from what the core gives (pure math, no
// three.js): groove balls along the track, the front droplet (moving: stretched with its
// speed and wobbling; at rest: round) and the balls of a pool's sheet. field.ts has the weights.
import type { DropletState } from "../core/stream.js";
import type { Vec3 } from "../core/types.js";
import { GROOVE_SUPPORT, blobWeight, grooveWeight, offsetAlongNormal, sheetWeight, type FieldBall } from "./field.js";

/** How the groove sits on the tissue (BleedingView's options of these names, and its grid's cell). */
export interface GrooveShape {
  ballRadius: number;
  normalOffset: number;
  flatten: number;
  /** "thin-film": each ball's own width and depth (the core's); "fixed": the paper's tube of ballRadius. */
  widthModel: "thin-film" | "fixed";
  /** The marching-cubes cell: a film thinner or narrower than the grid resolves is drawn at the least it can show. */
  cellSize: number;
}

/** A groove ball's film section: half-width `across` and half-height `along` the normal, its centre `lift` above the tissue. */
export interface GrooveSection {
  across: number;
  along: number;
  lift: number;
}

/**
 * The section of a groove ball. Fixed: a tube of radius r squashed to flatten·r, lifted
 * by normalOffset of that. Thin film: the flattened kernel is an ellipse whose top is the
 * film's depth above the tissue and whose width at the tissue is the film's width (the
 * part below the tissue is hidden in it), so the rivulet is a low cap, flatter than wide,
 * as wide as the flow makes it; its half-height is at least one cell, so the grid cannot
 * miss it (the centre then sits below the tissue).
 */
export function grooveSection(width: number, depth: number, shape: GrooveShape): GrooveSection {
  const r = shape.ballRadius;
  if (shape.widthModel === "fixed" || !(width > 0) || !(depth > 0)) {
    const along = shape.flatten * r;
    return { across: r, along, lift: shape.normalOffset * along };
  }
  const c = shape.cellSize;
  const half = Math.max(width / 2, 1.5 * c);
  const top = Math.min(Math.max(depth, 0.5 * c), half);
  const along = Math.max(top, c);
  const lift = top - along;
  const across = half / Math.sqrt(1 - (lift / along) ** 2);
  return { across, along: Math.min(along, across), lift };
}

/** How the moving droplet deforms (BleedingView's options of these names). */
export interface DropletShape {
  normalOffset: number;
  wobble: number;
  elongation: number;
  referenceSpeed: number;
}

/** A droplet ball reaches this many of its iso radii. */
export const DROPLET_SUPPORT = 1.4;

/** A groove ball of section `s` on surface point `p` (normal `n`), `spacing` after the previous one. */
export function grooveBall(p: Vec3, n: Vec3, spacing: number, s: GrooveSection): FieldBall {
  // Squashed along the normal (stretch < 1): `across` wide either side, `along` high.
  const c = offsetAlongNormal(p, n, s.lift);
  const axis = normalized(n);
  return {
    x: c[0],
    y: c[1],
    z: c[2],
    radius: GROOVE_SUPPORT * s.across,
    weight: grooveWeight(spacing, s.across),
    axis,
    stretch: s.along / s.across,
    tissue: tissuePlane(p, axis),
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
  // Support 1.4× its iso radius: room to blend into the groove, and a small block to redo each frame.
  const support = DROPLET_SUPPORT * iso;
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
    tissue: tissuePlane(d.position, normalized(d.normal)),
  };
}

/** The tissue plane through surface point `p` with unit normal `n` (FieldBall.tissue). */
export function tissuePlane(p: Vec3, n: Vec3): [number, number, number, number] {
  return [n[0], n[1], n[2], n[0] * p[0] + n[1] * p[1] + n[2] * p[2]];
}

/** The droplet come to rest: a round static ball of radius `radius` on the tissue. */
export function restingDropletBall(d: DropletState, radius: number, normalOffset: number): FieldBall {
  const support = 1.6 * radius;
  const c = offsetAlongNormal(d.position, d.normal, normalOffset * radius);
  const tissue = tissuePlane(d.position, normalized(d.normal));
  return { x: c[0], y: c[1], z: c[2], radius: support, weight: blobWeight(radius, support), tissue };
}

/** Weight of a pool's balls `spacing` apart: a sheet 0.55·r thick either side, for groove radius `r`. */
export function poolBallWeight(spacing: number, r: number): number {
  return sheetWeight(spacing, GROOVE_SUPPORT * r, 0.55 * r);
}

/** A ball of a pool's sheet on surface point `p` (normal `n`), barely lifted off the tissue. */
export function poolBall(p: Vec3, n: Vec3, r: number, weight: number): FieldBall {
  const c = offsetAlongNormal(p, n, 0.15 * r);
  return { x: c[0], y: c[1], z: c[2], radius: GROOVE_SUPPORT * r, weight, tissue: tissuePlane(p, normalized(n)) };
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
