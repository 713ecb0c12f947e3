// One cut as BleedingView draws it: its groove balls, weighted by their actual spacing,
// and what happens once its front stops: a pool grows (at a minimum or a flat place) or
// drops leave (at the mesh boundary). Pure logic: it hands out field balls and drop counts.
import { BALL_STRIDE, type DropletState } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import type { StopReason, Vec3 } from "../core/types.js";
import { grooveBall, normalized, poolBall, poolBallWeight, restingDropletBall, type GrooveShape } from "./balls.js";
import type { FieldBall } from "./field.js";
import { DripTimer, PoolGrowth, tangentFrame } from "./pool.js";

/** The view's options a source uses. */
export interface SourceOptions extends GrooveShape {
  ballSpacing: number;
  poolMaxRadius: number;
  dropVolume: number;
}

const POOLING: (StopReason | null)[] = ["minimum", "flat"];

export class BleedSource {
  readonly id: number;
  /** The view's clock when the cut was made, seconds. */
  readonly startTime: number;
  /** Keeps this source's droplet wobble out of step with the others'. */
  readonly phase: number;
  stop: StopReason | null = null;
  pool: PoolGrowth | null = null;
  drip: DripTimer | null = null;
  private readonly options: SourceOptions;
  /** The previous groove ball's surface point, for the spacing weight. */
  private last: Vec3 | null = null;
  private poolAt: Vec3;
  private poolNormal: Vec3;
  private dripAt: Vec3;

  constructor(id: number, start: DropletState, startTime: number, options: SourceOptions) {
    this.id = id;
    this.startTime = startTime;
    this.phase = id * 2.39996;
    this.options = options;
    this.poolAt = start.position;
    this.poolNormal = start.normal;
    this.dripAt = start.position;
  }

  /** Where drops leave: the resting droplet's centre. */
  get dropStart(): Vec3 {
    return this.dripAt;
  }

  /**
   * The groove balls for the core's new balls of this source: `stride` floats each, the
   * ball's BALL_STRIDE floats (centre xyz and normal xyz first) at the end of each record
   * (so SOURCE_BALL_STRIDE records, with the source id first, work as well).
   */
  grooveBalls(balls: Float32Array, stride = BALL_STRIDE): FieldBall[] {
    const nominal = this.options.ballSpacing;
    const out: FieldBall[] = [];
    for (let at = 0; at + stride <= balls.length; at += stride) {
      const i = at + stride - BALL_STRIDE;
      const p: Vec3 = [balls[i], balls[i + 1], balls[i + 2]];
      const n: Vec3 = [balls[i + 3], balls[i + 4], balls[i + 5]];
      const last = this.last;
      const spacing = last
        ? Math.min(Math.hypot(p[0] - last[0], p[1] - last[1], p[2] - last[2]), 2 * nominal)
        : nominal;
      this.last = p;
      if (spacing > 0) out.push(grooveBall(p, n, spacing, this.options));
    }
    return out;
  }

  /**
   * The front stopped: its droplet (radius `radius`) comes to rest as a static ball,
   * returned so its tiles can freeze, and the blood still coming starts a pool or a drip.
   */
  rest(d: DropletState, radius: number, bleedRate: number): FieldBall {
    this.stop = d.stop;
    const ball = restingDropletBall(d, radius, this.options.normalOffset);
    if (POOLING.includes(d.stop)) {
      const r = this.options.ballRadius;
      this.pool = new PoolGrowth({
        bleedRate,
        thickness: 1.2 * r,
        maxRadius: this.options.poolMaxRadius,
        spacing: 0.6 * r,
      });
      this.poolAt = d.position;
      this.poolNormal = d.normal;
    } else if (d.stop === "boundary") {
      this.drip = new DripTimer(bleedRate, this.options.dropVolume);
      this.dripAt = [ball.x, ball.y, ball.z];
    }
    return ball;
  }

  /** The pool's new balls after `dt` seconds of bleeding, put on `surface` when given. */
  poolBalls(dt: number, bleedRate: number, surface: Surface | null): FieldBall[] {
    const pool = this.pool;
    if (!pool || pool.done) return [];
    pool.bleedRate = bleedRate;
    const offsets = pool.advance(dt);
    if (offsets.length === 0) return [];
    const r = this.options.ballRadius;
    const weight = poolBallWeight(pool.spacing, r);
    const [t1, t2] = tangentFrame(normalized(this.poolNormal));
    const o = this.poolAt;
    return offsets.map(([u, v]) => {
      let p: Vec3 = [o[0] + u * t1[0] + v * t2[0], o[1] + u * t1[1] + v * t2[1], o[2] + u * t1[2] + v * t2[2]];
      let n = this.poolNormal;
      if (surface) {
        const hit = surface.closestPoint(p);
        p = hit.position;
        n = hit.normal;
      }
      return poolBall(p, n, r, weight);
    });
  }

  /** Drops that leave during the next `dt` seconds (none without a drip). */
  dropsDue(dt: number, bleedRate: number): number {
    if (!this.drip) return 0;
    this.drip.bleedRate = bleedRate;
    return this.drip.advance(dt);
  }
}
