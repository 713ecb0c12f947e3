// The training demo: one organ you can turn, cut and watch bleed, full window, and the
// exercise around it (Training: tools, HUD, scenarios, the event log). The organ stage
// (stage/OrganStage.ts) does the work, as it does for <bloodstream-organ>; the demo adds
// its own renderer (with the room reflections), the GUI's parameters and a status line.
// The blood steps by the frame's time (at most MAX_STEP), each step logged.
//
// Changing the bleeding parameters (c1, c2, speed model, drag, ball radius, spacing)
// applies to new cuts: the next cut starts a new layer. "reset" clears every layer.
// The parameters are physical (m/s, mm, mL/s); the organ is in meters whatever its file's
// unit (the units control picks or guesses that, and reloads the model).

import { Timer, Vector3, type WebGLRenderer } from "three";
import { errorMessage } from "../core/errors.js";
import type { Surface, Unit } from "../core/surface.js";
import type { SpeedModel, StopReason } from "../core/types.js";
import type { BleedingEventDetails, BleedingEventType } from "../render/events.js";
import { addReflections, createRenderer } from "../stage/lights.js";
import { OrganStage, type CutOptions } from "../stage/OrganStage.js";
import { clientBox, toClient, type ClientBox, type ClientPoint } from "../stage/screen.js";
import { presetRate, type BleedType } from "../exercise/presets.js";
import { FrameRate } from "./frameRate.js";
import { Training } from "./Training.js";

/** Longest step of the blood, seconds: a slow frame runs the blood slower, not coarser (the views' own cap). */
const MAX_STEP = 1 / 20;

/** Why a stream's front stopped, as the event line tells the trainee. */
const STOP_WORDS: Record<StopReason, string> = {
  minimum: "came to rest in a hollow",
  flat: "came to rest where the tissue is flat",
  boundary: "ran over the organ's edge",
  overhang: "hangs where the organ faces down",
  "max-steps": "stopped at the walk's step limit",
  "max-length": "stopped at the walk's length limit",
  "max-time": "stopped at the walk's time limit",
  dry: "ran dry",
};

export interface DemoParams {
  /** The model's unit: "auto" guesses it from the organ's size. */
  units: Unit | "auto";
  /** m/s, speed on a vertical face. */
  c1: number;
  c2: number;
  speedModel: SpeedModel;
  /** 1/s, inertial model only. */
  drag: number;
  /** Groove ball radius, millimetres. */
  ballRadiusMm: number;
  /** Ball spacing as a fraction of the radius (≤ 1/3). */
  spacing: number;
  /** The next cut's kind: its preset sets the pulsation and the rate below. */
  bleedType: BleedType;
  /** mL/min the next cut bleeds (a click; a drag scales it by its length). */
  bleedRate: number;
  paused: boolean;
  /** Degrees: the organ's pitch (about the screen's x) and roll (about its z). */
  pitch: number;
  roll: number;
  /** Shows tile statistics and frame rate in the status line. */
  debug: boolean;
}

export const DEFAULT_PARAMS: DemoParams = {
  units: "auto",
  c1: 0.04,
  c2: 0.8,
  speedModel: "closed-form",
  drag: 8,
  ballRadiusMm: 2,
  spacing: 0.25,
  bleedType: "capillary",
  /** The preset's, once the core is loaded (it holds the presets): see `setBleedType`. */
  bleedRate: 0,
  paused: false,
  pitch: 0,
  roll: 0,
  debug: false,
};

export interface DemoUi {
  status: (text: string) => void;
  /** What the picked tool does. */
  hint: (text: string) => void;
  error: (message: string | null) => void;
  /** A stream stopped, pooled or dripped: a line for the user. */
  event: (text: string) => void;
}

export class Demo {
  readonly renderer: WebGLRenderer;
  readonly stage: OrganStage;
  readonly params: DemoParams = { ...DEFAULT_PARAMS };
  readonly training: Training;
  /** SHA-256 of the model file shown (for the log), once hashed. */
  modelSha256: string | null = null;
  /** The status line while no organ is shown: "loading…", then what went wrong. */
  idleStatus = "loading…";
  private readonly timer = new Timer();
  private readonly frameRate = new FrameRate();
  private readonly ui: DemoUi;
  private statusTime = 0;

