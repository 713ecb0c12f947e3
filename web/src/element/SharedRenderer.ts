// One WebGL context for every <bloodstream-organ> on the page. Browsers keep only about 16
// WebGL contexts alive per page, so elements do not get one each (as <model-viewer> does
// not): one renderer, on a canvas that is never shown, draws each visible element's scene
// into a corner of its drawing buffer, and the picture is copied to that element's own 2D
// canvas in the same task (so the buffer needs no preserving). One animation loop steps
// the visible elements and draws only those whose picture changed. The context is given
// back a little after the last element leaves the page.
import type { Camera, Scene, WebGLRenderer } from "three";
import { addReflections, createRenderer, releaseEnvironment } from "../stage/lights.js";

/** What the shared renderer draws for one element. */
export interface SharedView {
  /** The element's 2D canvas, sized in device pixels. */
  readonly canvas: HTMLCanvasElement;
  readonly scene: Scene;
  readonly camera: Camera;
  /** On screen: stepped and drawn. */
  readonly visible: boolean;
  /** Advances by `dt` seconds; returns whether the picture changed. */
  step(dt: number): boolean;
  /** Readies `renderer` to draw this view (before each draw; cheap after the first). */
  prepare?(renderer: WebGLRenderer): void;
  /** WebGL is missing or drawing threw: the view is dropped. */
  fail(error: unknown): void;
}

/** Seconds the context is kept after the last view leaves (an element moved in the page comes back at once). */
const RELEASE_AFTER_MS = 1000;
/** The longest frame step (a tab in the background does not jump the blood). */
const MAX_DT = 0.25;

export class SharedRenderer {
  private renderer: WebGLRenderer | null = null;
  private readonly views = new Set<SharedView>();
  /** Views that must be drawn on the next frame whatever their step says (new, resized). */
  private readonly stale = new Set<SharedView>();
  private frameRequest = 0;
  private releaseTimer: ReturnType<typeof setTimeout> | null = null;
  private lastTime: number | null = null;

  /** What it holds now, for memory checks: live WebGL contexts (0 or 1), and geometries and textures on the GPU. */
  get memory(): { contexts: number; geometries: number; textures: number } {
    const info = this.renderer?.info.memory;
    return { contexts: this.renderer ? 1 : 0, geometries: info?.geometries ?? 0, textures: info?.textures ?? 0 };
  }

  add(view: SharedView): void {
    this.views.add(view);
    this.stale.add(view);
    if (this.releaseTimer !== null) clearTimeout(this.releaseTimer);
    this.releaseTimer = null;
    this.requestFrame();
  }

  remove(view: SharedView): void {
    this.views.delete(view);
    this.stale.delete(view);
    if (this.views.size > 0 || this.releaseTimer !== null) return;
    this.releaseTimer = setTimeout(() => this.release(), RELEASE_AFTER_MS);
  }

  /** The view's picture must be redrawn (resized, shown again). */
  invalidate(view: SharedView): void {
    if (!this.views.has(view)) return;
    this.stale.add(view);
    this.requestFrame();
  }

  private requestFrame(): void {
    if (this.frameRequest === 0) this.frameRequest = requestAnimationFrame((t) => this.frame(t));
  }

  private frame(time: number): void {
    this.frameRequest = 0;
    if (this.views.size === 0) {
      this.lastTime = null;
      return;
    }
    const dt = this.lastTime === null ? 0 : Math.min(MAX_DT, Math.max(0, (time - this.lastTime) / 1000));
    this.lastTime = time;
    for (const view of [...this.views]) {
      if (!view.visible) continue;
      const changed = this.stepView(view, dt);
      if (changed || this.stale.delete(view)) this.draw(view);
    }
    this.requestFrame();
  }

  private stepView(view: SharedView, dt: number): boolean {
    try {
      return view.step(dt);
    } catch (e) {
      this.drop(view, e);
      return false;
    }
  }

  private draw(view: SharedView): void {
    const { canvas } = view;
    const width = canvas.width;
    const height = canvas.height;
    if (width === 0 || height === 0 || !this.views.has(view)) return;
    try {
      const renderer = this.rendererFor(width, height);
      const bufferHeight = renderer.domElement.height;
      // WebGL's viewport counts from the bottom: the picture is the buffer's lower left corner.
      renderer.setViewport(0, 0, width, height);
      renderer.setScissor(0, 0, width, height);
      addReflections(view.scene, renderer);
      view.prepare?.(renderer);
      renderer.render(view.scene, view.camera);
      const context = canvas.getContext("2d");
      if (!context) throw new Error("the element's canvas has no 2D context");
      context.clearRect(0, 0, width, height);
      context.drawImage(renderer.domElement, 0, bufferHeight - height, width, height, 0, 0, width, height);
    } catch (e) {
      this.drop(view, e);
    }
  }

  /** The renderer, its drawing buffer at least `width` × `height` device pixels. */
  private rendererFor(width: number, height: number): WebGLRenderer {
    let renderer = this.renderer;
    if (!renderer) {
      renderer = createRenderer(document.createElement("canvas"));
      renderer.setPixelRatio(1); // sizes here are device pixels already
      renderer.setScissorTest(true);
      const made = renderer;
      made.domElement.addEventListener("webglcontextlost", () => {
        if (this.renderer === made) this.release(); // lost by the browser: drawn again on a new one
      });
      this.renderer = made;
    }
    const buffer = renderer.domElement;
    if (buffer.width < width || buffer.height < height) {
      renderer.setSize(Math.max(buffer.width, width), Math.max(buffer.height, height), false);
    }
    return renderer;
  }

  private drop(view: SharedView, error: unknown): void {
    this.remove(view);
    view.fail(error);
  }

  /** Gives the WebGL context back (a later view makes a new one). */
  private release(): void {
    this.releaseTimer = null;
    const renderer = this.renderer;
    if (!renderer) return;
    this.renderer = null;
    releaseEnvironment(renderer);
    renderer.dispose();
    renderer.forceContextLoss();
    for (const view of this.views) this.stale.add(view);
  }
}

/** The page's one shared renderer. */
export const sharedRenderer = new SharedRenderer();
