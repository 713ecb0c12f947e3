// What happens after the front droplet stops: blood keeps coming. Pure logic, no WebGL.
//
// At a minimum or a flat place it pools: the bled volume spreads as a layer of fixed
// thickness, so the pool's radius grows as sqrt(volume / (π · thickness)) up to a limit.
// The pool is drawn as balls spread evenly over that disc (a sunflower pattern, so each
// new ring of growth only adds balls: the old ones never move and the tiles can freeze).
// At the mesh boundary it drips: one drop leaves each time a drop's worth has bled.

export interface PoolGrowthOptions {
  /** m³/s of blood reaching the pool. */
  bleedRate: number;
  /** Thickness of the spread layer, meters. */
  thickness: number;
  /** The pool stops growing at this radius, meters. */
  maxRadius: number;
  /** Mean distance between the pool's balls, meters. */
  spacing: number;
}

const GOLDEN_ANGLE = Math.PI * (3 - Math.sqrt(5));

export class PoolGrowth {
  bleedRate: number;
  readonly thickness: number;
  readonly maxRadius: number;
  readonly spacing: number;
  /** m³ bled into the pool so far. */
  volume = 0;
  /** Balls handed out so far. */
  emitted = 0;

  constructor(options: PoolGrowthOptions) {
    this.bleedRate = Math.max(0, options.bleedRate);
    this.thickness = options.thickness;
    this.maxRadius = options.maxRadius;
    this.spacing = options.spacing;
  }

  /** The pool's radius for a bled volume (default: the current one), capped at `maxRadius`. */
  radiusFor(volume = this.volume): number {
    return Math.min(this.maxRadius, Math.sqrt(Math.max(0, volume) / (Math.PI * this.thickness)));
  }

  get radius(): number {
    return this.radiusFor();
  }

  /** Distance from the centre of ball `k` of the pattern. */
  ballRadius(k: number): number {
    return this.spacing * Math.sqrt((k + 0.5) / Math.PI);
  }

  /** Balls in a full-size pool. */
  get maxBalls(): number {
    // ballRadius(k) ≤ maxRadius  ⇔  k ≤ π·(maxRadius/spacing)² − 0.5
    return Math.floor(Math.PI * (this.maxRadius / this.spacing) ** 2 - 0.5) + 1;
  }

  /** Fully grown: every ball handed out. */
  get done(): boolean {
    return this.emitted >= this.maxBalls;
  }

  /** Lets `dt` seconds of bleeding in; returns the new balls as (u, v) offsets in the pool's plane. */
  advance(dt: number): [number, number][] {
    this.volume += this.bleedRate * Math.max(0, dt);
    const radius = this.radius;
    const out: [number, number][] = [];
    while (this.emitted < this.maxBalls && this.ballRadius(this.emitted) <= radius) {
      const k = this.emitted++;
      const rho = this.ballRadius(k);
      out.push([rho * Math.cos(k * GOLDEN_ANGLE), rho * Math.sin(k * GOLDEN_ANGLE)]);
    }
    return out;
  }
}

/** Counts drops leaving a boundary: one per `dropVolume` bled. */
export class DripTimer {
  bleedRate: number;
  readonly dropVolume: number;
  private volume: number;

  /** The first drop leaves after `firstFraction` of a drop's volume (it was already hanging). */
  constructor(bleedRate: number, dropVolume: number, firstFraction = 0.5) {
    this.bleedRate = Math.max(0, bleedRate);
    this.dropVolume = dropVolume;
    this.volume = dropVolume * (1 - firstFraction);
  }

  /** Drops that leave during the next `dt` seconds. */
  advance(dt: number): number {
    this.volume += this.bleedRate * Math.max(0, dt);
    const drops = Math.floor(this.volume / this.dropVolume);
    this.volume -= drops * this.dropVolume;
    return drops;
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
