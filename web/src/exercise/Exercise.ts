// One exercise on the organ shown: the cuts (wounds) and the tools used on them, measured
// and logged. It calls the core on the layers' Bleedings (the stage draws them) and writes
// every call to the log, so a replay makes the same calls. No DOM here: the demo feeds it
// pointer actions and frames, the HUD reads it.
import {
  vibeGrade,
  type Bleeding,
  type FlowOptions,
  type Ledger,
  type SourceState,
  type VibeGrade,
} from "../core/stream.js";
import type { Unit } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import { bloodLost, ExerciseLog, GRAVITY_EPSILON2, LOG_VERSION, type Totals } from "./log.js";
import { flowFor, REFERENCE_CUT_MM, type BleedType } from "./presets.js";
import type { ToolName } from "./tools.js";

/** Meters between the points kept of a front's track. */
const TRACK_SPACING = 0.001;

/** What the exercise needs of the stage: its layers' bleedings, cutting, and gravity. */
export interface ExerciseStage {
  /** Every layer's Bleeding, oldest first (a cut after the options change adds one). */
  bleedings(): Bleeding[];
  /** Cuts at `at` (the model's frame) with `flow`; the cut goes to the newest layer. */
  cut(at: Vec3, flow: FlowOptions): void;
  /** The bleeding options a new layer gets. */
  cutOptions(): object;
  /** World down in the model's frame, as the views compute it. */
  down(): Vec3;
}

export type WoundState = "bleeding" | "pressed" | "clipped" | "cauterized" | "removed";

export interface Wound {
  /** 1, 2, …: what the HUD calls it. */
  number: number;
  layer: number;
  /** The stream id addSource returned in its layer. */
  source: number;
  position: Vec3;
  /** The surface normal there. */
  normal: Vec3;
  type: BleedType;
  flow: FlowOptions;
  state: WoundState;
  /** Exercise seconds. */
  cutAt: number;
  /** mL/min now and its VIBe grade (the core's), and whether it clotted by itself. */
  rate: number;
  grade: VibeGrade;
  clotted: boolean;
  /** Where its first stream's front has been (the model's frame): the rivulet's line. */
  track: Vec3[];
}

export interface ExerciseSettings {
  /** mL/s the suction takes at most. */
  suctionRate: number;
  /** Tip radius, meters. */
  suctionRadius: number;
  gauzeRadius: number;
  /** mL one gauze holds. */
  gauzeCapacity: number;
  /** Pressure's factor on a source's rate while held (0: stops it). */
  pressureFactor: number;
}

export const DEFAULT_SETTINGS: ExerciseSettings = {
  suctionRate: 0.5,
  suctionRadius: 0.004,
  gauzeRadius: 0.012,
  gauzeCapacity: 5,
  pressureFactor: 0.1,
};

/** The end of an exercise. */
export interface Summary {
  /** Exercise seconds from the first cut to the moment no wound bled, or null (time ran out). */
  haemostasisSeconds: number | null;
  reason: "haemostasis" | "time limit" | "finished";
  totals: Totals;
}

export interface ExerciseInfo {
  model: string;
  modelSha256?: string;
  units: Unit;
  scenario?: string;
  /** Seconds from the first cut; Infinity: none. */
  timeLimit: number;
}

/** A held tool: where it is now (the model's frame) and, for gauze, what it soaked. */
interface Held {
  tool: "suction" | "gauze";
  at: Vec3 | null;
  soaked: number;
}

export class Exercise {
  readonly log = new ExerciseLog();
  readonly wounds: Wound[] = [];
  readonly settings: ExerciseSettings = { ...DEFAULT_SETTINGS };
  readonly info: ExerciseInfo;
  summary: Summary | null = null;
  private readonly stage: ExerciseStage;
  private readonly layers: Bleeding[] = [];
  private readonly totals: Totals = { lostMl: 0, suctionedMl: 0, gauzeMl: 0, suctionSeconds: 0, actions: {} };
  private held: Held | null = null;
  private pressed: Wound | null = null;
  private down: Vec3 | null = null;
  private firstCut: number | null = null;

  constructor(stage: ExerciseStage, info: ExerciseInfo) {
    this.stage = stage;
    this.info = info;
    this.log.add({
      tool: "start",
      version: LOG_VERSION,
      model: info.model,
      units: info.units,
      ...(info.modelSha256 ? { modelSha256: info.modelSha256 } : {}),
      ...(info.scenario ? { scenario: info.scenario } : {}),
    });
  }

  /** Exercise seconds. */
  get t(): number {
    return this.log.t;
  }

  /** Seconds since the first cut (0 before it). */
  get elapsed(): number {
    return this.firstCut === null ? 0 : this.t - this.firstCut;
  }

  get finished(): boolean {
    return this.summary !== null;
  }

