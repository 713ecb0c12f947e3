// The training demo: one organ you can turn, cut and watch bleed.
//
// Scene graph:  scene ─ organ (Group: the yaw/pitch the GUI sets)
//                        └ model (Group: shifts the model's centre to the origin)
//                           ├ tissue (Mesh built from surface.mesh(): what is drawn is what is walked)
//                           └ one BleedingView per layer (blood lives in model space; see Layers)
//
// Gravity stays world-down; the organ turns, so each frame the model-space down
// (inverse organ rotation applied to (0, -1, 0)) goes to every bleeding: new cuts and
// moving fronts follow it, blood already laid stays where it is.
//
// Changing the bleeding parameters (c1, c2, speed model, drag, ball radius, spacing)
// applies to new cuts: the next cut starts a new layer. "reset" clears every layer.
// The parameters are physical (m/s, mm, mL/s); a model in millimetres (see units.ts)
// gets them scaled to its units.

import { Group, Mesh, PerspectiveCamera, Quaternion, Raycaster, Scene, Timer, Vector3, WebGLRenderer } from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import type { Surface } from "../core/surface.js";
import type { SpeedModel, Vec3 } from "../core/types.js";
import type { BleedingViewStats } from "../render/BleedingView.js";
import { listenForClicks } from "../render/clicks.js";
import { createTissueMaterial } from "../render/materials.js";
import { clientBox, pickAt, toClient, type ClientBox, type ClientPoint } from "../render/screen.js";
import { addReflections, createRenderer, frameCamera, lightScene } from "../render/stage.js";
import { geometryFromMesh } from "../render/surfaceGeometry.js";
import { bleedingOptionsIn, unitsPerMeter } from "../render/units.js";
import { errorMessage } from "../core/errors.js";
import { FrameRate } from "./frameRate.js";
import { Layers, type LayerSettings } from "./Layers.js";

export interface DemoParams {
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
  /** mL/s still bleeding from each cut after its front stopped (pools, drips). */
  bleedRate: number;
  paused: boolean;
  /** Degrees. */
  yaw: number;
  pitch: number;
}

export const DEFAULT_PARAMS: DemoParams = {
  c1: 0.04,
  c2: 0.8,
  speedModel: "closed-form",
  drag: 8,
  ballRadiusMm: 2,
  spacing: 0.25,
  bleedRate: 0.02,
  paused: false,
  yaw: 0,
  pitch: 0,
};

export interface DemoUi {
  status: (text: string) => void;
  error: (message: string | null) => void;
}

export class Demo {
  readonly renderer: WebGLRenderer;
  readonly scene = new Scene();
  readonly camera = new PerspectiveCamera(35, 1, 0.001, 10);
  readonly controls: OrbitControls;
  readonly organ = new Group();
  readonly model = new Group();
  readonly params: DemoParams = { ...DEFAULT_PARAMS };
  readonly tissueMaterial = createTissueMaterial();
  surface: Surface | null = null;
  modelName = "";
  /** Model units per meter of the organ shown: 1000 for a model in millimetres. */
  unitsPerMeter = 1;
  private tissue: Mesh | null = null;
  private readonly layers = new Layers(this.model, () => this.layerSettings());
  private readonly raycaster = new Raycaster();
  private readonly timer = new Timer();
  private readonly frameRate = new FrameRate();
  private readonly ui: DemoUi;
  private statusTime = 0;

  constructor(container: HTMLElement, ui: DemoUi) {
    this.ui = ui;
    this.renderer = createRenderer("studio");
    container.appendChild(this.renderer.domElement);
    lightScene(this.scene, "studio");
    addReflections(this.scene, this.renderer);

    this.organ.name = "organ";
    this.model.name = "model";
    this.organ.rotation.order = "YXZ";
    this.organ.add(this.model);
    this.scene.add(this.organ);

    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = true;
    listenForClicks(this.renderer.domElement, (x, y) => this.cutAt(x, y));
    window.addEventListener("resize", () => this.resize());
    this.resize();
    this.renderer.setAnimationLoop(() => this.frame());
  }

  /** Shows a new organ; the old one (and all blood) is freed. Takes ownership of `surface`. */
  setSurface(surface: Surface, name: string): void {
    const geometry = geometryFromMesh(surface.mesh());
    this.layers.clear();
    if (this.tissue) {
      this.tissue.geometry.dispose();
      this.tissue.removeFromParent();
    }
    this.surface?.free();
    this.surface = surface;
    this.modelName = name;
    this.unitsPerMeter = unitsPerMeter(surface.info().bbox);
    this.tissue = new Mesh(geometry, this.tissueMaterial);
    this.tissue.name = "tissue";
    this.model.add(this.tissue);
    const box = geometry.boundingBox!;
    this.model.position.copy(box.getCenter(new Vector3())).negate();
    frameCamera(this.camera, this.controls, box.getSize(new Vector3()).length() / 2);
  }

  /** Turns the organ (degrees); gravity stays world-down. */
  setTurn(yaw: number, pitch: number): void {
    this.params.yaw = yaw;
    this.params.pitch = pitch;
    this.organ.rotation.set((pitch * Math.PI) / 180, (yaw * Math.PI) / 180, 0);
    this.organ.updateMatrixWorld(true);
  }

