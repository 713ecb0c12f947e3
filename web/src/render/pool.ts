// How a pool the core reports is drawn: balls spread evenly over the disc of its wetted
// area (a sunflower pattern, so each new ring of growth only adds balls: the old ones never
// move and the tiles can freeze). The volume, level and area are the core's (basin.rs).

const GOLDEN_ANGLE = Math.PI * (3 - Math.sqrt(5));

export interface PoolPatternOptions {
  /** Mean distance between the pool's balls, meters. */
  spacing: number;
  /** No more balls than this (a pool larger than the view can draw stays at this size). */
  maxBalls: number;
}

export class PoolPattern {
  readonly spacing: number;
  readonly maxBalls: number;
  /** Balls handed out so far. */
  emitted = 0;

  constructor(options: PoolPatternOptions) {
    this.spacing = options.spacing;
    this.maxBalls = options.maxBalls;
  }

  /** Distance from the centre of ball `k` of the pattern. */
  ballRadius(k: number): number {
    return this.spacing * Math.sqrt((k + 0.5) / Math.PI);
  }

  /** Every ball drawn. */
  get done(): boolean {
    return this.emitted >= this.maxBalls;
  }

  /** Grows to a wetted `area` (m²): the new balls as (u, v) offsets in the pool's plane. */
  growTo(area: number): [number, number][] {
    const radius = Math.sqrt(Math.max(0, area) / Math.PI);
    const out: [number, number][] = [];
    while (this.emitted < this.maxBalls && this.ballRadius(this.emitted) <= radius) {
      const k = this.emitted++;
      const rho = this.ballRadius(k);
      out.push([rho * Math.cos(k * GOLDEN_ANGLE), rho * Math.sin(k * GOLDEN_ANGLE)]);
    }
    return out;
  }
}

/** An orthonormal pair spanning the plane perpendicular to unit `n`. */
export function tangentFrame(n: readonly number[]): [[number, number, number], [number, number, number]] {
  const a: [number, number, number] = Math.abs(n[0]) < 0.9 ? [1, 0, 0] : [0, 1, 0];
  // t1 = normalize(a − (a·n)n), t2 = n × t1
  const d = a[0] * n[0] + a[1] * n[1] + a[2] * n[2];
  const t1: [number, number, number] = [a[0] - d * n[0], a[1] - d * n[1], a[2] - d * n[2]];
  const l = Math.hypot(...t1);
  t1[0] /= l;
  t1[1] /= l;
  t1[2] /= l;
  const t2: [number, number, number] = [
    n[1] * t1[2] - n[2] * t1[1],
    n[2] * t1[0] - n[0] * t1[2],
    n[0] * t1[1] - n[1] * t1[0],
  ];
  return [t1, t2];
}