  /** Cuts at `at` (the model's frame) a bleed of `type`: `baseRate` (mL/min, else the preset's) scaled by its length `lengthMm` (else a click's). */
  cut(at: Vec3, type: BleedType, lengthMm?: number, baseRate?: number): Wound {
    this.followGravity();
    const flow = flowFor(type, lengthMm, baseRate);
    this.stage.cut(at, flow);
    const layer = this.layerOfNewCut();
    const bleeding = this.layers[layer];
    const source = bleeding.sourceCount - 1;
    const { position, normal } = bleeding.droplet(source);
    this.log.add({ tool: "cut", layer, source, position: at, flow, type, lengthMm: lengthMm ?? REFERENCE_CUT_MM });
    this.count("cut");
    this.firstCut ??= this.t;
    const wound: Wound = {
      number: this.wounds.length + 1,
      layer,
      source,
      position,
      normal,
      type,
      flow,
      state: "bleeding",
      cutAt: this.t,
      rate: flow.rate ?? 0,
      grade: vibeGrade(flow.rate ?? 0),
      clotted: false,
      track: [position],
    };
    this.wounds.push(wound);
    return wound;
  }

  /** The open wound nearest `at` within `radius` (meters), or null. */
  woundNear(at: Vec3, radius: number): Wound | null {
    let best: Wound | null = null;
    let bestD = radius;
    for (const w of this.wounds) {
      if (w.state === "removed" || w.state === "clipped" || w.state === "cauterized") continue;
      const d = Math.hypot(w.position[0] - at[0], w.position[1] - at[1], w.position[2] - at[2]);
      if (d <= bestD) [best, bestD] = [w, d];
    }
    return best;
  }

  /** Stops a wound for good with a clip or by cautery. */
  close(wound: Wound, tool: "clip" | "cautery"): void {
    if (this.pressed === wound) this.release();
    const bleeding = this.layers[wound.layer];
    if (tool === "clip") bleeding.clip(wound.source);
    else bleeding.cauterize(wound.source);
    this.log.add({ tool, layer: wound.layer, source: wound.source, position: wound.position });
    this.count(tool);
    wound.state = tool === "clip" ? "clipped" : "cauterized";
  }

  /** Holds pressure on a wound until `release()`. */
  press(wound: Wound): void {
    this.release();
    const factor = this.settings.pressureFactor;
    this.layers[wound.layer].press(wound.source, factor);
    this.log.add({ tool: "press", layer: wound.layer, source: wound.source, factor });
    this.count("pressure");
    wound.state = "pressed";
    this.pressed = wound;
  }

  /** Lets go of the pressure (the wound bleeds again at its own rate). */
  release(): void {
    const wound = this.pressed;
    if (!wound) return;
    this.pressed = null;
    this.layers[wound.layer].release(wound.source);
    this.log.add({ tool: "release", layer: wound.layer, source: wound.source });
    if (wound.state === "pressed") wound.state = "bleeding";
  }

  /** Takes a cut away with its blood (undo, or remove one cut). */
  remove(wound: Wound): void {
    if (wound.state === "removed") return;
    if (this.pressed === wound) this.release();
    this.layers[wound.layer].removeSource(wound.source);
    this.log.add({ tool: "remove", layer: wound.layer, source: wound.source });
    this.count("remove");
    wound.state = "removed";
  }

  /** Removes the last cut still there; returns it, or null when there is none. */
  undo(): Wound | null {
    const last = [...this.wounds].reverse().find((w) => w.state !== "removed") ?? null;
    if (last) this.remove(last);
    return last;
  }

  /** Starts holding suction or gauze (a new gauze each press). */
  hold(tool: "suction" | "gauze", at: Vec3 | null): void {
    this.lift();
    this.held = { tool, at, soaked: 0 };
    this.log.add({ tool: "hold", held: tool });
    this.count(tool);
  }

  /** Where the held tool is now (null: off the organ: it does nothing). */
  moveHeld(at: Vec3 | null): void {
    if (this.held) this.held.at = at;
  }

  /** Lifts the held tool. */
  lift(): void {
    if (!this.held) return;
    this.held = null;
    this.log.add({ tool: "lift" });
  }

  /** The held tool's state, for the HUD: which, and how full a gauze is (0–1). */
  get holding(): { tool: ToolName; full: number } | null {
    const h = this.held;
    if (!h) return this.pressed ? { tool: "pressure", full: 0 } : null;
    return { tool: h.tool, full: h.tool === "gauze" ? h.soaked / this.settings.gauzeCapacity : 0 };
  }

  /**
   * Before the stage steps by `dt`: the held tool works for `dt`, gravity is logged if the
   * organ turned, and the step itself is logged (call `stage.stepBlood(dt, 1)` right after).
   */
  beforeStep(dt: number): void {
    if (this.finished) return;
    this.applyHeld(dt);
    this.followGravity();
    if (dt > 0) this.log.step(dt);
  }

