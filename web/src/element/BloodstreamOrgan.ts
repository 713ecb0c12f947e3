// <bloodstream-organ src="organ.glb"></bloodstream-organ>: an organ to orbit and cut, in any
// page. The organ stage (stage/) does the work; this file is the element's face: attributes,
// properties, methods, DOM events, an error shown inside it. It draws through the page's one
// shared WebGL renderer (SharedRenderer.ts), styles itself with a constructable stylesheet
// and runs no inline script: it works under a strict Content-Security-Policy.
//
// Attributes (all optional): src, units ("auto"), max-bytes (256 MiB), ball-radius (the
// core's), loading ("lazy": load when first on screen, or "eager"). See README, "The element".
// Removing the element frees everything it made: the organ's WASM memory, its geometries
// and material in the shared renderer; a load still in flight is freed when it lands.
import type { LoadProgress } from "../core/fetch.js";
import { LoadProgressBar } from "../stage/progressBar.js";
import { initCore } from "../core/wasm.js";
import { errorMessage, isBloodstreamError, type ErrorKind } from "../core/errors.js";
import type { SurfaceInfo } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import type { BleedingViewStats } from "../render/BleedingView.js";
import type { BleedingEventDetails, BleedingEventType } from "../render/events.js";
import { OrganStage } from "../stage/OrganStage.js";
import {
  ballRadiusAttribute,
  loadingAttribute,
  maxBytesAttribute,
  unitsAttribute,
  type Loading,
  type UnitsAttribute,
} from "./attributes.js";
import { sharedRenderer, type SharedView } from "./SharedRenderer.js";
import { elementStyles } from "./styles.js";

/** `load`: the organ is shown and clicks cut it. */
export interface LoadDetail {
  /** The model's URL, resolved against the page. */
  src: string;
  /** The unit the model was read in (as given, or guessed for "auto"). */
  units: SurfaceInfo["units"];
  unitsGuessed: boolean;
  metersPerUnit: number;
  triangles: number;
  /** Bounding-box size, meters. */
  size: Vec3;
}

/** `error`: shown inside the element too. `kind` is the core's, "webgl" (no WebGL, drawing failed) or "internal". */
export interface OrganErrorDetail {
  message: string;
  kind: ErrorKind | "webgl" | "internal";
  /** The src being loaded, or null when the failure is not about loading. */
  src: string | null;
}

/** Every event the element sends (none bubbles); `detail` as the three.js add-on's events. */
export type BloodstreamOrganEventMap = { load: CustomEvent<LoadDetail>; error: CustomEvent<OrganErrorDetail> } & {
  [K in Exclude<BleedingEventType, "error">]: CustomEvent<BleedingEventDetails[K]>;
};

const MAX_PIXEL_RATIO = 2;

export class BloodstreamOrgan extends HTMLElement {
  static readonly observedAttributes = ["src", "units", "max-bytes", "ball-radius", "loading"];

  private readonly canvas: HTMLCanvasElement;
  private readonly statusEl: HTMLDivElement;
  private readonly errorEl: HTMLDivElement;
  private readonly progress: LoadProgressBar;
  private readonly view: SharedView;
  private stage: OrganStage | null = null;
  private observers: { resize: ResizeObserver; visibility: IntersectionObserver } | null = null;
  private onScreen = false;
  private needsLoad = true;
  /** Bumped by every load and by disconnect: a load that lands late sees it changed. */
  private generation = 0;
  private shownInfo: SurfaceInfo | null = null;
  private failure: OrganErrorDetail | null = null;

  constructor() {
    super();
    const root = this.attachShadow({ mode: "open" });
    root.adoptedStyleSheets = [elementStyles()];
    this.canvas = document.createElement("canvas");
    this.canvas.setAttribute("part", "canvas");
    this.statusEl = part("status");
    this.errorEl = part("error");
    this.errorEl.setAttribute("role", "alert");
    this.errorEl.hidden = true;
    root.append(this.canvas, this.statusEl, this.errorEl);
    this.progress = new LoadProgressBar(root);
    this.view = this.sharedView();
  }

  /** The model URL (attribute `src`), relative to the page. Setting it loads the model. */
  get src(): string {
    return this.getAttribute("src") ?? "";
  }
  set src(value: string) {
    this.setAttribute("src", value);
  }

  /** The model's unit (attribute `units`): "auto" (default), "m", "cm" or "mm". Setting it reloads. */
  get units(): string {
    return this.getAttribute("units") ?? "auto";
  }
  set units(value: UnitsAttribute) {
    this.setAttribute("units", value);
  }