  constructor(container: HTMLElement, ui: DemoUi) {
    this.ui = ui;
    this.renderer = createRenderer();
    container.appendChild(this.renderer.domElement);
    this.stage = new OrganStage((type, detail) => this.onEvent(type, detail));
    addReflections(this.stage.scene, this.renderer);
    this.stage.prepare(this.renderer);
    this.stage.attach(this.renderer.domElement);
    this.stage.controls!.enableDamping = true;
    this.bleedingOptionsChanged();
    this.training = new Training({
      stage: this.stage,
      canvas: this.renderer.domElement,
      nextCut: () => ({ type: this.params.bleedType, rate: this.params.bleedRate }),
      cutOptions: () => this.cutOptions(),
      model: () => {
        const info = this.stage.info;
        return info ? { name: this.stage.name ?? "model", units: info.units, sha256: this.modelSha256 } : null;
      },
      hint: ui.hint,
      say: ui.event,
      error: (m) => ui.error(m),
    });
    window.addEventListener("resize", () => this.fitView());
    this.fitView();
    this.renderer.setAnimationLoop((t) => this.frame(t));
  }

  /**
   * Shows a new organ (in steps, so a large one never blocks the page long); the old one
   * (and all blood) is freed. Takes ownership of `surface`. False: another organ came first.
   */
  async setSurface(surface: Surface, name: string, sha256: string | null = null): Promise<boolean> {
    if (!(await this.stage.showInSteps(surface, name))) return false;
    this.modelSha256 = sha256;
    this.bleedingOptionsChanged();
    this.training.restart();
    return true;
  }

  /** Turns the organ (degrees); gravity stays world-down. */
  setTurn(pitch: number, roll: number): void {
    this.params.pitch = pitch;
    this.params.roll = roll;
    this.stage.turn(0, pitch, roll);
  }

  /** The bleeding parameters changed: the next cut starts a new layer with them. */
  bleedingOptionsChanged(): void {
    this.stage.setCutOptions(this.cutOptions());
  }

  /** The bleeding options of new cuts, from the parameters. */
  cutOptions(): CutOptions {
    const p = this.params;
    const r = p.ballRadiusMm / 1000;
    return {
      c1: p.c1,
      c2: p.c2,
      speedModel: p.speedModel,
      drag: p.drag,
      ballRadius: r,
      ballSpacing: Math.min(p.spacing, 1 / 3) * r,
    };
  }

  /** Picks a preset for the next cut: its rate too. */
  setBleedType(type: BleedType): void {
    this.params.bleedType = type;
    this.params.bleedRate = presetRate(type);
  }

  /** Cuts where a client point lands on the organ (as a click does), with the next cut's preset; returns whether it hit. */
  cutAt(clientX: number, clientY: number): boolean {
    const hit = this.stage.pick(clientX, clientY);
    if (!hit) return false;
    this.training.cutNext([hit.local.x, hit.local.y, hit.local.z]);
    return true;
  }

  /** Clears all blood: a new exercise. */
  reset(): void {
    this.training.restart();
  }

  get sourceCount(): number {
    return this.stage.sourceCount;
  }

  stats(): ReturnType<OrganStage["stats"]> & { fps: number } {
    return { ...this.stage.stats(), fps: this.frameRate.fps };
  }

  /** Client (CSS px) point of the organ surface nearest the middle of its screen image, or null. */
  organScreenCenter(): ClientPoint | null {
    const tissue = this.stage.tissue;
    if (!tissue) return null;
    const world = this.stage.model.localToWorld(tissue.geometry.boundingBox!.getCenter(new Vector3()));
    const p = toClient(world, this.stage.camera, this.canvas);
    return this.stage.pick(p.x, p.y) ? p : null;
  }

  /** Client (CSS px) box of the organ's projected bounding box. */
  organScreenBox(): ClientBox | null {
    const tissue = this.stage.tissue;
    if (!tissue) return null;
    return clientBox(tissue.geometry.boundingBox!, this.stage.model, this.stage.camera, this.canvas);
  }

