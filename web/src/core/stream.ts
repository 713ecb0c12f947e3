import { raw } from "./wasm.js";
import { encodeOptions, vec3Arg } from "./options.js";
import type { Surface } from "./surface.js";
import type { SpeedOptions, StopReason, Vec3 } from "./types.js";

export interface BleedingOptions extends SpeedOptions {
  /** Model-space gravity for new sources, default (0, -1, 0). */
  gravity?: Vec3;
  /** Groove ball radius, meters. */
  ballRadius?: number;
  /** Distance between groove balls, at most ballRadius / 3 (default ballRadius / 4). */
  ballSpacing?: number;
  /** Front droplet radius, meters (default 1.6 × ballRadius). */
  dropletRadius?: number;
  maxSteps?: number;
  /** Balls one `step` may lay, all sources together (default 100,000): a larger step is refused before it runs. */
  maxBallsPerStep?: number;
  /** Balls held in total (default 2,000,000, about 96 MB). */
  maxBalls?: number;
}

export interface DropletState {
  position: Vec3;
  /** m/s, along the track. */
  velocity: Vec3;
  speed: number;
  /** Smooth surface normal under the droplet. */
  normal: Vec3;
  /** Front droplet radius, meters. */
  radius: number;
  /** Track length so far, meters. */
  travelled: number;
  /** Why it stopped, or null while it moves. */
  stop: StopReason | null;
}

/** The core's defaults for every option (meters, seconds). */
export function defaultBleedingOptions(): Required<BleedingOptions> {
  return JSON.parse(raw.defaultBleedingOptionsJson());
}

/** Floats per ball in `takeNewBalls`: centre xyz, surface normal xyz. */
export const BALL_STRIDE = 6;

/** Floats per ball in `takeAllNewBalls`: source id, centre xyz, surface normal xyz. */
export const SOURCE_BALL_STRIDE = 7;

const STOPS: (StopReason | null)[] = [null, "minimum", "flat", "boundary", "max-steps", "max-length", "max-time"];

/**
 * Any number of bleeding sources on one surface. Only the front droplets move;
 * the groove behind each is a static list of balls. Call `free()` when done.
 */
export class Bleeding {
  readonly raw: raw.RawBleeding;

  constructor(surface: Surface, options: BleedingOptions = {}) {
    this.raw = new raw.RawBleeding(surface.raw, encodeOptions(options, "Bleeding"));
  }

  /** The options in force, defaults filled in (gravity as last set). */
  get options(): Required<BleedingOptions> {
    return JSON.parse(this.raw.optionsJson());
  }

  /** Starts a bleed at the surface point closest to `at`; returns its id. */
  addSource(at: Vec3): number {
    const [x, y, z] = vec3Arg(at, "bleed position");
    return this.raw.addSource(x, y, z);
  }

  get sourceCount(): number {
    return this.raw.sourceCount();
  }

  /** Balls held by every source together (what maxBalls caps). */
  get ballCount(): number {
    return this.raw.ballCount();
  }

  /** Advances every front droplet by `dt` seconds (any frame rate). */
  step(dt: number): void {
    this.raw.step(dt);
  }

  /** Gravity for sources added from now on and for fronts still moving. */
  setGravity(g: Vec3): void {
    const [x, y, z] = vec3Arg(g, "gravity");
    this.raw.setGravity(x, y, z);
  }

  /** Groove balls laid since the last call for this source (BALL_STRIDE floats each). */
  takeNewBalls(source: number): Float32Array {
    return this.raw.takeNewBalls(source);
  }

  /** Every source's balls laid since last taken, in one call (SOURCE_BALL_STRIDE floats each). */
  takeAllNewBalls(): Float32Array {
    return this.raw.takeAllNewBalls();
  }

  droplet(source: number): DropletState {
    const d = this.raw.droplet(source);
    return {
      position: [d[0], d[1], d[2]],
      velocity: [d[3], d[4], d[5]],
      speed: d[6],
      normal: [d[7], d[8], d[9]],
      travelled: d[10],
      stop: STOPS[d[11]] ?? null,
      radius: d[12],
    };
  }

  /** Removes every source. */
  clear(): void {
    this.raw.clear();
  }

  free(): void {
    this.raw.free();
  }
}
