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

import type { Vec3 } from "../core/types.js";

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
  /** Bleeding seconds when its blood was laid (the material ages it). */
  born?: number;
  /** Film depth there, millimetres. */
  depth?: number;
  /**
   * The tissue under the ball, a plane: unit normal (out of the tissue) and offset, so
   * n·p − offset is a point's height above it. Blood far below it is hidden: a front's
   * block does not draw there.
   */
  tissue?: readonly [number, number, number, number];
  /** The core's ball record's x, y, z (float32 values) it was made from: what removal matches. */
  origin?: readonly [number, number, number];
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
 * A box of field samples on the global grid: sample (i, j, k) of the block lies at world
 * position (first + (i, j, k)) · cellSize, x fastest. Beside the field itself it carries
 * the field-weighted sums of the balls' birth times and depths, so a vertex can take the
 * weighted mean (sum / field) for the `color` attribute the blood material reads.
 */
export interface FieldBlock {
  dims: [number, number, number];
  first: [number, number, number];
  field: Float32Array;
  born: Float32Array;
  depth: Float32Array;
  /**
   * Per sample row (j, k), lo and hi of the samples any ball added to (hi < lo: none), kept
   * by `accumulateBall` when present: a tile's, so a front's block reads only those.
   */
  extent?: Int16Array;
}

/** An empty block of `dims` samples whose sample (0, 0, 0) is global cell `first`. */
export function fieldBlock(dims: [number, number, number], first: [number, number, number]): FieldBlock {
  const n = dims[0] * dims[1] * dims[2];
  return { dims, first, field: new Float32Array(n), born: new Float32Array(n), depth: new Float32Array(n) };
}

/** Gives `block` an empty `extent` (or empties its own). */
export function trackExtent(block: FieldBlock): void {
  const rows = block.dims[1] * block.dims[2];
  block.extent ??= new Int16Array(2 * rows);
  for (let r = 0; r < rows; r++) {
    block.extent[2 * r] = 0x7fff;
    block.extent[2 * r + 1] = -1;
  }
}

/**
 * Adds one ball to a block. Positions come from global integers, so two blocks that share
 * samples compute bit-identical values there (balls added in the same order). Samples the
 * ball reaches are set to 1 in `mask` when one is given. With `rows` (per sample row j, k:
 * lo and hi), only the samples within them are added to (the rest of the block is not
 * read). Returns how many samples it reached.
 */
export function accumulateBall(
  block: FieldBlock,
  cellSize: number,
  ball: FieldBall,
  mask?: Uint8Array,
  rows?: Int16Array,
): number {
  const { dims, first, field, born, depth, extent } = block;
  const [nx, ny, nz] = dims;
  const r2 = ball.radius * ball.radius;
  const rb = reach(ball);
  const i0 = Math.max(0, Math.ceil((ball.x - rb) / cellSize) - first[0]);
  const i1 = Math.min(nx - 1, Math.floor((ball.x + rb) / cellSize) - first[0]);
  const j0 = Math.max(0, Math.ceil((ball.y - rb) / cellSize) - first[1]);
  const j1 = Math.min(ny - 1, Math.floor((ball.y + rb) / cellSize) - first[1]);
  const k0 = Math.max(0, Math.ceil((ball.z - rb) / cellSize) - first[2]);
  const k1 = Math.min(nz - 1, Math.floor((ball.z + rb) / cellSize) - first[2]);
  if (i0 > i1 || j0 > j1 || k0 > k1) return 0;
  const w = ball.weight;
  const b = ball.born ?? 0;
  const dp = ball.depth ?? 0;
  const s = ball.stretch ?? 1;
  const axis = ball.axis;
  const beta = axis && s !== 1 ? 1 - 1 / (s * s) : 0;
  const ax = axis ? axis[0] : 0;
  const ay = axis ? axis[1] : 0;
  const az = axis ? axis[2] : 0;
  let reached = 0;
  for (let k = k0; k <= k1; k++) {
    const dz = (first[2] + k) * cellSize - ball.z;
    for (let j = j0; j <= j1; j++) {
      const dy = (first[1] + j) * cellSize - ball.y;
      const row = (k * ny + j) * nx;
      const yz2 = dy * dy + dz * dz;
      const yzAlong = dy * ay + dz * az;
      // The row's samples inside the support: A·dx² + B·dx + C < R² (an ellipsoid's chord).
      const qa = 1 - beta * ax * ax;
      const qb = -2 * beta * ax * yzAlong;
      const disc = qb * qb - 4 * qa * (yz2 - beta * yzAlong * yzAlong - r2);
      if (disc <= 0) continue;
      const root = Math.sqrt(disc);
      let from = Math.max(i0, Math.ceil((ball.x + (-qb - root) / (2 * qa)) / cellSize) - first[0]);
      let to = Math.min(i1, Math.floor((ball.x + (-qb + root) / (2 * qa)) / cellSize) - first[0]);
      if (rows) {
        from = Math.max(from, rows[2 * (k * ny + j)]);
        to = Math.min(to, rows[2 * (k * ny + j) + 1]);
      }
      if (extent && from <= to) {
        const r = 2 * (k * ny + j);
        if (from < extent[r]) extent[r] = from;
        if (to > extent[r + 1]) extent[r + 1] = to;
      }
      for (let i = from; i <= to; i++) {
        const dx = (first[0] + i) * cellSize - ball.x;
        const along = dx * ax + yzAlong;
        const d2 = dx * dx + yz2 - beta * along * along;
        if (d2 < r2) {
          const q = 1 - d2 / r2;
          const v = w * q * q * q;
          const at = row + i;
          field[at] += v;
          born[at] += v * b;
          depth[at] += v * dp;
          if (mask) mask[at] = 1;
          reached++;
        }
      }
    }
  }
  return reached;
}
