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

/**
 * Where all the blood is, mL. `bled` equals onTissue + inFlight + onFloor + lost +
 * suctioned + blotted + removed.
 */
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
  /** Taken by suction. */
  suctioned: number;
  /** Soaked up by gauze. */
  blotted: number;
  /** Taken away with removed (undone) cuts. */
  removed: number;
}

/**
 * What happened: the blood's own events, the tools' ("suction", "gauze": `volume` mL
 * taken within `radius` of `position`; "pressure" with its `factor`, "release", "clip",
 * "cautery" (at the wound: the burn mark), "remove" with the mL taken away), and a
 * cleared stretch of groove re-laying ("reform" where it starts, "rejoin" where it
 * joins the flow below).
 */
export type BleedingEventKind =
  | "cut"
  | "stop"
  | "pool"
  | "spill"
  | "drip"
  | "land"
  | "floor"
  | "lost"
  | "drain"
  | "clot"
  | "suction"
  | "gauze"
  | "pressure"
  | "release"
  | "clip"
  | "cautery"
  | "remove"
  | "reform"
  | "rejoin";

/** Events a tool makes: it takes from any stream, so they name none. */
export type ToolEventKind = "suction" | "gauze";
/** A drop that fell off the organ: its wound, but no stream (it starts none). */
export type OffOrganEventKind = "floor" | "lost";

interface EventFields {
  /** Simulation seconds. */
  time: number;
  position: Vec3;
  /** mL of the drop, spill or pool. */
  volume: number;
  /** For "stop": why. */
  stop?: StopReason;
  /** For "suction" and "gauze": the radius, meters. */
  radius?: number;
  /** For "pressure": the share of its rate the wound still bleeds. */
  factor?: number;
}

/** What the core tells about the blood; `stream` and `source` are null where the event has none. */
export type BleedingEvent =
  | (EventFields & {
      kind: Exclude<BleedingEventKind, ToolEventKind | OffOrganEventKind>;
      /** The stream it concerns (the ids of balls and droplets). */
      stream: number;
      /** The wound the blood came from. */
      source: number;
    })
  | (EventFields & { kind: OffOrganEventKind; stream: null; source: number })
  | (EventFields & { kind: ToolEventKind; stream: null; source: null });

/** What a suction, a gauze or a removed cut took, mL; `balls`: groove balls taken. */
export interface RemovedBlood {
  total: number;
  groove: number;
  fronts: number;
  pools: number;
  hanging: number;
  inFlight: number;
  balls: number;
}

/** A wound's state: "open" (bleeding; it may be pressed), stopped for good, or removed. */
export type SourceStateName = "open" | "clipped" | "cauterized" | "removed";

/** A wound as a panel shows it. */
export interface SourceState {
  /** Its id: what addSource returned. */
  id: number;
  /** Where it was cut (the surface point). */
  position: Vec3;
  state: SourceStateName;
  /** The pressure's factor while pressed, else null. */
  pressed: number | null;
  /** mL/min now, pressure and clotting included (a pulsing bleed's mean over a beat). */
  rate: number;
  /** VIBe grade of that rate (see `vibeGrade`). */
  grade: VibeGrade;
  /** mL bled since the cut. */
  bled: number;
  clotted: boolean;
}

/** The named bleeds (the core's presets). */
export type BleedType = "capillary" | "venous" | "arterial-pulsatile";

/** A named bleed: the flow a cut of that kind gets (its width follows from the rate, thin-film). */
export interface FlowPreset extends Required<FlowOptions> {
  name: BleedType;
  label: string;
}

/** Validated Intraoperative Bleeding scale grade: 0 none … 4 life-threatening. */
export type VibeGrade = 0 | 1 | 2 | 3 | 4;

interface VibeScale {
  thresholds: [number, number, number, number];
  names: [string, string, string, string, string];
}
let vibe: VibeScale | undefined;
const vibeScale = (): VibeScale => (vibe ??= JSON.parse(raw.vibeScaleJson()) as VibeScale);