  /** After the stage stepped: the measures, and the end when it comes. */
  afterStep(): void {
    if (this.finished || this.layers.length === 0) return;
    this.totals.lostMl = bloodLost(this.ledger());
    const states = this.layers.map((b) => new Map(b.sources().map((s) => [s.id, s])));
    for (const w of this.wounds) this.measure(w, states[w.layer].get(w.source));
    // Haemostasis: no wound bleeds by itself any more (pressure held does not count).
    const open = this.wounds.some((w) => (w.state === "bleeding" || w.state === "pressed") && !w.clotted);
    if (this.firstCut !== null && !open && this.wounds.length > 0) this.finish("haemostasis");
    else if (this.elapsed >= this.info.timeLimit) this.finish("time limit");
  }

  /** mL/min bled now: every wound's rate (the core's: pressure and clotting in, a pulsing bleed's mean over a beat). */
  get rateNow(): number {
    return this.wounds.reduce((sum, w) => sum + (w.state === "removed" ? 0 : w.rate), 0);
  }

  /** The layers' ledgers added up, mL. */
  ledger(): Ledger {
    const sum = {} as Record<string, number>;
    for (const b of this.layers) {
      for (const [k, v] of Object.entries(b.ledger())) sum[k] = (sum[k] ?? 0) + v;
    }
    return sum as unknown as Ledger;
  }

  get currentTotals(): Totals {
    return { ...this.totals, actions: { ...this.totals.actions } };
  }

  /** Ends the exercise now (the trainee is done, or it is replaced); logs the "end" line. */
  finish(reason: Summary["reason"] = "finished"): Summary {
    if (this.summary) return this.summary;
    this.release();
    this.lift();
    if (this.layers.length > 0) {
      this.totals.lostMl = bloodLost(this.ledger());
      const states = this.layers.map((b) => new Map(b.sources().map((s) => [s.id, s])));
      for (const w of this.wounds) this.measure(w, states[w.layer].get(w.source));
    }
    const haemostasis = reason === "haemostasis" && this.firstCut !== null ? this.t - this.firstCut : null;
    const totals = this.currentTotals;
    this.log.add({ tool: "end", totals, ledger: this.ledger() });
    this.summary = { haemostasisSeconds: haemostasis, reason, totals };
    return this.summary;
  }

  /** A wound's rate, grade and clotting now (the core's `state`), and where its front went. */
  private measure(w: Wound, state: SourceState | undefined): void {
    w.rate = state?.rate ?? 0;
    w.grade = state?.grade ?? 0;
    w.clotted = state?.clotted ?? false;
    if (w.state === "removed") return;
    const p = this.layers[w.layer].droplet(w.source).position;
    const last = w.track[w.track.length - 1];
    if (Math.hypot(p[0] - last[0], p[1] - last[1], p[2] - last[2]) > TRACK_SPACING) w.track.push(p);
  }

  private applyHeld(dt: number): void {
    const h = this.held;
    if (!h || !h.at || dt <= 0 || this.layers.length === 0) return;
    const s = this.settings;
    if (h.tool === "suction") {
      this.totals.suctionSeconds += dt;
      const maxMl = s.suctionRate * dt;
      this.layers.forEach((bleeding, layer) => {
        const removedMl = bleeding.suction(h.at!, s.suctionRadius, maxMl).total;
        this.totals.suctionedMl += removedMl;
        this.log.add({ tool: "suction", layer, position: h.at!, radius: s.suctionRadius, maxMl, removedMl });
      });
    } else {
      const room = s.gauzeCapacity - h.soaked;
      if (room <= 0) return;
      this.layers.forEach((bleeding, layer) => {
        const capacityMl = s.gauzeCapacity - h.soaked;
        const soakedMl = bleeding.blot(h.at!, s.gauzeRadius, capacityMl).total;
        h.soaked += soakedMl;
        this.totals.gauzeMl += soakedMl;
        this.log.add({ tool: "gauze", layer, position: h.at!, radius: s.gauzeRadius, capacityMl, soakedMl });
      });
    }
  }

  /** Logs world down in the model's frame when it changed (the organ turned). */
  private followGravity(): void {
    const g = this.stage.down();
    const d = this.down;
    if (d && (g[0] - d[0]) ** 2 + (g[1] - d[1]) ** 2 + (g[2] - d[2]) ** 2 === 0) return;
    this.down = g;
    this.log.add({ tool: "gravity", gravity: g });
  }

  /** The layer the last cut went to; a new one is logged with its options. */
  private layerOfNewCut(): number {
    const all = this.stage.bleedings();
    const newest = all[all.length - 1];
    if (newest !== this.layers[this.layers.length - 1]) {
      this.layers.push(newest);
      this.log.add({ tool: "layer", layer: this.layers.length - 1, options: this.stage.cutOptions() });
    }
    return this.layers.length - 1;
  }

  private count(tool: string): void {
    this.totals.actions[tool] = (this.totals.actions[tool] ?? 0) + 1;
  }
}

export { GRAVITY_EPSILON2 };
