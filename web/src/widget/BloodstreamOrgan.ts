// <bloodstream-organ src="organ.glb"></bloodstream-organ>: an organ you can orbit and cut,
// in any page. Reuses BleedingView; one WebGL canvas per element.
//
//   import { defineBloodstreamOrgan } from "./widget/BloodstreamOrgan.js";
//   defineBloodstreamOrgan();   // registers the tag (idempotent)
//
// Attributes: src (model URL, default "organ.glb"), ball-radius (meters, default 0.002).
// Dispatches "bloodstream-error" (detail: message) when loading or bleeding fails.
import {
  Color,
  DirectionalLight,
  Group,
  HemisphereLight,
  Mesh,
  PerspectiveCamera,
  Raycaster,
  Scene,
  SRGBColorSpace,
  Timer,
  Vector2,
  Vector3,
  WebGLRenderer,
} from "three";
import { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { initCore } from "../core/wasm.js";
import { fetchSurface } from "../core/fetch.js";
import { Bleeding } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import { BleedingView } from "../render/BleedingView.js";
import { createTissueMaterial } from "../render/materials.js";
import { geometryFromMesh } from "../render/surfaceGeometry.js";

export class BloodstreamOrgan extends HTMLElement {
  private renderer: WebGLRenderer | null = null;
  private surface: Surface | null = null;
  private bleeding: Bleeding | null = null;
  private view: BleedingView | null = null;
  private tissue: Mesh | null = null;
  private readonly scene = new Scene();
  private readonly camera = new PerspectiveCamera(35, 1, 0.001, 10);
  private readonly model = new Group();
  private readonly timer = new Timer();
  private controls: OrbitControls | null = null;
  private resizeObserver: ResizeObserver | null = null;
  private down: { x: number; y: number } | null = null;

  connectedCallback(): void {
    if (this.renderer) return;
    if (!this.style.display) this.style.display = "block";
    const renderer = new WebGLRenderer({ antialias: true });
    renderer.outputColorSpace = SRGBColorSpace;
    renderer.domElement.style.width = "100%";
    renderer.domElement.style.height = "100%";
    this.appendChild(renderer.domElement);
    this.renderer = renderer;
    this.scene.background = new Color(0x16191d);
    const key = new DirectionalLight(0xffffff, 2);
    key.position.set(-0.5, 1, 0.8);
    this.scene.add(new HemisphereLight(0xfff4ee, 0x3a1c18, 0.8), key, this.model);
    this.controls = new OrbitControls(this.camera, renderer.domElement);
    renderer.domElement.addEventListener("pointerdown", (e) => (this.down = { x: e.clientX, y: e.clientY }));
    renderer.domElement.addEventListener("pointerup", (e) => {
      if (this.down && Math.hypot(e.clientX - this.down.x, e.clientY - this.down.y) < 5) this.cut(e.clientX, e.clientY);
      this.down = null;
    });
    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(this);
    renderer.setAnimationLoop(() => this.frame());
    void this.load(this.getAttribute("src") ?? "organ.glb");
  }

  disconnectedCallback(): void {
    this.renderer?.setAnimationLoop(null);
    this.resizeObserver?.disconnect();
    this.view?.dispose();
    this.bleeding?.free();
    this.surface?.free();
    this.tissue?.geometry.dispose();
    (this.tissue?.material as { dispose?: () => void } | undefined)?.dispose?.();
    this.controls?.dispose();
    this.renderer?.dispose();
    this.renderer?.domElement.remove();
    this.renderer = null;
    this.view = null;
    this.bleeding = null;
    this.surface = null;
    this.tissue = null;
  }

  private async load(src: string): Promise<void> {
    try {
      await initCore();
      const surface = await fetchSurface(new URL(src, document.baseURI));
      const ballRadius = Number(this.getAttribute("ball-radius") ?? 0.002);
      this.surface = surface;
      this.bleeding = new Bleeding(surface, { ballRadius });
      this.view = new BleedingView(this.bleeding, { surface, ballRadius });
      this.tissue = new Mesh(geometryFromMesh(surface.mesh()), createTissueMaterial());
      this.model.add(this.tissue, this.view);
      const box = this.tissue.geometry.boundingBox!;
      this.model.position.copy(box.getCenter(new Vector3()).negate());
      const radius = box.getSize(new Vector3()).length() / 2;
      const distance = (radius / Math.sin((this.camera.fov * Math.PI) / 360)) * 0.9;
      this.camera.position.set(0, distance * 0.42, distance * 0.91);
      this.camera.near = distance / 100;
      this.camera.far = distance * 10;
      this.camera.updateProjectionMatrix();
      this.controls?.update();
    } catch (e) {
      this.fail(e);
    }
  }

  private cut(clientX: number, clientY: number): void {
    if (!this.tissue || !this.view || !this.renderer) return;
    const rect = this.renderer.domElement.getBoundingClientRect();
    const ndc = new Vector2(
      ((clientX - rect.left) / rect.width) * 2 - 1,
      -((clientY - rect.top) / rect.height) * 2 + 1,
    );
    const raycaster = new Raycaster();
    raycaster.setFromCamera(ndc, this.camera);
    const hit = raycaster.intersectObject(this.tissue, false)[0];
    if (!hit) return;
    const local = this.model.worldToLocal(hit.point.clone());
    try {
      this.view.addSource([local.x, local.y, local.z]);
    } catch (e) {
      this.fail(e);
    }
  }

  private frame(): void {
    if (!this.renderer) return;
    this.timer.update();
    this.controls?.update();
    try {
      this.view?.update(this.timer.getDelta());
    } catch (e) {
      this.view = null; // stop bleeding, keep the element alive
      this.fail(e);
    }
    this.renderer.render(this.scene, this.camera);
  }

  private resize(): void {
    if (!this.renderer) return;
    const w = Math.max(1, this.clientWidth);
    const h = Math.max(1, this.clientHeight || 360);
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
  }

  private fail(e: unknown): void {
    const message = e instanceof Error ? e.message : String(e);
    this.dispatchEvent(new CustomEvent("bloodstream-error", { detail: message, bubbles: true }));
  }
}

/** Registers <bloodstream-organ> once. */
export function defineBloodstreamOrgan(tag = "bloodstream-organ"): void {
  if (!customElements.get(tag)) customElements.define(tag, BloodstreamOrgan);
}