/**
 * mL/min above which a bleed is VIBe grade 1, 2, 3, 4 (Lewis et al., Surgery 2017:
 * ≤1 none, 1–5 mild, 5–10 moderate, 10–50 severe, >50 life-threatening). From the core.
 */
export function vibeThresholds(): readonly [number, number, number, number] {
  return vibeScale().thresholds;
}

/** The grades' names, 0 to 4. */
export function vibeNames(): readonly string[] {
  return vibeScale().names;
}

/** The VIBe grade of a bleed of `rate` mL/min (its rate alone; the scale is judged by eye). */
export function vibeGrade(rate: number): VibeGrade {
  return vibeScale().thresholds.filter((t) => rate > t).length as VibeGrade;
}

let presets: Record<BleedType, FlowPreset> | undefined;

/** The named bleeds, from the core: capillary ooze, venous, arterial (pulsing). */
export function flowPresets(): Readonly<Record<BleedType, FlowPreset>> {
  if (!presets) {
    const list = JSON.parse(raw.flowPresetsJson()) as FlowPreset[];
    presets = Object.fromEntries(list.map((p) => [p.name, Object.freeze(p)])) as Record<BleedType, FlowPreset>;
  }
  return presets;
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

  /**
   * Suction at `center`: takes up to `maxMl` (the suction's rate × dt) of the blood within
   * `radius` m, nearest first: groove balls whose centres lie inside (each whole or not at
   * all), pools, front and hanging drops and falling drops that reach inside. While the
   * wound still bleeds, a cleared stretch of its groove re-forms from its upstream end
   * ("reform" and "rejoin" events). Taken balls come back from `takeRemovedBalls`.
   */
  suction(center: Vec3, radius: number, maxMl: number): RemovedBlood {
    const [x, y, z] = vec3Arg(center, "suction position");
    return JSON.parse(this.raw.suction(x, y, z, radius, maxMl)) as RemovedBlood;
  }

  /** Gauze pressed at `center`: soaks up to `capacityMl` (what it can still hold) within `radius`, as suction does. */
  blot(center: Vec3, radius: number, capacityMl: number): RemovedBlood {
    const [x, y, z] = vec3Arg(center, "gauze position");
    return JSON.parse(this.raw.blot(x, y, z, radius, capacityMl)) as RemovedBlood;
  }

  /** Pressure on a wound (`source`: its id, or any of its streams'): it bleeds `factor` (0–1) of its rate while held. */
  press(source: number, factor: number): void {
    this.raw.press(source, factor);
  }

  /** Lets go of the pressure: the wound bleeds at its own rate again (a wound not pressed stays as it is). */
  release(source: number): void {
    this.raw.release(source);
  }

  /** Clips a wound: it bleeds no more (blood already out runs on). Again: nothing. */
  clip(source: number): void {
    this.raw.clip(source);
  }

  /** Burns a wound shut: as `clip`; its "cautery" event's position is the burn mark's. */
  cauterize(source: number): void {
    this.raw.cauterize(source);
  }

  /** Removes a wound (undo a cut) with its blood on the tissue and in the air; its balls come back from `takeRemovedBalls`. */
  removeSource(source: number): RemovedBlood {
    return JSON.parse(this.raw.removeSource(source)) as RemovedBlood;
  }

  /**
   * Balls taken away since the last call (suction, gauze, removed cuts) that takeAllNewBalls
   * or takeNewBalls had given: SOURCE_BALL_STRIDE floats each, exactly as given.
   */
  takeRemovedBalls(): Float32Array {
    return this.raw.takeRemovedBalls();
  }

  /** Every wound, in the order cut: state, rate now, VIBe grade, blood lost. */
  sources(): SourceState[] {
    return JSON.parse(this.raw.sourcesJson()) as SourceState[];
  }

  /** The wound cut nearest `point` within `radius` m (not a removed one): its id, or null. */
  sourceAt(point: Vec3, radius: number): number | null {
    const [x, y, z] = vec3Arg(point, "point");
    return this.raw.sourceAt(x, y, z, radius) ?? null;
  }

  /** Removes every source. */
  clear(): void {
    this.raw.clear();
  }

  free(): void {
    this.raw.free();
  }
}