  /** Bytes the model (and each of its buffers) may have (attribute `max-bytes`, default 256 MiB). */
  get maxBytes(): number {
    return maxBytesAttribute(this.getAttribute("max-bytes"));
  }
  set maxBytes(value: number) {
    this.setAttribute("max-bytes", String(value));
  }

  /** Groove ball radius of new cuts, meters (attribute `ball-radius`; undefined: the core's 0.002). */
  get ballRadius(): number | undefined {
    return ballRadiusAttribute(this.getAttribute("ball-radius"));
  }
  set ballRadius(value: number | undefined) {
    if (value === undefined) this.removeAttribute("ball-radius");
    else this.setAttribute("ball-radius", String(value));
  }

  /** "lazy" (default: load when first on screen) or "eager" (attribute `loading`). */
  get loading(): Loading {
    return loadingAttribute(this.getAttribute("loading"));
  }
  set loading(value: Loading) {
    this.setAttribute("loading", value);
  }

  /** An organ is shown and clicks cut it. */
  get loaded(): boolean {
    return this.stage?.tissue != null;
  }

  /** The failure shown in the element, or null. */
  get error(): OrganErrorDetail | null {
    return this.failure;
  }

  /** The organ's surface facts (triangles, size in meters, the units chosen), or null. */
  get info(): SurfaceInfo | null {
    return this.shownInfo;
  }

  /** Cuts made since the organ was loaded (streams, counted across settings). */
  get sourceCount(): number {
    return this.stage?.sourceCount ?? 0;
  }

  /** The blood's tiles and balls (see BleedingView), or null before an organ is shown. */
  stats(): BleedingViewStats | null {
    return this.loaded ? this.stage!.stats() : null;
  }

  /** The organ point under a client (CSS px) point, in the model's frame (meters), or null. */
  pick(clientX: number, clientY: number): Vec3 | null {
    const hit = this.stage?.pick(clientX, clientY);
    return hit ? [hit.local.x, hit.local.y, hit.local.z] : null;
  }

  /** Cuts where a client (CSS px) point lands on the organ, as a click does; returns whether it hit. */
  cutAt(clientX: number, clientY: number): boolean {
    return this.stage?.cutAt(clientX, clientY) ?? false;
  }

  /** Cuts at the surface point closest to `at` (the model's frame, meters); throws a readable Error. */
  cut(at: Vec3): void {
    if (!this.stage) throw new Error("<bloodstream-organ> is not in a page");
    this.stage.cut(at);
  }

  /** Clears all blood (the organ stays). */
  reset(): void {
    this.stage?.reset();
  }

  connectedCallback(): void {
    if (this.stage) return;
    this.stage = new OrganStage((type, detail) => this.onBleedingEvent(type, detail));
    this.stage.attach(this.canvas);
    this.applyCutOptions();
    this.observe();
    sharedRenderer.add(this.view);
    this.needsLoad = true;
    this.maybeLoad();
  }

  disconnectedCallback(): void {
    this.generation++; // a load still in flight frees what it gets
    sharedRenderer.remove(this.view);
    this.observers?.resize.disconnect();
    this.observers?.visibility.disconnect();
    this.observers = null;
    this.stage?.dispose();
    this.stage = null;
    this.shownInfo = null;
    this.onScreen = false;
  }

  attributeChangedCallback(name: string, oldValue: string | null, newValue: string | null): void {
    if (oldValue === newValue || !this.stage) return;
    if (name === "ball-radius") {
      this.applyCutOptions();
      return;
    }
    if (name !== "loading") this.needsLoad = true;
    this.maybeLoad();
  }

  /** Loads when a load is due and the element is on screen (or loading is "eager"). */
  private maybeLoad(): void {
    if (!this.stage || !this.needsLoad) return;
    let loading: Loading;
    try {
      loading = this.loading;
    } catch (e) {
      this.fail(kindOf(e), errorMessage(e), null);
      return;
    }
    if (loading === "lazy" && !this.onScreen) return;
    this.needsLoad = false;
    void this.load();
  }

  private async load(): Promise<void> {
    const stage = this.stage!;
    const generation = ++this.generation;
    const src = this.src;
    this.shownInfo = null;
    this.showError(null);
    stage.clear();
    this.showStatus(src ? "loading…" : "no model (set src)");
    if (!src) return;
    try {
      const options = { units: unitsAttribute(this.getAttribute("units")), maxBytes: this.maxBytes };
      await initCore();
      if (generation !== this.generation) return;
      const url = new URL(src, document.baseURI);
      const onProgress = (p: LoadProgress) => generation === this.generation && this.progress.show(p);
      const info = await stage.load(url, { ...options, onProgress }).finally(() => {
        if (generation === this.generation) this.progress.hide();
      });
      if (!info || generation !== this.generation) return;
      this.shownInfo = info;
      this.showStatus(null);
      this.send("load", loadDetail(url, info));
    } catch (e) {
      if (generation !== this.generation) return;
      this.showStatus(null);
      this.fail(kindOf(e), `could not load ${src}: ${errorMessage(e)}`, src);
    }
  }

