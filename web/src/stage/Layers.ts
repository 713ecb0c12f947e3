// An organ's blood, in layers: each layer is one Bleeding with its own BleedingView, made
// with the bleeding options in force at its first cut. After the options change the next
// cut starts a new layer; older layers keep running with theirs, their blood stays drawn.
// A layer whose view fails stops (its "error" event says why); the others carry on.
// Events of every layer come out of one listener, with source ids counted across layers.
import type { Object3D } from "three";
import { Bleeding, type BleedingOptions, type FlowOptions } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import { BleedingView, type BleedingViewOptions, type BleedingViewStats } from "../render/BleedingView.js";
import { BLEEDING_EVENTS, type BleedingEventDetails, type BleedingEventType } from "../render/events.js";
import { setBloodAgeScale, setBloodTime } from "../render/materials.js";
import type { StainSink } from "../render/stain.js";

/** What a new layer is made with. */
export interface LayerSettings {
  bleeding: BleedingOptions;
  /** Everything but the surface, which is the organ's. */
  view: Omit<BleedingViewOptions, "surface">;
}

export type LayerListener = <K extends BleedingEventType>(type: K, detail: BleedingEventDetails[K]) => void;

interface Layer {
  bleeding: Bleeding;
  view: BleedingView;
  /** The layer's source ids to the ids the listener hears. */
  ids: Map<number, number>;
}

/** Stats of no blood at all. */
export function emptyStats(): BleedingViewStats {
  return {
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
}

export class Layers {
  private readonly parent: Object3D;
  private readonly surface: Surface;
  private readonly listener: LayerListener;
  private readonly marks: StainSink | null;
  private layers: Layer[] = [];
  private optionsChanged = true;
  private nextId = 0;
  /** How fast blood ages on screen (1: real time; more: a time-lapse of its ageing). */
  ageScale = 1;

  /**
   * New layers' views go into `parent` (the surface's frame); every layer's events go to
   * `listener`; the blood every view lays is told to `marks` (the stains it leaves).
   */
  constructor(parent: Object3D, surface: Surface, listener: LayerListener, marks: StainSink | null = null) {
    this.parent = parent;
    this.surface = surface;
    this.listener = listener;
    this.marks = marks;
  }

  get count(): number {
    return this.layers.length;
  }

  /** Shows or hides every layer's blood (the marks it left stay): the look test's mask of where blood is. */
  showBlood(visible: boolean): void {
    for (const layer of this.layers) layer.view.visible = visible;
  }

  /** Seconds the newest layer's bleeding has run. */
  get time(): number {
    return this.layers[this.layers.length - 1]?.bleeding.time ?? 0;
  }

  get sourceCount(): number {
    return this.layers.reduce((n, l) => n + l.view.stats().sources, 0);
  }

  /** The bleeding options changed: the next cut starts a new layer with them. */
  changed(): void {
    this.optionsChanged = true;
  }

  /** Starts a cut at `at` (the surface's frame) with `settings` for a new layer; throws a readable Error. */
  cut(at: Vec3, settings: () => LayerSettings, flow: FlowOptions = {}): void {
    this.layerForNewCut(settings).view.addSource(at, flow);
  }

  /** Advances every running layer by `dt`. */
  update(dt: number): void {
    for (const { view } of this.layers) {
      view.update(dt);
      // The blood's age is the bleeding's time less the time each part of it was born.
      setBloodTime(view.material, view.bleeding.time);
      setBloodAgeScale(view.material, this.ageScale);
    }
  }

  /** Something still changes on screen: a front moves, a pool grows or a drop falls. */
  get busy(): boolean {
    return this.layers.some(({ view }) => view.busy);
  }

  /** Clears all blood; layers that had stopped run again. */
  reset(): void {
    for (const layer of this.layers) {
      layer.view.reset();
      layer.ids.clear();
    }
  }

  /** Frees every layer (its view and its WASM bleeding); the next cut starts a new one. */
  dispose(): void {
    for (const layer of [...this.layers]) this.free(layer);
    this.optionsChanged = true;
  }

  /** Every layer's stats added up. */
  stats(): BleedingViewStats {
    const total = emptyStats();
    for (const layer of this.layers) {
      const s = layer.view.stats();
      for (const k of Object.keys(total) as (keyof BleedingViewStats)[]) total[k] += s[k];
    }
    return total;
  }

  private layerForNewCut(settings: () => LayerSettings): Layer {
    const current = this.layers[this.layers.length - 1];
    if (current && !this.optionsChanged && !current.view.failed) return current;
    const s = settings();
    const bleeding = new Bleeding(this.surface, s.bleeding);
    let view: BleedingView;
    try {
      view = new BleedingView(bleeding, { ...s.view, surface: this.surface });
    } catch (e) {
      bleeding.free();
      throw e;
    }
    // An empty layer made with old options is replaced, not kept.
    if (current && current.view.stats().sources === 0) this.free(current);
    view.stainSink = this.marks;
    const layer: Layer = { bleeding, view, ids: new Map() };
    for (const type of BLEEDING_EVENTS) view.addEventListener(type, (e) => this.forward(layer, type, e.detail));
    this.layers.push(layer);
    this.parent.add(view);
    this.optionsChanged = false;
    return layer;
  }

  /** Passes a layer's event on, its source id made unique across layers. */
  private forward<K extends BleedingEventType>(layer: Layer, type: K, detail: BleedingEventDetails[K]): void {
    if ("source" in detail) {
      if (type === "start") layer.ids.set(detail.source, this.nextId++);
      const source = layer.ids.get(detail.source) ?? detail.source;
      this.listener(type, { ...detail, source });
    } else {
      this.listener(type, detail);
    }
  }

  private free(layer: Layer): void {
    layer.view.dispose();
    layer.bleeding.free();
    this.layers = this.layers.filter((l) => l !== layer);
  }
}
