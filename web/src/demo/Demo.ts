// The training demo: one organ you can turn, cut and watch bleed.
//
// Scene graph:  scene ─ organ (Group: the yaw/pitch the GUI sets)
//                        └ model (Group: shifts the model's centre to the origin)
//                           ├ tissue (Mesh built from surface.mesh(): what is drawn is what is walked)
//                           └ one BleedingView per "layer" (blood lives in model space)
//
// Gravity stays world-down; the organ turns, so each frame the model-space down
// (inverse organ rotation applied to (0, -1, 0)) goes to every bleeding: new cuts and
// moving fronts follow it, blood already laid stays where it is.
//
// Changing the bleeding parameters (c1, c2, speed model, drag, ball radius, spacing)
// applies to new cuts: the next cut starts a new layer (a new Bleeding with the new
// options and its own BleedingView); older cuts keep running with the options they were
// made with, and their blood stays drawn. "reset" clears every layer.

import {
  Box3,
  Color,
  DirectionalLight,
  Group,
  HemisphereLight,
  Mesh,
  NeutralToneMapping,
  PMREMGenerator,
  PerspectiveCamera,
  Quaternion,
  Raycaster,
  Scene,
  Timer,
  SRGBColorSpace,
  Vector2,
  Vector3,
  WebGLRenderer,
} from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { RoomEnvironment } from "three/examples/jsm/environments/RoomEnvironment.js";
import { Bleeding, type BleedingOptions } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import type { SpeedModel, Vec3 } from "../core/types.js";
import { BleedingView, type BleedingViewStats } from "../render/BleedingView.js";
import { createTissueMaterial } from "../render/materials.js";
import { geometryFromMesh } from "../render/surfaceGeometry.js";
import { errorMessage } from "./files.js";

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

interface Layer {
  bleeding: Bleeding;
  view: BleedingView;
  failed: boolean;
}

