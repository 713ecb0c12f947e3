// The organ stage that the demo and <bloodstream-organ> share: one organ to orbit and cut.
// It owns the scene, the camera and the organ (its Surface, the tissue mesh drawn from the
// surface's own welded mesh, and the blood in Layers); it does not own a renderer: the demo
// draws it with its own, the element with the page's shared one.
//
// Scene graph:  scene ─ organ (Group: the yaw/pitch `turn` sets)
//                        └ model (Group: shifts the model's centre to the origin)
//                           ├ tissue (Mesh of surface.mesh(): what is drawn is what is walked)
//                           └ one BleedingView per layer (the surface's frame, meters)
//                ─ drape (setting.ts: in the world, under the organ's lowest point)
//                ─ floorPools (the blood gathered on the drape)
//
// Gravity stays world-down: each view turns it into the model's frame, so when the organ
// turns new blood runs toward the new "down" while blood already laid stays on the tissue.
import { Group, Mesh, PerspectiveCamera, Raycaster, Scene, Vector3, type Box3, type WebGLRenderer } from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { errorMessage, isBloodstreamError } from "../core/errors.js";
import { fetchSurface, type FetchOptions } from "../core/fetch.js";
import { takeWorkerMesh } from "../core/worker/load.js";
import type { BleedingOptions, FlowOptions } from "../core/stream.js";
import type { Surface, SurfaceInfo } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import type { BleedingViewStats } from "../render/BleedingView.js";
import { FloorPools } from "../render/FloorPools.js";
import { createBloodMaterial, createTissueMaterial, setBloodAgeScale, setBloodTime } from "../render/materials.js";
import { pickSurface, type Picked } from "../render/pick.js";
import { TissueStain, type StainSink } from "../render/stain.js";
import { geometryFromMesh } from "../render/surfaceGeometry.js";
import { BloodPrograms } from "./bloodPrograms.js";
import { listenForClicks } from "./clicks.js";
import { Layers, emptyStats, type LayerListener } from "./Layers.js";
import { frameCamera, lightScene } from "./lights.js";
import { cameraRay } from "./screen.js";
import { Drape } from "./setting.js";

/** Load options: the model's `units` (default "auto"), `maxBytes` (default 256 MiB), an abort signal, `onProgress` (phase + fraction: the surface is built in a worker where the page has one; stage/progressBar.ts shows it). */
export type StageLoadOptions = Omit<FetchOptions, "resolve">;

/** Bleeding settings for new cuts (c1, c2, speed model, ball radius, …: the core's defaults). */
export type CutOptions = Omit<BleedingOptions, "gravity">;

/** The organ shown, and what it owns. */
interface Shown {
  surface: Surface;
  info: SurfaceInfo;
  name: string;
  tissue: Mesh;
  layers: Layers;
  /** Where blood has run on the tissue (outlasts a reset of the blood). */
  stain: TissueStain;
}

export class OrganStage {
  readonly scene = new Scene();
  readonly camera = new PerspectiveCamera(35, 1, 0.001, 10);
  /** Turned by `turn(yaw, pitch)`; gravity stays world-down. */
  readonly organ = new Group();
  /** Shifts the model's centre to the origin. */
  readonly model = new Group();
  controls: OrbitControls | null = null;
  /** mL/min a new cut bleeds (undefined: the Bleeding's default, a 2 mL/min ooze). */
  bleedRate: number | undefined;
  /** A click on the organ cuts (false: the host handles clicks itself, e.g. the exercise's tools). */
  cutOnClick = true;
  /** The cloth the organ lies on (drops that miss the organ land on it). */
  readonly drape = new Drape(1.4, 0.36);
  /** Blood that dripped onto the drape, in puddles. */
  readonly floorPools: FloorPools;
  /** How fast blood ages on screen: 1 real time, more a time-lapse of its ageing. */
  bloodAgeScale = 1;
  /** Bleeding updates per frame: more than 1 fast-forwards the blood (each update steps at most the view's `maxStep`). */
  fastForward = 1;

