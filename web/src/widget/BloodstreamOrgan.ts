// <bloodstream-organ src="organ.glb"></bloodstream-organ>: an organ you can orbit and cut,
// in any page. Reuses BleedingView; one WebGL canvas per element, in its shadow root.
//
//   import { defineBloodstreamOrgan } from "./widget/BloodstreamOrgan.js";
//   defineBloodstreamOrgan();   // registers the tag (idempotent)
//
// Attributes: src (model URL relative to the page, default "organ.glb"), ball-radius
// (meters, default 0.002). Changing either reloads the organ (all blood is cleared).
// A model over 5 units across is taken to be in millimetres (render/units.ts).
// Size it with CSS like any block (default 100% × 360px); the canvas follows.
// Click (press and release without moving) cuts; drag orbits, wheel zooms.
// Events (bubbling, composed): "bloodstream-ready" once an organ is shown and cuts work;
// "bloodstream-error" (detail: the message) when loading or bleeding fails. The message is
// also shown inside the element; the page is never left with an uncaught exception.
// Removing the element frees everything: the WebGL context, geometries, materials and the
// WASM Bleeding and Surface. Drawing pauses while the element is scrolled out of view.
import {
  Group,
  Mesh,
  PerspectiveCamera,
  Raycaster,
  Scene,
  Timer,
  Vector3,
  type MeshPhysicalMaterial,
  type WebGLRenderer,
} from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { initCore } from "../core/wasm.js";
import { errorMessage } from "../core/errors.js";
import { fetchSurface } from "../core/fetch.js";
import { Bleeding } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import { BleedingView, type BleedingViewStats } from "../render/BleedingView.js";
import { listenForClicks } from "../render/clicks.js";
import { createTissueMaterial } from "../render/materials.js";
import { pickAt } from "../render/screen.js";
import { createRenderer, frameCamera, lightScene } from "../render/stage.js";
import { geometryFromMesh } from "../render/surfaceGeometry.js";
import { bleedingOptionsIn, unitsPerMeter } from "../render/units.js";

const DEFAULT_SRC = "organ.glb";
const DEFAULT_BALL_RADIUS = 0.002;

const STYLE = `
  :host {
    display: block;
    position: relative;
    height: 360px;
    overflow: hidden;
    background: #16191d;
    color: #e8e2dc;
    font: 14px/1.4 system-ui, sans-serif;
  }
  :host([hidden]) { display: none; }
  canvas { position: absolute; inset: 0; display: block; width: 100%; height: 100%; touch-action: none; }
  .status { position: absolute; left: 10px; top: 8px; color: #a9a39d; pointer-events: none; }
  .error {
    position: absolute;
    left: 10px;
    right: 10px;
    bottom: 10px;
    padding: 8px 12px;
    background: #5a1717;
    border: 1px solid #a33;
    border-radius: 4px;
    white-space: pre-wrap;
    overflow-wrap: anywhere;
  }
  [hidden] { display: none; }
`;

/** What one loaded model owns; freed together. */
interface Organ {
  surface: Surface;
  bleeding: Bleeding;
  view: BleedingView;
  tissue: Mesh;
  material: MeshPhysicalMaterial;
  /** Bleeding threw: it stops, the organ stays shown. */
  failed: boolean;
}

export class BloodstreamOrgan extends HTMLElement {
  static readonly observedAttributes = ["src", "ball-radius"];

  private readonly scene = new Scene();
  private readonly camera = new PerspectiveCamera(35, 1, 0.001, 10);
  private readonly model = new Group();
  private readonly timer = new Timer();
  private readonly raycaster = new Raycaster();
  private readonly statusEl: HTMLDivElement;
  private readonly errorEl: HTMLDivElement;
  private renderer: WebGLRenderer | null = null;
  private controls: OrbitControls | null = null;
  private resizeObserver: ResizeObserver | null = null;
  private visibilityObserver: IntersectionObserver | null = null;
  private stopClicks: (() => void) | null = null;
  private organ: Organ | null = null;
  /** Bumped by every load and by disconnect: a load that finishes late sees it changed and frees what it got. */
  private generation = 0;
  private visible = false;
  private looping = false;
  private errorText: string | null = null;