  private applyCutOptions(): void {
    try {
      const ballRadius = this.ballRadius;
      this.stage?.setCutOptions(ballRadius === undefined ? {} : { ballRadius });
    } catch (e) {
      this.fail(kindOf(e), errorMessage(e), null);
    }
  }

  private onBleedingEvent<K extends BleedingEventType>(type: K, detail: BleedingEventDetails[K]): void {
    if (type === "error") {
      const { kind, message } = detail as BleedingEventDetails["error"];
      this.fail(kind, message, null);
    } else {
      this.dispatchEvent(new CustomEvent(type, { detail }));
    }
  }

  private observe(): void {
    const resize = new ResizeObserver(() => this.resize());
    resize.observe(this);
    const visibility = new IntersectionObserver((entries) => {
      this.onScreen = entries[entries.length - 1].isIntersecting;
      if (this.onScreen) sharedRenderer.invalidate(this.view);
      this.maybeLoad();
    });
    visibility.observe(this);
    this.observers = { resize, visibility };
    this.resize();
  }

  private resize(): void {
    const ratio = Math.min(window.devicePixelRatio || 1, MAX_PIXEL_RATIO);
    const width = Math.max(1, this.clientWidth);
    const height = Math.max(1, this.clientHeight);
    this.canvas.width = Math.round(width * ratio);
    this.canvas.height = Math.round(height * ratio);
    this.stage?.resize(width, height);
    sharedRenderer.invalidate(this.view);
  }

  /** What the shared renderer sees of this element. */
  private sharedView(): SharedView {
    const element = this;
    return {
      canvas: this.canvas,
      get scene() {
        return element.stage!.scene;
      },
      get camera() {
        return element.stage!.camera;
      },
      get visible() {
        return element.onScreen && element.stage !== null;
      },
      step: (dt) => this.stage?.update(dt) ?? false,
      prepare: (renderer) => this.stage?.prepare(renderer),
      fail: (e) => this.fail("webgl", `drawing failed (is WebGL available?): ${errorMessage(e)}`, null),
    };
  }

  private send<K extends keyof BloodstreamOrganEventMap>(type: K, detail: BloodstreamOrganEventMap[K]["detail"]): void {
    this.dispatchEvent(new CustomEvent(type, { detail }));
  }

  private showStatus(text: string | null): void {
    this.statusEl.textContent = text ?? "";
    this.statusEl.hidden = text === null;
  }

  private showError(detail: OrganErrorDetail | null): void {
    this.failure = detail;
    this.errorEl.textContent = detail?.message ?? "";
    this.errorEl.hidden = detail === null;
  }

  private fail(kind: OrganErrorDetail["kind"], message: string, src: string | null): void {
    const detail = { message, kind, src };
    this.showError(detail);
    this.send("error", detail);
  }
}

export interface BloodstreamOrgan {
  addEventListener<K extends keyof BloodstreamOrganEventMap>(
    type: K,
    listener: (this: BloodstreamOrgan, event: BloodstreamOrganEventMap[K]) => unknown,
    options?: boolean | AddEventListenerOptions,
  ): void;
  addEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | AddEventListenerOptions,
  ): void;
  removeEventListener<K extends keyof BloodstreamOrganEventMap>(
    type: K,
    listener: (this: BloodstreamOrgan, event: BloodstreamOrganEventMap[K]) => unknown,
    options?: boolean | EventListenerOptions,
  ): void;
  removeEventListener(
    type: string,
    listener: EventListenerOrEventListenerObject,
    options?: boolean | EventListenerOptions,
  ): void;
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

function part(name: string): HTMLDivElement {
  const el = document.createElement("div");
  el.className = name;
  el.setAttribute("part", name);
  return el;
}

function kindOf(e: unknown): OrganErrorDetail["kind"] {
  return isBloodstreamError(e) ? e.kind : "internal";
}

function loadDetail(url: URL, info: SurfaceInfo): LoadDetail {
  const { min, max } = info.bbox;
  return {
    src: url.href,
    units: info.units,
    unitsGuessed: info.unitsGuessed,
    metersPerUnit: info.metersPerUnit,
    triangles: info.triangles,
    size: [max[0] - min[0], max[1] - min[1], max[2] - min[2]],
  };
}
