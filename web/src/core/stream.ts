import { raw } from "./wasm.js";
import { encodeOptions, vec3Arg } from "./options.js";
import type { Surface } from "./surface.js";
import type { SpeedOptions, StopReason, Vec3 } from "./types.js";

/** A wound's bleed. */
export interface FlowOptions {
  /** mL/min at the cut (default 2: a capillary ooze). */
  rate?: number;
  /** 0 steady (venous, capillary) … 1 spurts that stop between beats (arterial). Default 0. */
  pulse?: number;
  /** Beats per minute of a pulsing bleed (default 72). */
  heartRate?: number;
  /** Seconds for the rate to halve as the wound clots (default 600); 0: it never clots. */
  clotHalfLife?: number;
}

/** A plane drops land on: a point and its upward normal. */
export interface Floor {
  point: Vec3;
  normal: Vec3;
}

export interface BleedingOptions extends SpeedOptions, FlowOptions {
  /** The groove's section: "thin-film" from the flow and slope (default), or "fixed" (the paper's ballRadius). */
  widthModel?: "thin-film" | "fixed";
  /** Degrees: blood's contact angle on wet tissue (default 40): the rivulet's profile and when drops let go. */
  contactAngle?: number;
  /** Tunes when a hanging drop lets go: at Bond number detachBond·(1 − cos contactAngle) (default 4.5, about 0.05 mL). */
  detachBond?: number;
  /** Where falling drops land when they miss the organ; without one they are lost. */
  floor?: Floor;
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
  /** mL in the front droplet (or hanging from an overhang or edge, once it hangs). */
  volume: number;
}

/** Where all the blood is, mL. `bled` equals onTissue + inFlight + onFloor + lost. */
export interface Ledger {
  bled: number;
  groove: number;
  fronts: number;
  pools: number;
  hanging: number;
  onTissue: number;
  inFlight: number;
  onFloor: number;
  lost: number;
}

export type BleedingEventKind =
  "cut" | "stop" | "pool" | "spill" | "drip" | "land" | "floor" | "lost" | "drain" | "clot";

export interface BleedingEvent {
  /** Simulation seconds. */
  time: number;
  kind: BleedingEventKind;
  /** The stream it concerns (the ids of balls and droplets). */
  stream: number;
  /** The wound the blood came from. */
  source: number;
  position: Vec3;
  /** mL of the drop, spill or pool. */
  volume: number;
  /** For "stop": why. */
  stop?: StopReason;
}

export interface PoolShape {
  /** Height of the flat surface along −gravity, meters. */
  level: number;
  depth: number;
  /** Wetted area, m². */
  area: number;
  /** mL. */
  volume: number;
  full: boolean;
}

export interface FallingDrop {
  position: Vec3;
  velocity: Vec3;
  /** mL. */
  volume: number;
}

/** The core's defaults for every option (meters, seconds). */
export function defaultBleedingOptions(): Required<BleedingOptions> {
  return JSON.parse(raw.defaultBleedingOptionsJson());
}

/**
 * Floats per ball in `takeNewBalls`: centre xyz, surface normal xyz, the groove's
 * width and depth there (m), the volume it holds (µL), and when it was laid
 * (simulation seconds: its age is `time − born`).
 */
export const BALL_STRIDE = 10;

/** Floats per ball in `takeAllNewBalls`: the stream id, then BALL_STRIDE floats. */
export const SOURCE_BALL_STRIDE = BALL_STRIDE + 1;

/** Stop reasons by the code the core's droplet reports: read from the core (one source). */
let stops: (StopReason | null)[] | undefined;
const stopOf = (code: number): StopReason | null => (stops ??= JSON.parse(raw.stopNamesJson()))[code] ?? null;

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

  /** Starts a bleed at the surface point closest to `at` (its flow: the options' unless given); returns its stream's id. */
  addSource(at: Vec3, flow: FlowOptions = {}): number {
    const [x, y, z] = vec3Arg(at, "bleed position");
    return this.raw.addSource(x, y, z, encodeOptions(flow, "flow"));
  }

  /** Simulation seconds since the bleeding was made or cleared. */
  get time(): number {
    return this.raw.time();
  }

  /** Wounds cut (each has one first stream; spills and landed drops start more). */
  get woundCount(): number {
    return this.raw.woundCount();
  }

  /** Where all the blood is now, mL. */
  ledger(): Ledger {
    return JSON.parse(this.raw.ledgerJson()) as Ledger;
  }

  /** What happened since the last call: cuts, stops, pools, spills, drips, landings, clots. */
  takeEvents(): BleedingEvent[] {
    return JSON.parse(this.raw.takeEventsJson()) as BleedingEvent[];
  }

  /** The pool a stopped stream fills, or null. */
  pool(stream: number): PoolShape | null {
    return JSON.parse(this.raw.poolJson(stream)) as PoolShape | null;
  }

  /** Drops falling now. */
  fallingDrops(): FallingDrop[] {
    const d = this.raw.fallingDrops();
    const drops: FallingDrop[] = [];
    for (let i = 0; i + 7 <= d.length; i += 7) {
      drops.push({ position: [d[i], d[i + 1], d[i + 2]], velocity: [d[i + 3], d[i + 4], d[i + 5]], volume: d[i + 6] });
    }
    return drops;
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
      stop: stopOf(d[11]),
      radius: d[12],
      volume: d[13],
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
