// The organ stage that the demo and <bloodstream-organ> share: one organ to orbit and cut.
// It owns the scene, the camera and the organ (its Surface, the tissue mesh drawn from the
// surface's own welded mesh, and the blood in Layers); it does not own a renderer: the demo
// draws it with its own, the element with the page's shared one.
//
// Scene graph:  scene ─ organ (Group: the yaw/pitch `turn` sets)
//                        └ model (Group: shifts the model's centre to the origin)
//                           ├ tissue (Mesh of surface.mesh(): what is drawn is what is walked)
//                           └ one BleedingView per layer (the surface's frame, meters)
//
// Gravity stays world-down: each view turns it into the model's frame, so when the organ
// turns new blood runs toward the new "down" while blood already laid stays on the tissue.
import { Group, Mesh, PerspectiveCamera, Raycaster, Scene, Vector3, type Box3 } from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { errorMessage, isBloodstreamError } from "../core/errors.js";
import { fetchSurface, type FetchOptions } from "../core/fetch.js";
import type { BleedingOptions } from "../core/stream.js";
import type { Surface, SurfaceInfo } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import type { BleedingViewStats } from "../render/BleedingView.js";
import { createTissueMaterial } from "../render/materials.js";
import { geometryFromMesh } from "../render/surfaceGeometry.js";
import { listenForClicks } from "./clicks.js";
import { Layers, emptyStats, type LayerListener } from "./Layers.js";
import { frameCamera, lightScene, type Look } from "./lights.js";
import { pickAt } from "./screen.js";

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

  private readonly tissueMaterial = createTissueMaterial();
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
  constructor(look: Look, listener: LayerListener) {
    this.listener = listener;
    lightScene(this.scene, look);
    this.organ.name = "organ";
    this.model.name = "model";
    this.organ.rotation.order = "YXZ";
    this.organ.add(this.model);
    this.scene.add(this.organ);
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

  get sourceCount(): number {
    return this.shown?.layers.sourceCount ?? 0;
  }

  /** Orbit (drag, wheel) and cut (click) with the pointer on `target` (the canvas shown). */
  attach(target: HTMLElement): void {
    this.detach();
    this.target = target;
    this.controls = new OrbitControls(this.camera, target);
    this.controls.addEventListener("change", () => (this.dirty = true));
    this.stopClicks = listenForClicks(target, (x, y) => this.cutAt(x, y));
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
   * Fetches a model and shows it (the old organ is freed first). Resolves with its info,
   * or null when another load or a clear came first; rejects with the core's error.
   */
  async load(url: string | URL, options: StageLoadOptions = {}): Promise<SurfaceInfo | null> {
    this.clear();
    const generation = this.generation;
    const surface = await fetchSurface(url, { units: "auto", ...options });
    if (generation !== this.generation) {
      surface.free();
      return null;
    }
    return this.show(surface, String(url).split("/").pop() ?? String(url));
  }

  /** Shows `surface` (taking ownership: it is freed with the organ, or here if this throws). */
  show(surface: Surface, name: string): SurfaceInfo {
    this.clear();
    let tissue: Mesh | null = null;
    try {
      const info = surface.info();
      tissue = new Mesh(geometryFromMesh(surface.mesh()), this.tissueMaterial);
      tissue.name = "tissue";
      const layers = new Layers(this.model, surface, this.listener);
      this.shown = { surface, info, name, tissue, layers };
    } catch (e) {
      tissue?.geometry.dispose();
      surface.free();
      throw e;
    }
    this.model.add(tissue);
    this.frame();
    return this.shown.info;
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
    this.dirty = true;
  }

  /**
   * The organ point under a client (CSS px) point of the attached target, or null: in the
   * world and in the model's frame, with the world normal of the face there.
   */
  pick(clientX: number, clientY: number): { world: Vector3; local: Vector3; normal: Vector3 } | null {
    const tissue = this.tissue;
    if (!tissue || !this.target) return null;
    const hit = pickAt(this.raycaster, this.camera, this.target, tissue, { x: clientX, y: clientY });
    return hit ? { world: hit.point, local: this.model.worldToLocal(hit.point.clone()), normal: hit.normal } : null;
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

  /** Cuts at the surface point closest to `at` (the model's frame, meters); throws a readable Error. */
  cut(at: Vec3): void {
    const shown = this.shown;
    if (!shown) throw new Error("no organ is shown");
    const flow = this.bleedRate === undefined ? {} : { rate: this.bleedRate };
    shown.layers.cut(at, () => ({ bleeding: this.cutOptions, view: {} }), flow);
    this.dirty = true;
  }

  /** Bleeding settings for new cuts: the next cut starts a new layer with them. */
  setCutOptions(options: CutOptions): void {
    this.cutOptions = { ...options };
    this.shown?.layers.changed();
  }

  /** Turns the organ (degrees); gravity stays world-down. */
  turn(yaw: number, pitch: number): void {
    this.organ.rotation.set((pitch * Math.PI) / 180, (yaw * Math.PI) / 180, 0);
    this.organ.updateMatrixWorld(true);
    this.dirty = true;
  }

  /** Advances the blood by `dt` seconds; returns whether the picture changed (draw it then). */
  update(dt: number): boolean {
    if (this.controls?.update(dt)) this.dirty = true;
    const layers = this.shown?.layers;
    layers?.update(dt);
    const changed = this.dirty || (layers?.busy ?? false);
    this.dirty = false;
    return changed;
  }

  /** Clears all blood; stopped layers run again. */
  reset(): void {
    this.shown?.layers.reset();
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
  }

  /** Centres the model and frames the camera on it. */
  private frame(): void {
    this.dirty = true;
    const box: Box3 | null | undefined = this.tissue?.geometry.boundingBox;
    if (!box) return;
    this.model.position.copy(box.getCenter(new Vector3())).negate();
    frameCamera(this.camera, this.controls, box.getSize(new Vector3()).length() / 2);
  }
}