  constructor() {
    super();
    const root = this.attachShadow({ mode: "open" });
    const style = document.createElement("style");
    style.textContent = STYLE;
    this.statusEl = document.createElement("div");
    this.statusEl.className = "status";
    this.statusEl.setAttribute("part", "status");
    this.errorEl = document.createElement("div");
    this.errorEl.className = "error";
    this.errorEl.setAttribute("part", "error");
    this.errorEl.setAttribute("role", "alert");
    this.errorEl.hidden = true;
    root.append(style, this.statusEl, this.errorEl);
    lightScene(this.scene, "simple");
    this.model.name = "model";
    this.scene.add(this.model);
  }

  /** The model URL (the `src` attribute, default "organ.glb"). Setting it reloads. */
  get src(): string {
    return this.getAttribute("src") ?? DEFAULT_SRC;
  }
  set src(value: string) {
    this.setAttribute("src", value);
  }

  /** An organ is shown and clicks cut it. */
  get ready(): boolean {
    return this.organ !== null && !this.organ.failed;
  }

  /** The message shown in the element, or null. */
  get error(): string | null {
    return this.errorText;
  }

  /** Cuts made since the organ was loaded. */
  get sourceCount(): number {
    return this.organ?.bleeding.sourceCount ?? 0;
  }

  /** The blood's tiles and balls (see BleedingView), or null before an organ is shown. */
  stats(): BleedingViewStats | null {
    return this.organ?.view.stats() ?? null;
  }

  connectedCallback(): void {
    if (this.renderer) return;
    let renderer: WebGLRenderer;
    try {
      renderer = createRenderer("simple");
    } catch (e) {
      this.fail(`WebGL is not available: ${errorMessage(e)}`);
      return;
    }
    this.renderer = renderer;
    const canvas = renderer.domElement;
    this.shadowRoot!.prepend(canvas);

    this.controls = new OrbitControls(this.camera, canvas);
    this.stopClicks = listenForClicks(canvas, (x, y) => this.cutAt(x, y));

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(this);
    this.visibilityObserver = new IntersectionObserver((entries) => {
      this.visible = entries[entries.length - 1].isIntersecting;
      this.updateLoop();
    });
    this.visibilityObserver.observe(this);
    this.resize();
    void this.load();
  }

  disconnectedCallback(): void {
    this.generation++; // a load still in flight frees what it gets
    this.renderer?.setAnimationLoop(null);
    this.looping = false;
    this.clearOrgan();
    this.resizeObserver?.disconnect();
    this.visibilityObserver?.disconnect();
    this.resizeObserver = null;
    this.visibilityObserver = null;
    this.controls?.dispose();
    this.controls = null;
    this.stopClicks?.();
    this.stopClicks = null;
    if (this.renderer) {
      this.renderer.dispose();
      this.renderer.forceContextLoss(); // browsers allow only a few live WebGL contexts per page
      this.renderer.domElement.remove();
      this.renderer = null;
    }
    this.visible = false;
  }

  attributeChangedCallback(_name: string, oldValue: string | null, newValue: string | null): void {
    if (this.renderer && oldValue !== newValue) void this.load();
  }

  /** The point of the organ under a client (CSS px) point, in model coordinates, or null. */
  pick(clientX: number, clientY: number): Vec3 | null {
    if (!this.organ || !this.renderer) return null;
    const canvas = this.renderer.domElement;
    const world = pickAt(this.raycaster, this.camera, canvas, this.organ.tissue, { x: clientX, y: clientY });
    if (!world) return null;
    const local = this.model.worldToLocal(world);
    return [local.x, local.y, local.z];
  }

  /** Cuts where a client (CSS px) point lands on the organ, as a click does; returns whether it hit. */
  cutAt(clientX: number, clientY: number): boolean {
    const at = this.pick(clientX, clientY);
    if (!at || !this.organ || this.organ.failed) return false;
    try {
      this.organ.view.addSource(at);
    } catch (e) {
      this.fail(`could not start a bleed: ${errorMessage(e)}`);
    }
    return true;
  }

  private async load(): Promise<void> {
    const generation = ++this.generation;
    const src = this.src;
    this.clearOrgan();
    this.showError(null);
    this.statusEl.textContent = "loading…";
    this.statusEl.hidden = false;
    try {
      const ballRadius = Number(this.getAttribute("ball-radius") ?? DEFAULT_BALL_RADIUS);
      if (!(ballRadius > 0 && Number.isFinite(ballRadius))) {
        throw new Error(`ball-radius must be a positive number of meters, got "${this.getAttribute("ball-radius")}"`);
      }
      await initCore();
      const surface = await fetchSurface(new URL(src, document.baseURI));
      if (generation !== this.generation) {
        surface.free(); // disconnected or reloaded meanwhile
        return;
      }
      this.showOrgan(surface, ballRadius);
    } catch (e) {
      if (generation !== this.generation) return;
      this.statusEl.hidden = true;
      this.fail(`could not load ${src}: ${errorMessage(e)}`);
      return;
    }
    this.statusEl.hidden = true;
    this.dispatchEvent(new CustomEvent("bloodstream-ready", { bubbles: true, composed: true }));
  }