  /** The settings panel over the canvas's right side (the organ is framed clear of it). */
  private sidePanel: Element | null = null;

  private get canvas(): HTMLCanvasElement {
    return this.renderer.domElement;
  }

  private onEvent<K extends BleedingEventType>(type: K, detail: BleedingEventDetails[K]): void {
    if (type === "error") this.ui.error((detail as BleedingEventDetails["error"]).message);
    else if (type === "stop") {
      const d = detail as BleedingEventDetails["stop"];
      // A stream that ran dry (a re-formed stretch of groove, a spill) is no news to the trainee.
      if (d.reason === "dry") return;
      // What the blood did, not that the cut stopped: the wound bleeds on.
      const where = `after ${(d.length * 100).toFixed(1)} cm, ${d.time.toFixed(1)} s`;
      this.ui.event(`cut ${d.source + 1}: the blood ${STOP_WORDS[d.reason]} ${where}`);
    } else if (type === "pool") this.ui.event(`cut ${(detail as BleedingEventDetails["pool"]).source + 1}: pooling`);
  }

  /** Fits the renderer and the view to the canvas and the panels over it; `sidePanel`: the settings panel on the right, once made. */
  fitView(sidePanel?: Element): void {
    if (sidePanel) this.sidePanel = sidePanel;
    const el = this.canvas.parentElement ?? document.body;
    const w = Math.max(1, el.clientWidth);
    const h = Math.max(1, el.clientHeight);
    this.renderer.setSize(w, h, false);
    this.stage.resize(w, h);
    // On wide screens the organ sits in the middle of what the panels leave free (the HUD's
    // measures on the left, the GUI on the right), not under either.
    const camera = this.stage.camera;
    const [left, right] = this.freeColumns(w);
    const shift = w > 800 && right > left ? w / 2 - (left + right) / 2 : 0;
    if (shift !== 0) camera.setViewOffset(w, h, shift, 0, w, h);
    else camera.clearViewOffset();
    camera.updateProjectionMatrix();
  }

  /** The canvas columns (px from its left) between the HUD's measures and the GUI panel. */
  private freeColumns(w: number): [number, number] {
    const canvas = this.canvas.getBoundingClientRect();
    const hud = this.training.hud.measures.getBoundingClientRect();
    const gui = this.sidePanel?.getBoundingClientRect();
    const left = hud.width > 0 ? hud.right - canvas.left : 0;
    const right = gui && gui.width > 0 ? gui.left - canvas.left : w;
    return [Math.max(0, left), Math.min(w, right)];
  }

  private frame(time: number): void {
    this.timer.update(time);
    const dt = Math.min(this.timer.getDelta(), 0.25);
    const step = this.params.paused ? 0 : Math.min(dt, MAX_STEP);
    try {
      // Fast-forward as whole logged steps, so the tools act and the log records every one.
      this.stage.moveCamera(dt);
      for (let i = 0; i < this.stage.updatesPerFrame; i++) {
        this.training.beforeStep(step);
        this.stage.stepBlood(step, 1);
        this.training.afterStep();
      }
      this.renderer.render(this.stage.scene, this.stage.camera);
    } catch (e) {
      this.renderer.setAnimationLoop(null);
      this.ui.error(`drawing stopped: ${errorMessage(e)}`);
    }
    this.frameRate.tick(dt);
    this.statusTime += dt;
    if (this.statusTime >= 0.25) {
      this.statusTime = 0;
      this.ui.status(this.statusLine());
      this.training.updateHud();
    }
  }

  private statusLine(): string {
    const s = this.stats();
    const info = this.stage.info;
    if (!info) return this.idleStatus;
    const model = `${this.stage.name} (${info.units}${info.unitsGuessed ? ", guessed" : ""})`;
    if (!this.params.debug) return model;
    const cuts = `${s.sources} stream${s.sources === 1 ? "" : "s"}`;
    const tiles = `${s.tiles} tiles (${s.frozenTiles} static, ${s.polygonized} redrawn/frame)`;
    return `${s.fps.toFixed(0)} fps · ${model} · ${cuts} · ${tiles}`;
  }
}
