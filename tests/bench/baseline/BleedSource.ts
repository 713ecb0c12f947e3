// Baseline for the frame bench (issue 9): the tile strategy as it was before the sparse
// rewrite, kept verbatim (imports adjusted) so the bench can run both side by side.
// One stream as BleedingView draws it: its groove balls, weighted by their actual spacing,
// its resting droplet once the front stops, and the pool the core fills there. Pure logic:
// it hands out field balls.
import { BALL_STRIDE, type DropletState } from "../../../web/src/core/stream.js";
import type { Surface } from "../../../web/src/core/surface.js";
import type { PoolShape } from "../../../web/src/core/stream.js";
import type { StopReason, Vec3 } from "../../../web/src/core/types.js";
import { grooveBall, normalized, poolBall, poolBallWeight, restingDropletBall, type GrooveShape } from "./balls.js";
import type { FieldBall } from "./field.js";
import { PoolPattern, tangentFrame } from "../../../web/src/render/pool.js";

/** The view's options a source uses. */
export interface SourceOptions extends GrooveShape {
  ballSpacing: number;
}

/** A pool is drawn with at most this many balls. */
const MAX_POOL_BALLS = 4000;

export class BleedSource {
  readonly id: number;
  /** The view's clock when the cut was made, seconds. */
  readonly startTime: number;
  /** Keeps this source's droplet wobble out of step with the others'. */
  readonly phase: number;
  stop: StopReason | null = null;
  pool: PoolPattern | null = null;
  /** The view's clock when its pool was last looked at, and whether it grew then. */
  polled = -Infinity;
  poolGrew = false;
  private readonly options: SourceOptions;
  /** The previous groove ball's surface point, for the spacing weight. */
  private last: Vec3 | null = null;
  private poolAt: Vec3;
  private poolNormal: Vec3;

  constructor(id: number, start: DropletState, startTime: number, options: SourceOptions) {
    this.id = id;
    this.startTime = startTime;
    this.phase = id * 2.39996;
    this.options = options;
    this.poolAt = start.position;
    this.poolNormal = start.normal;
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

  /** The front stopped: its droplet (radius `radius`) comes to rest as a static ball, returned so its tiles can freeze. */
  rest(d: DropletState, radius: number): FieldBall {
    this.stop = d.stop;
    this.poolAt = d.position;
    this.poolNormal = d.normal;
    return restingDropletBall(d, radius, this.options.normalOffset);
  }

  /** Its front stopped where blood pools (a minimum or a flat) and the pool is not fully drawn. */
  get pools(): boolean {
    return (this.stop === "minimum" || this.stop === "flat") && !this.pool?.done;
  }

  /** The new balls of the pool the core reports here, put on `surface` when given. */
  poolBalls(shape: PoolShape, surface: Surface | null): FieldBall[] {
    const r = this.options.ballRadius;
    this.pool ??= new PoolPattern({ spacing: 0.6 * r, maxBalls: MAX_POOL_BALLS });
    const offsets = this.pool.growTo(shape.area);
    this.poolGrew = offsets.length > 0;
    if (offsets.length === 0) return [];
    const weight = poolBallWeight(this.pool.spacing, r);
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
}