  /** The bleeding parameters changed: the next cut starts a new layer with them. */
  bleedingOptionsChanged(): void {
    this.layers.changed();
  }

  /** World down seen from the model: inverse organ rotation applied to (0, -1, 0). */
  modelGravity(): Vec3 {
    const q = this.organ.getWorldQuaternion(new Quaternion()).invert();
    const g = new Vector3(0, -1, 0).applyQuaternion(q);
    return [g.x, g.y, g.z];
  }

  /** Raycasts the organ at a client (CSS px) point; the hit in model coordinates, or null. */
  pick(clientX: number, clientY: number): { local: Vector3; world: Vector3 } | null {
    if (!this.tissue) return null;
    const world = pickAt(this.raycaster, this.camera, this.canvas, this.tissue, { x: clientX, y: clientY });
    return world ? { world, local: this.model.worldToLocal(world.clone()) } : null;
  }

  /** Cuts where a click lands on the organ; returns whether it hit. */
  cutAt(clientX: number, clientY: number): boolean {
    const hit = this.pick(clientX, clientY);
    if (!hit) return false;
    try {
      this.layers.cut([hit.local.x, hit.local.y, hit.local.z], this.modelGravity());
      this.ui.error(null);
    } catch (e) {
      this.ui.error(`could not start a bleed: ${errorMessage(e)}`);
    }
    return true;
  }

  /** Clears all blood. */
  reset(): void {
    this.layers.reset((message) => this.ui.error(message));
  }

  get sourceCount(): number {
    return this.layers.sourceCount;
  }

  stats(): BleedingViewStats & { fps: number; layers: number } {
    return { ...this.layers.stats(), fps: this.frameRate.fps, layers: this.layers.count };
  }

  /** Client (CSS px) point of the organ surface nearest the middle of its screen image, or null. */
  organScreenCenter(): ClientPoint | null {
    if (!this.tissue) return null;
    const world = this.model.localToWorld(this.tissue.geometry.boundingBox!.getCenter(new Vector3()));
    const p = toClient(world, this.camera, this.canvas);
    return this.pick(p.x, p.y) ? p : null;
  }

  /** Client (CSS px) box of the organ's projected bounding box. */
  organScreenBox(): ClientBox | null {
    if (!this.tissue) return null;
    return clientBox(this.tissue.geometry.boundingBox!, this.model, this.camera, this.canvas);
  }

  private get canvas(): HTMLCanvasElement {
    return this.renderer.domElement;
  }

  /** Blood after a front stops, in model units³/s (the GUI's is mL/s). */
  private bleedRate(): number {
    return this.params.bleedRate * 1e-6 * this.unitsPerMeter ** 3;
  }

  private layerSettings(): LayerSettings {
    if (!this.surface) throw new Error("no organ loaded");
    const p = this.params;
    const r = p.ballRadiusMm / 1000;
    const bleeding = bleedingOptionsIn(this.unitsPerMeter, {
      c1: p.c1,
      c2: p.c2,
      speedModel: p.speedModel,
      drag: p.drag,
      ballRadius: r,
      ballSpacing: Math.min(p.spacing, 1 / 3) * r,
      gravity: this.modelGravity(),
    });
    const view = {
      unitsPerMeter: this.unitsPerMeter,
      ballRadius: bleeding.ballRadius,
      ballSpacing: bleeding.ballSpacing,
      bleedRate: this.bleedRate(),
      referenceSpeed: bleeding.c1,
    };
    return { surface: this.surface, bleeding, view };
  }

  private resize(): void {
    const el = this.canvas.parentElement ?? document.body;
    const w = Math.max(1, el.clientWidth);
    const h = Math.max(1, el.clientHeight);
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    // Keep the organ clear of the GUI panel (top right) on wide screens: shift the image left.
    const shift = w > 800 ? Math.min(130, w * 0.12) : 0;
    if (shift > 0) this.camera.setViewOffset(w, h, shift, 0, w, h);
    else this.camera.clearViewOffset();
    this.camera.updateProjectionMatrix();
  }

  private frame(): void {
    this.timer.update();
    const dt = Math.min(this.timer.getDelta(), 0.25);
    this.controls.update();
    if (!this.params.paused) {
      this.layers.update(dt, this.modelGravity(), this.bleedRate(), (message) => this.ui.error(message));
    }
    this.renderer.render(this.scene, this.camera);
    this.frameRate.tick(dt);
    this.statusTime += dt;
    if (this.statusTime >= 0.25) {
      this.statusTime = 0;
      this.ui.status(this.statusLine());
    }
  }

  private statusLine(): string {
    const s = this.stats();
    const model = this.unitsPerMeter === 1000 ? `${this.modelName} (mm model)` : this.modelName;
    const cuts = `${s.sources} cut${s.sources === 1 ? "" : "s"}`;
    const tiles = `${s.tiles} tiles (${s.frozenTiles} static, ${s.polygonized} redrawn/frame)`;
    return `${s.fps.toFixed(0)} fps · ${model} · ${cuts} · ${tiles}`;
  }
}