  private readonly tissueMaterial = createTissueMaterial();
  private readonly floorBlood = createBloodMaterial();
  private readonly bloodPrograms = new BloodPrograms();
  private readonly raycaster = new Raycaster();
  private readonly listener: LayerListener;
  private cutOptions: CutOptions = {};
  private shown: Shown | null = null;
  private target: HTMLElement | null = null;
  private stopClicks: (() => void) | null = null;
  /** Bumped by every load and clear: a load that finishes late sees it changed and frees what it got. */
  private generation = 0;
  private dirty = true;

  /** `listener` hears every bleeding event (start, stop, pool, drip, error) of every cut. */
  constructor(listener: LayerListener) {
    this.listener = listener;
    lightScene(this.scene);
    this.organ.name = "organ";
    this.model.name = "model";
    this.organ.rotation.order = "YXZ";
    this.organ.add(this.model);
    this.floorPools = new FloorPools(this.floorBlood, (at, volume, seed) => this.drape.soak(at, volume, seed));
    this.scene.add(this.organ, this.drape, this.floorPools);
  }

  /** The organ's surface facts (triangles, size, units chosen), or null before one is shown. */
  get info(): SurfaceInfo | null {
    return this.shown?.info ?? null;
  }

  get name(): string | null {
    return this.shown?.name ?? null;
  }

  get tissue(): Mesh | null {
    return this.shown?.tissue ?? null;
  }

  /** Seconds the newest layer's bleeding has run (0 before a cut). */
  get bleedingTime(): number {
    return this.shown?.layers.time ?? 0;
  }

  get sourceCount(): number {
    return this.shown?.layers.sourceCount ?? 0;
  }

  /** Orbit (drag, wheel) and cut (click) with the pointer on `target` (the canvas shown). */
  attach(target: HTMLElement): void {
    this.detach();
    this.target = target;
    this.controls = new OrbitControls(this.camera, target);
    this.controls.addEventListener("change", () => (this.dirty = true));
    this.stopClicks = listenForClicks(target, (x, y) => {
      if (this.cutOnClick) this.cutAt(x, y);
    });
    this.frame();
  }

  detach(): void {
    this.stopClicks?.();
    this.stopClicks = null;
    this.controls?.dispose();
    this.controls = null;
    this.target = null;
  }

  /**
   * Fetches a model and shows it (the old organ is freed first), in steps (`showInSteps`).
   * Resolves with its info, or null when another load or a clear came first; rejects with
   * the core's error.
   */
  async load(url: string | URL, options: StageLoadOptions = {}): Promise<SurfaceInfo | null> {
    this.clear();
    const generation = this.generation;
    const surface = await fetchSurface(url, { units: "auto", ...options });
    if (generation !== this.generation) {
      surface.free();
      return null;
    }
    return this.showInSteps(surface, String(url).split("/").pop() ?? String(url));
  }

  /** Shows `surface` (taking ownership: it is freed with the organ, or here if this throws), in one go. */
  show(surface: Surface, name: string): SurfaceInfo {
    this.clear();
    const steps = this.showSteps(surface, name);
    for (;;) {
      const step = steps.next();
      if (step.done) return step.value;
    }
  }

  /**
   * Shows `surface` as `show` does, one step a task (the drawn mesh, the tissue stain's
   * index, laying the drape), so a million-triangle organ never blocks the page for long.
   * Resolves null (the surface freed) when another load or a clear came first.
   */
  async showInSteps(surface: Surface, name: string): Promise<SurfaceInfo | null> {
    this.clear();
    const generation = this.generation;
    const steps = this.showSteps(surface, name);
    try {
      for (;;) {
        const step = steps.next();
        if (step.done) return step.value;
        await nextTask();
        if (generation !== this.generation) return null;
      }
    } finally {
      // Ends the steps where they are: one left undone frees what the earlier ones made (no value comes back).
      steps.return(undefined as never);
    }
  }

