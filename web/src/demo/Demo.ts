// The training demo: one organ you can turn, cut and watch bleed, full window. The organ
// stage (stage/OrganStage.ts) does the work, as it does for <bloodstream-organ>; the demo
// adds its own renderer (with the room reflections), the GUI's parameters and a
// status line.
//
// Changing the bleeding parameters (c1, c2, speed model, drag, ball radius, spacing)
// applies to new cuts: the next cut starts a new layer. "reset" clears every layer.
// The parameters are physical (m/s, mm, mL/s); the organ is in meters whatever its file's
// unit (the units control picks or guesses that, and reloads the model).

import { Timer, Vector3, type WebGLRenderer } from "three";
import { errorMessage } from "../core/errors.js";
import type { Surface, Unit } from "../core/surface.js";
import type { SpeedModel } from "../core/types.js";
import type { BleedingEventDetails, BleedingEventType } from "../render/events.js";
import { addReflections, createRenderer } from "../stage/lights.js";
import { OrganStage } from "../stage/OrganStage.js";
import { clientBox, toClient, type ClientBox, type ClientPoint } from "../stage/screen.js";
import { FrameRate } from "./frameRate.js";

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
  /** mL/min a new cut bleeds (the core fills pools and lets drops go from it). */
  bleedRate: number;
  paused: boolean;
  /** Degrees. */
  yaw: number;
  pitch: number;
}

export const DEFAULT_PARAMS: DemoParams = {
  units: "auto",
  c1: 0.04,
  c2: 0.8,
  speedModel: "closed-form",
  drag: 8,
  ballRadiusMm: 2,
  spacing: 0.25,
  bleedRate: 2,
  paused: false,
  yaw: 0,
  pitch: 0,
};

export interface DemoUi {
  status: (text: string) => void;
  error: (message: string | null) => void;
  /** A stream stopped, pooled or dripped: a line for the user. */
  event: (text: string) => void;
}

export class Demo {
  readonly renderer: WebGLRenderer;
  readonly stage: OrganStage;
  readonly params: DemoParams = { ...DEFAULT_PARAMS };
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
    this.stage.attach(this.renderer.domElement);
    this.stage.controls!.enableDamping = true;
    this.bleedingOptionsChanged();
    window.addEventListener("resize", () => this.resize());
    this.resize();
    this.renderer.setAnimationLoop((t) => this.frame(t));
  }

  /** Shows a new organ; the old one (and all blood) is freed. Takes ownership of `surface`. */
  setSurface(surface: Surface, name: string): void {
    this.stage.show(surface, name);
    this.bleedingOptionsChanged();
  }

  /** Turns the organ (degrees); gravity stays world-down. */
  setTurn(yaw: number, pitch: number): void {
    this.params.yaw = yaw;
    this.params.pitch = pitch;
    this.stage.turn(yaw, pitch);
  }

  /** The bleeding parameters changed: the next cut starts a new layer with them. */
  bleedingOptionsChanged(): void {
    const p = this.params;
    const r = p.ballRadiusMm / 1000;
    this.stage.setCutOptions({
      c1: p.c1,
      c2: p.c2,
      speedModel: p.speedModel,
      drag: p.drag,
      ballRadius: r,
      ballSpacing: Math.min(p.spacing, 1 / 3) * r,
    });
  }

  /** Cuts where a client point lands on the organ (as a click does); returns whether it hit. */
  cutAt(clientX: number, clientY: number): boolean {
    return this.stage.cutAt(clientX, clientY);
  }

  /** Clears all blood. */
  reset(): void {
    this.stage.reset();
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

  private get canvas(): HTMLCanvasElement {
    return this.renderer.domElement;
  }

  private onEvent<K extends BleedingEventType>(type: K, detail: BleedingEventDetails[K]): void {
    if (type === "error") this.ui.error((detail as BleedingEventDetails["error"]).message);
    else if (type === "stop") {
      const d = detail as BleedingEventDetails["stop"];
      this.ui.event(
        `cut ${d.source + 1}: stopped (${d.reason}) after ${(d.length * 100).toFixed(1)} cm, ${d.time.toFixed(1)} s`,
      );
    } else if (type === "pool") this.ui.event(`cut ${(detail as BleedingEventDetails["pool"]).source + 1}: pooling`);
  }

  private resize(): void {
    const el = this.canvas.parentElement ?? document.body;
    const w = Math.max(1, el.clientWidth);
    const h = Math.max(1, el.clientHeight);
    this.renderer.setSize(w, h, false);
    this.stage.resize(w, h);
    // Keep the organ clear of the GUI panel (top right) on wide screens: shift the image left.
    const camera = this.stage.camera;
    const shift = w > 800 ? Math.min(130, w * 0.12) : 0;
    if (shift > 0) camera.setViewOffset(w, h, shift, 0, w, h);
    else camera.clearViewOffset();
    camera.updateProjectionMatrix();
  }

  private frame(time: number): void {
    this.timer.update(time);
    const dt = Math.min(this.timer.getDelta(), 0.25);
    this.stage.bleedRate = this.params.bleedRate;
    try {
      this.stage.update(this.params.paused ? 0 : dt);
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
    }
  }

  private statusLine(): string {
    const s = this.stats();
    const info = this.stage.info;
    if (!info) return this.idleStatus;
    const model = `${this.stage.name} (${info.units}${info.unitsGuessed ? ", guessed" : ""})`;
    const cuts = `${s.sources} cut${s.sources === 1 ? "" : "s"}`;
    const tiles = `${s.tiles} tiles (${s.frozenTiles} static, ${s.polygonized} redrawn/frame)`;
    return `${s.fps.toFixed(0)} fps · ${model} · ${cuts} · ${tiles}`;
  }
}