/** Pointer travel (CSS px) between down and up below which a press is a cut, not an orbit. */
const CLICK_SLOP = 5;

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
  private tissue: Mesh | null = null;
  private layers: Layer[] = [];
  private optionsChanged = false;
  private readonly raycaster = new Raycaster();
  private readonly timer = new Timer();
  private readonly ui: DemoUi;
  private down: { id: number; x: number; y: number } | null = null;
  private frames = 0;
  private fpsTime = 0;
  private fps = 0;
  private statusTime = 0;

  constructor(container: HTMLElement, ui: DemoUi) {
    this.ui = ui;
    this.renderer = new WebGLRenderer({ antialias: true });
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.outputColorSpace = SRGBColorSpace;
    this.renderer.toneMapping = NeutralToneMapping;
    this.renderer.toneMappingExposure = 1.0;
    container.appendChild(this.renderer.domElement);

    this.scene.background = new Color(0x16191d);
    const pmrem = new PMREMGenerator(this.renderer);
    this.scene.environment = pmrem.fromScene(new RoomEnvironment(), 0.04).texture;
    this.scene.environmentIntensity = 0.45;
    pmrem.dispose();
    this.scene.add(new HemisphereLight(0xfff4ee, 0x3a1c18, 0.6));
    const key = new DirectionalLight(0xffffff, 2.0);
    key.position.set(-0.5, 1, 0.8);
    const fill = new DirectionalLight(0xffe2d6, 0.7);
    fill.position.set(0.9, 0.2, 0.5);
    const rim = new DirectionalLight(0xffd0c0, 1.0);
    rim.position.set(0.2, 0.6, -1);
    this.scene.add(key, fill, rim);

    this.organ.name = "organ";
    this.model.name = "model";
    this.organ.rotation.order = "YXZ";
    this.organ.add(this.model);
    this.scene.add(this.organ);

    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.enableDamping = true;

    const canvas = this.renderer.domElement;
    canvas.addEventListener("pointerdown", (e) => {
      if (e.button === 0) this.down = { id: e.pointerId, x: e.clientX, y: e.clientY };
    });
    canvas.addEventListener("pointerup", (e) => {
      const down = this.down;
      this.down = null;
      if (!down || down.id !== e.pointerId) return;
      if (Math.hypot(e.clientX - down.x, e.clientY - down.y) < CLICK_SLOP) this.cutAt(e.clientX, e.clientY);
    });
    canvas.addEventListener("pointercancel", () => (this.down = null));
    window.addEventListener("resize", () => this.resize());
    this.resize();
    this.renderer.setAnimationLoop(() => this.frame());
  }

  /** Shows a new organ; the old one (and all blood) is freed. Takes ownership of `surface`. */
  setSurface(surface: Surface, name: string): void {
    const geometry = geometryFromMesh(surface.mesh());
    this.clearLayers();
    if (this.tissue) {
      this.tissue.geometry.dispose();
      this.tissue.removeFromParent();
    }
    this.surface?.free();
    this.surface = surface;
    this.modelName = name;
    this.tissue = new Mesh(geometry, this.tissueMaterial);
    this.tissue.name = "tissue";
    this.model.add(this.tissue);
    const box = geometry.boundingBox ?? new Box3().setFromBufferAttribute(geometry.getAttribute("position") as never);
    const centre = box.getCenter(new Vector3());
    this.model.position.copy(centre).negate();
    this.frameCamera(box.getSize(new Vector3()).length() / 2);
    this.optionsChanged = true;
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
    this.optionsChanged = true;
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
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new Vector2(
      ((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1,
    );
    this.raycaster.setFromCamera(ndc, this.camera);
    const hit = this.raycaster.intersectObject(this.tissue, false)[0];
    if (!hit) return null;
    return { world: hit.point.clone(), local: this.model.worldToLocal(hit.point.clone()) };
  }

  /** Cuts where a click lands on the organ; returns whether it hit. */
  cutAt(clientX: number, clientY: number): boolean {
    const hit = this.pick(clientX, clientY);
    if (!hit) return false;
    try {
      const layer = this.layerForNewCut();
      layer.view.setGravity(this.modelGravity());
      layer.view.addSource([hit.local.x, hit.local.y, hit.local.z]);
      this.ui.error(null);
    } catch (e) {
      this.ui.error(`could not start a bleed: ${errorMessage(e)}`);
    }
    return true;
  }

  /** Clears all blood. */
  reset(): void {
    for (const layer of this.layers) {
      try {
        layer.view.reset();
        layer.failed = false;
      } catch (e) {
        this.ui.error(errorMessage(e));
      }
    }
  }

  get sourceCount(): number {
    return this.layers.reduce((n, l) => n + l.view.stats().sources, 0);
  }

  stats(): BleedingViewStats & { fps: number; layers: number } {
    const total: BleedingViewStats = {
      sources: 0,
      moving: 0,
      pools: 0,
      tiles: 0,
      frozenTiles: 0,
      activeTiles: 0,
      polygonized: 0,
      polygonizations: 0,
      balls: 0,
      drops: 0,
    };
    for (const layer of this.layers) {
      const s = layer.view.stats();
      for (const k of Object.keys(total) as (keyof BleedingViewStats)[]) total[k] += s[k];
    }
    return { ...total, fps: this.fps, layers: this.layers.length };
  }

  /** Client (CSS px) point of the organ surface nearest the middle of its screen image, or null. */
  organScreenCenter(): { x: number; y: number } | null {
    if (!this.tissue) return null;
    const world = this.model.localToWorld(this.tissue.geometry.boundingBox!.getCenter(new Vector3()));
    const p = this.toClient(world);
    return this.pick(p.x, p.y) ? p : null;
  }

  /** Client (CSS px) box of the organ's projected bounding box. */
  organScreenBox(): { left: number; top: number; right: number; bottom: number } | null {
    if (!this.tissue) return null;
    const box = this.tissue.geometry.boundingBox!;
    const out = { left: Infinity, top: Infinity, right: -Infinity, bottom: -Infinity };
    for (let i = 0; i < 8; i++) {
      const corner = new Vector3(
        i & 1 ? box.max.x : box.min.x,
        i & 2 ? box.max.y : box.min.y,
        i & 4 ? box.max.z : box.min.z,
      );
      const p = this.toClient(this.model.localToWorld(corner));
      out.left = Math.min(out.left, p.x);
      out.right = Math.max(out.right, p.x);
      out.top = Math.min(out.top, p.y);
      out.bottom = Math.max(out.bottom, p.y);
    }
    return out;
  }

  private toClient(world: Vector3): { x: number; y: number } {
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = world.clone().project(this.camera);
    return { x: rect.left + ((ndc.x + 1) / 2) * rect.width, y: rect.top + ((1 - ndc.y) / 2) * rect.height };
  }

  private bleedingOptions(): BleedingOptions {
    const p = this.params;
    const r = p.ballRadiusMm / 1000;
    return {
      c1: p.c1,
      c2: p.c2,
      speedModel: p.speedModel,
      drag: p.drag,
      ballRadius: r,
      ballSpacing: Math.min(p.spacing, 1 / 3) * r,
      gravity: this.modelGravity(),
    };
  }

  private layerForNewCut(): Layer {
    const current = this.layers[this.layers.length - 1];
    if (current && !this.optionsChanged && !current.failed) return current;
    if (!this.surface) throw new Error("no organ loaded");
    const options = this.bleedingOptions();
    const bleeding = new Bleeding(this.surface, options);
    const view = new BleedingView(bleeding, {
      surface: this.surface,
      ballRadius: options.ballRadius,
      ballSpacing: options.ballSpacing,
      bleedRate: this.params.bleedRate * 1e-6,
      referenceSpeed: options.c1,
    });
    // An empty layer made with old options is replaced, not kept.
    if (current && current.view.stats().sources === 0) this.disposeLayer(current);
    const layer = { bleeding, view, failed: false };
    this.layers.push(layer);
    this.model.add(view);
    this.optionsChanged = false;
    return layer;
  }

  private disposeLayer(layer: Layer): void {
    layer.view.dispose();
    layer.bleeding.free();
    this.layers = this.layers.filter((l) => l !== layer);
  }

  private clearLayers(): void {
    for (const layer of [...this.layers]) this.disposeLayer(layer);
  }

  private frameCamera(radius: number): void {
    const fov = (this.camera.fov * Math.PI) / 180;
    const distance = (radius / Math.sin(fov / 2)) * 0.9;
    this.camera.near = distance / 100;
    this.camera.far = distance * 10;
    this.camera.position.set(0, distance * 0.42, distance * 0.91);
    this.camera.updateProjectionMatrix();
    this.controls.target.set(0, 0, 0);
    this.controls.minDistance = radius * 0.3;
    this.controls.maxDistance = distance * 4;
    this.controls.update();
  }

  private resize(): void {
    const el = this.renderer.domElement.parentElement ?? document.body;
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
      const g = this.modelGravity();
      for (const layer of this.layers) {
        if (layer.failed) continue;
        try {
          layer.view.bleedRate = this.params.bleedRate * 1e-6;
          layer.view.setGravity(g);
          layer.view.update(dt);
        } catch (e) {
          layer.failed = true; // stop this layer, keep the page alive
          this.ui.error(`bleeding stopped: ${errorMessage(e)}`);
        }
      }
    }
    this.renderer.render(this.scene, this.camera);
    this.frames++;
    this.fpsTime += dt;
    this.statusTime += dt;
    if (this.fpsTime >= 0.5) {
      this.fps = this.frames / this.fpsTime;
      this.frames = 0;
      this.fpsTime = 0;
    }
    if (this.statusTime >= 0.25) {
      this.statusTime = 0;
      const s = this.stats();
      const cuts = `${s.sources} cut${s.sources === 1 ? "" : "s"}`;
      const tiles = `${s.tiles} tiles (${s.frozenTiles} static, ${s.polygonized} redrawn/frame)`;
      this.ui.status(`${this.fps.toFixed(0)} fps · ${this.modelName} · ${cuts} · ${tiles}`);
    }
  }
}