  /** What showing takes, step by step; the organ appears at the last one. */
  private *showSteps(surface: Surface, name: string): Generator<void, SurfaceInfo, void> {
    let tissue: Mesh | null = null;
    let shown = false;
    try {
      const info = surface.info();
      // The worker sends the mesh it drew from (else it is copied out of WASM memory here).
      const mesh = takeWorkerMesh(surface) ?? surface.mesh();
      yield;
      tissue = new Mesh(geometryFromMesh(mesh, info.bbox), this.tissueMaterial);
      tissue.name = "tissue";
      yield;
      const stain = new TissueStain(tissue.geometry, undefined, false);
      yield* stain.indexSteps();
      const layers = new Layers(this.model, surface, this.listener, this.stainSink(stain));
      this.shown = { surface, info, name, tissue, layers, stain };
      shown = true;
      this.model.add(tissue);
      this.frame();
      return info;
    } finally {
      if (!shown) {
        tissue?.geometry.dispose();
        surface.free();
      }
    }
  }

  /** Frees the organ and its blood (GPU and WASM memory); a load in flight is dropped. */
  clear(): void {
    this.generation++;
    const shown = this.shown;
    if (!shown) return;
    this.shown = null;
    shown.layers.dispose();
    shown.tissue.removeFromParent();
    shown.tissue.geometry.dispose();
    shown.surface.free();
    this.drape.clean();
    this.floorPools.clearAll();
    this.dirty = true;
  }

  /**
   * The organ point under a client (CSS px) point of the attached target, or null: in the
   * world and in the model's frame, with the world normal of the surface there (smooth).
   * Cast through the surface's BVH: a million-triangle organ answers a pointer move at once,
   * and a click lands exactly on the surface that blood walks.
   */
  pick(clientX: number, clientY: number): Picked | null {
    const shown = this.shown;
    if (!shown || !this.target) return null;
    const ray = cameraRay(this.raycaster, this.camera, this.target, { x: clientX, y: clientY });
    return ray ? pickSurface(shown.surface, this.model, ray) : null;
  }

  /** Cuts where a client point lands on the organ, as a click does; returns whether it hit. A failure is an "error" event. */
  cutAt(clientX: number, clientY: number): boolean {
    const hit = this.pick(clientX, clientY);
    if (!hit) return false;
    try {
      this.cut([hit.local.x, hit.local.y, hit.local.z]);
    } catch (e) {
      const kind = isBloodstreamError(e) ? e.kind : "internal";
      this.listener("error", { message: `could not start a bleed: ${errorMessage(e)}`, kind, error: e });
    }
    return true;
  }

  /** Cuts at the surface point closest to `at` (the model's frame, meters), bleeding `flow` (else `bleedRate`); throws a readable Error. */
  cut(at: Vec3, flow: FlowOptions = this.bleedRate === undefined ? {} : { rate: this.bleedRate }): void {
    const shown = this.shown;
    if (!shown) throw new Error("no organ is shown");
    shown.layers.cut(at, () => ({ bleeding: { ...this.cutOptions, floor: this.floor() }, view: {} }), flow);
    this.dirty = true;
  }

  /** Bleeding settings for new cuts: the next cut starts a new layer with them. */
  setCutOptions(options: CutOptions): void {
    this.cutOptions = { ...options };
    this.shown?.layers.changed();
  }

  /** Turns the organ (degrees: yaw about the vertical, pitch about the screen's x, roll about its z); gravity stays world-down. */
  turn(yaw: number, pitch: number, roll = 0): void {
    const rad = Math.PI / 180;
    this.organ.rotation.set(pitch * rad, yaw * rad, roll * rad);
    this.organ.updateMatrixWorld(true);
    this.restOnDrape();
    this.dirty = true;
  }

  /** Bleeding updates a frame asks for: `fastForward`, rounded, at least 1. */
  get updatesPerFrame(): number {
    return Math.max(1, Math.round(this.fastForward));
  }

  /** One frame: the camera's damping, then `updates` steps of the blood; returns whether the picture changed (draw it then). */
  update(dt: number, updates = this.updatesPerFrame): boolean {
    this.moveCamera(dt);
    return this.stepBlood(dt, updates);
  }

  /** The camera's damping: once a frame, however many steps the blood takes. */
  moveCamera(dt: number): void {
    if (this.controls?.update(dt)) this.dirty = true;
  }

