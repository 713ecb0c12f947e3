// Baseline for the frame bench (issue 9): the tile strategy as it was before the sparse
// rewrite, kept verbatim (imports adjusted) so the bench can run both side by side.
// The metaball field (paper §1.3), as pure math: no three.js, no WebGL.
//
// Every ball adds w·(1 − d²/R²)³ inside its support radius R (zero outside, with zero
// slope at R, so balls blend without creases and a tile only needs the balls within R).
// A ball may be stretched along a unit axis (the front droplet, elongated with speed):
// its distance is then measured as d² = |Δ|² − (1 − 1/s²)(Δ·axis)².
//
// Weights are chosen so that shapes come out at the size asked for:
//   groove: balls of radius r laid along a track at any spacing ≤ r/3 weigh
//           spacing / r each, so the field per unit length is constant and the iso
//           surface is a tube of radius r whatever the spacing (no beads).
//   sheet:  a pool's balls spread at area density 1/s² make a layer of half-thickness h.
//   blob:   one ball alone (the droplet) has iso radius ρ.

import type { Vec3 } from "../../../web/src/core/types.js";

/** One metaball in organ (model) space, meters. */
export interface FieldBall {
  x: number;
  y: number;
  z: number;
  /** Support radius R: the ball adds nothing farther than this (across its axis). */
  radius: number;
  /** Strength w (dimensionless). */
  weight: number;
  /** Unit axis of elongation, with `stretch`. */
  axis?: Vec3;
  /** Scale along `axis`: > 1 elongates (support `stretch · radius` there), < 1 flattens. */
  stretch?: number;
}

/** Groove balls reach this many groove radii. */
export const GROOVE_SUPPORT = 2;

/**
 * The iso level: where a straight groove of weight-per-length 1/r and support
 * GROOVE_SUPPORT·r crosses it, at distance r from the track. Integrating the kernel
 * along a line: F(ρ) = (32/35)·(R² − ρ²)^3.5 / R⁶ per unit weight-per-length.
 */
export const ISOLATION = lineField(GROOVE_SUPPORT, 1);

/** The field of an infinite straight line of balls (weight-per-length 1/r) at distance ρ = `at`·r, R = k·r. */
export function lineField(k: number, at: number): number {
  const a = k * k - at * at;
  return a <= 0 ? 0 : ((32 / 35) * Math.pow(a, 3.5)) / Math.pow(k, 6);
}

/** The kernel of one ball at squared distance `d2` (already anisotropic) for support R² = `r2`. */
export function kernel(d2: number, r2: number): number {
  if (d2 >= r2) return 0;
  const q = 1 - d2 / r2;
  return q * q * q;
}

/** Weight of a groove ball whose distance to the previous ball is `spacing`, for groove radius `r`. */
export function grooveWeight(spacing: number, r: number): number {
  return spacing / r;
}

/** Weight of a lone ball with support `support` whose iso surface is a sphere of radius `isoRadius` (< support). */
export function blobWeight(isoRadius: number, support: number): number {
  const q = 1 - (isoRadius * isoRadius) / (support * support);
  return ISOLATION / (q * q * q);
}

/**
 * Weight of balls spread at area density 1/`spacing`² (support `support`) so the sheet's
 * iso surface lies `halfThickness` either side of it. The sheet field at height h is
 * (w/s²)·(πR²/4)·(1 − h²/R²)⁴.
 */
export function sheetWeight(spacing: number, support: number, halfThickness: number): number {
  const q = 1 - (halfThickness * halfThickness) / (support * support);
  return (ISOLATION * spacing * spacing * 4) / (Math.PI * support * support * q * q * q * q);
}

/** The farthest a ball reaches along any direction. */
export function reach(ball: FieldBall): number {
  return ball.radius * Math.max(1, ball.stretch ?? 1);
}

/** Squared anisotropic distance from the ball centre to (x, y, z). */
export function ballDistance2(ball: FieldBall, x: number, y: number, z: number): number {
  const dx = x - ball.x;
  const dy = y - ball.y;
  const dz = z - ball.z;
  let d2 = dx * dx + dy * dy + dz * dz;
  const s = ball.stretch ?? 1;
  if (ball.axis && s !== 1) {
    const along = dx * ball.axis[0] + dy * ball.axis[1] + dz * ball.axis[2];
    d2 -= (1 - 1 / (s * s)) * along * along;
  }
  return d2;
}

/** The field of some balls at a point (reference implementation; tiles use `accumulateBall`). */
export function fieldAt(balls: Iterable<FieldBall>, p: Vec3): number {
  let f = 0;
  for (const b of balls) f += b.weight * kernel(ballDistance2(b, p[0], p[1], p[2]), b.radius * b.radius);
  return f;
}

/**
 * A groove ball centre: the surface point lifted along its normal by `fraction`·r, so the
 * tube of radius r sits on the tissue (mostly above it, its lower part hidden inside).
 */
export function offsetAlongNormal(point: ArrayLike<number>, normal: ArrayLike<number>, distance: number): Vec3 {
  const l = Math.hypot(normal[0], normal[1], normal[2]) || 1;
  return [
    point[0] + (normal[0] / l) * distance,
    point[1] + (normal[1] / l) * distance,
    point[2] + (normal[2] / l) * distance,
  ];
}

/**
 * Adds one ball to a cubic block of field samples. Sample (i, j, k) of the block lies at
 * world position (first + (i, j, k)) · cellSize, where `first` is the block's first global
 * cell index: computing positions from global integers makes two blocks that share cells
 * compute bit-identical values there. Layout is x fastest, as in MarchingCubes.
 */
export function accumulateBall(
  field: Float32Array,
  size: number,
  first: readonly [number, number, number],
  cellSize: number,
  ball: FieldBall,
): void {
  const r2 = ball.radius * ball.radius;
  const rb = reach(ball);
  const lo = (c: number, f: number) => Math.max(0, Math.ceil((c - rb) / cellSize) - f);
  const hi = (c: number, f: number) => Math.min(size - 1, Math.floor((c + rb) / cellSize) - f);
  const i0 = lo(ball.x, first[0]);
  const i1 = hi(ball.x, first[0]);
  const j0 = lo(ball.y, first[1]);
  const j1 = hi(ball.y, first[1]);
  const k0 = lo(ball.z, first[2]);
  const k1 = hi(ball.z, first[2]);
  if (i0 > i1 || j0 > j1 || k0 > k1) return;
  const w = ball.weight;
  for (let k = k0; k <= k1; k++) {
    const z = (first[2] + k) * cellSize;
    for (let j = j0; j <= j1; j++) {
      const y = (first[1] + j) * cellSize;
      const row = (k * size + j) * size;
      for (let i = i0; i <= i1; i++) {
        const x = (first[0] + i) * cellSize;
        const d2 = ballDistance2(ball, x, y, z);
        if (d2 < r2) {
          const q = 1 - d2 / r2;
          field[row + i] += w * q * q * q;
        }
      }
    }
  }
}