  /** Takes ownership of `surface` (freed here if anything fails). */
  private showOrgan(surface: Surface, ballRadius: number): void {
    let bleeding: Bleeding | null = null;
    let view: BleedingView | null = null;
    try {
      // Attributes are in meters; a model in millimetres gets them scaled (see units.ts).
      const u = unitsPerMeter(surface.info().bbox);
      const options = bleedingOptionsIn(u, { ballRadius });
      bleeding = new Bleeding(surface, options);
      view = new BleedingView(bleeding, { surface, unitsPerMeter: u, ballRadius: options.ballRadius });
      const material = createTissueMaterial();
      const tissue = new Mesh(geometryFromMesh(surface.mesh()), material);
      tissue.name = "tissue";
      this.organ = { surface, bleeding, view, tissue, material, failed: false };
    } catch (e) {
      view?.dispose();
      bleeding?.free();
      surface.free();
      throw e;
    }
    this.model.add(this.organ.tissue, view);
    const box = this.organ.tissue.geometry.boundingBox!;
    this.model.position.copy(box.getCenter(new Vector3()).negate());
    frameCamera(this.camera, this.controls, box.getSize(new Vector3()).length() / 2);
    this.updateLoop();
  }

  /** Frees the organ and its blood (GPU and WASM memory). */
  private clearOrgan(): void {
    const organ = this.organ;
    if (!organ) return;
    this.organ = null;
    organ.view.dispose();
    organ.tissue.removeFromParent();
    organ.tissue.geometry.dispose();
    organ.material.dispose();
    organ.bleeding.free();
    organ.surface.free();
    this.updateLoop();
  }

  /** Animates only while an organ is shown and the element is on screen. */
  private updateLoop(): void {
    const renderer = this.renderer;
    if (!renderer) return;
    const run = this.visible && this.organ !== null;
    if (run === this.looping) return;
    this.looping = run;
    if (run) {
      this.timer.reset(); // time off screen does not count
      renderer.setAnimationLoop((t) => this.frame(t));
    } else {
      renderer.setAnimationLoop(null);
      this.render();
    }
  }

  private frame(time: number): void {
    this.timer.update(time);
    this.controls?.update();
    const organ = this.organ;
    if (organ && !organ.failed) {
      try {
        organ.view.update(this.timer.getDelta());
      } catch (e) {
        organ.failed = true; // stop bleeding, keep the organ and the page alive
        this.fail(`bleeding stopped: ${errorMessage(e)}`);
      }
    }
    this.render();
  }

  private render(): void {
    try {
      this.renderer?.render(this.scene, this.camera);
    } catch (e) {
      this.renderer?.setAnimationLoop(null);
      this.looping = false;
      this.fail(`drawing failed: ${errorMessage(e)}`);
    }
  }

  private resize(): void {
    if (!this.renderer) return;
    const w = Math.max(1, this.clientWidth);
    const h = Math.max(1, this.clientHeight);
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.setSize(w, h, false); // the canvas is sized by CSS to fill the element
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    if (!this.looping) this.render();
  }

  private showError(message: string | null): void {
    this.errorText = message;
    this.errorEl.textContent = message ?? "";
    this.errorEl.hidden = message === null;
  }

  private fail(message: string): void {
    this.showError(message);
    this.dispatchEvent(new CustomEvent("bloodstream-error", { detail: message, bubbles: true, composed: true }));
  }
}

declare global {
  interface HTMLElementTagNameMap {
    "bloodstream-organ": BloodstreamOrgan;
  }
}

/** Registers <bloodstream-organ> (or `tag`) once; any number of tags may be registered. */
export function defineBloodstreamOrgan(tag = "bloodstream-organ"): void {
  if (customElements.get(tag)) return;
  // A constructor can back only one tag: further tags get a subclass.
  const taken = customElements.getName(BloodstreamOrgan) !== null;
  customElements.define(tag, taken ? class extends BloodstreamOrgan {} : BloodstreamOrgan);
}