  /**
   * Advances the blood by `updates` steps of `dt` seconds (a host that acts between steps,
   * like the exercise, passes 1); returns whether the picture changed since the last call.
   */
  stepBlood(dt: number, updates = this.updatesPerFrame): boolean {
    const layers = this.shown?.layers;
    if (layers) layers.ageScale = this.bloodAgeScale;
    for (let i = 0; i < updates; i++) layers?.update(dt);
    setBloodTime(this.floorBlood, layers?.time ?? 0);
    if (this.floorPools.update(layers?.time ?? 0)) this.dirty = true;
    setBloodAgeScale(this.floorBlood, this.bloodAgeScale);
    const changed = this.dirty || (layers?.busy ?? false);
    this.dirty = false;
    return changed;
  }

  /** Clears all blood; stopped layers run again. */
  reset(): void {
    this.shown?.layers.reset();
    this.floorPools.clearAll();
    this.dirty = true;
  }

  /** Shows or hides the blood on the organ (its stain stays), e.g. to see where it is. */
  showBlood(visible: boolean): void {
    this.shown?.layers.showBlood(visible);
    this.dirty = true;
  }

  stats(): BleedingViewStats & { layers: number } {
    const layers = this.shown?.layers;
    return { ...(layers?.stats() ?? emptyStats()), layers: layers?.count ?? 0 };
  }

  /** The drawing area's size, CSS px. */
  resize(width: number, height: number): void {
    this.camera.aspect = Math.max(1, width) / Math.max(1, height);
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  /** Frees everything: the organ, the tissue material, the pointer listeners. */
  dispose(): void {
    this.clear();
    this.detach();
    this.tissueMaterial.dispose();
    this.drape.dispose();
    this.floorPools.dispose();
    this.floorBlood.dispose();
    this.bloodPrograms.dispose();
  }

  /** Readies `renderer` to draw blood in this scene: call before drawing it there (cheap after the first call). */
  prepare(renderer: WebGLRenderer): void {
    this.bloodPrograms.warm(renderer, this.scene, this.camera);
  }

  /** Puts the camera back where it was when the organ was shown. */
  resetCamera(): void {
    this.frame();
  }

  /** Centres the model and frames the camera on it. */
  private frame(): void {
    this.dirty = true;
    const box: Box3 | null | undefined = this.tissue?.geometry.boundingBox;
    if (!box) return;
    this.model.position.copy(box.getCenter(new Vector3())).negate();
    frameCamera(this.camera, this.controls, box.getSize(new Vector3()).length() / 2);
    this.restOnDrape();
  }

  /** Lays the drape under the organ as it lies now. */
  private restOnDrape(): void {
    const box = this.tissue?.geometry.boundingBox;
    if (!box) return;
    this.drape.rest(this.organ, box.getSize(new Vector3()).length() / 2);
    // Just above the cloth, so the puddles do not flicker into it.
    this.floorPools.position.set(0, this.drape.position.y + 0.0003, 0);
  }

  /** The drape's plane in the model's frame, where the core lands drops that miss the organ. */
  private floor(): { point: Vec3; normal: Vec3 } {
    this.scene.updateMatrixWorld(true);
    const point = this.model.worldToLocal(this.drape.getWorldPosition(new Vector3()));
    const up = new Vector3(0, 1, 0).transformDirection(this.model.matrixWorld.clone().invert());
    return { point: [point.x, point.y, point.z], normal: [up.x, up.y, up.z] };
  }

  /** Where the blood's marks go: the tissue's stain, and the drape for drops that land on it. */
  private stainSink(stain: TissueStain): StainSink {
    return {
      stainBalls: (balls) => stain.paintBalls(balls),
      stainSplash: (e) => {
        if (e.kind === "land") stain.paintSplash(e.position, e.volume);
        else {
          const at = this.model.localToWorld(new Vector3(...e.position));
          this.drape.splash(at, e.volume);
          this.floorPools.land(at.sub(this.floorPools.position), e.volume, e.time);
        }
      },
    };
  }
}

/** Resolves in a later task: the page paints and handles input in between. */
function nextTask(): Promise<void> {
  return new Promise((resolve) => setTimeout(resolve, 0));
}
