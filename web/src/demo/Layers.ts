// The demo's blood, in layers: each layer is one Bleeding with its own BleedingView, made
// with the bleeding options in force at its first cut. After the options change the next
// cut starts a new layer; older layers keep running with theirs, their blood stays drawn.
// A layer whose bleeding throws stops; the others and the page carry on.
import type { Object3D } from "three";
import { Bleeding, type BleedingOptions } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import { BleedingView, type BleedingViewOptions, type BleedingViewStats } from "../render/BleedingView.js";
import { errorMessage } from "../core/errors.js";

/** What a new layer is made with. */
export interface LayerSettings {
  surface: Surface;
  bleeding: BleedingOptions;
  /** Everything but the surface, which is the one above. */
  view: BleedingViewOptions;
}

interface Layer {
  bleeding: Bleeding;
  view: BleedingView;
  failed: boolean;
}

export class Layers {
  private readonly parent: Object3D;
  private readonly settings: () => LayerSettings;
  private layers: Layer[] = [];
  private optionsChanged = true;

  /** New layers' views go into `parent`; `settings` is asked for their options (it may throw). */
  constructor(parent: Object3D, settings: () => LayerSettings) {
    this.parent = parent;
    this.settings = settings;
  }

  get count(): number {
    return this.layers.length;
  }

  get sourceCount(): number {
    return this.layers.reduce((n, l) => n + l.view.stats().sources, 0);
  }

  /** The bleeding options changed: the next cut starts a new layer with them. */
  changed(): void {
    this.optionsChanged = true;
  }

  /** Starts a cut at model point `at` under model-space `gravity`; throws a readable Error. */
  cut(at: Vec3, gravity: Vec3): void {
    const view = this.layerForNewCut().view;
    view.setGravity(gravity);
    view.addSource(at);
  }

  /** Advances every running layer by `dt`; `onError` hears of a layer that stopped. */
  update(dt: number, gravity: Vec3, bleedRate: number, onError: (message: string) => void): void {
    for (const layer of this.layers) {
      if (layer.failed) continue;
      try {
        layer.view.bleedRate = bleedRate;
        layer.view.setGravity(gravity);
        layer.view.update(dt);
      } catch (e) {
        layer.failed = true; // stop this layer, keep the page alive
        onError(`bleeding stopped: ${errorMessage(e)}`);
      }
    }
  }

  /** Clears all blood; layers that had stopped run again. */
  reset(onError: (message: string) => void): void {
    for (const layer of this.layers) {
      try {
        layer.view.reset();
        layer.failed = false;
      } catch (e) {
        onError(errorMessage(e));
      }
    }
  }

  /** Frees every layer (its view and its WASM bleeding); the next cut starts a new one. */
  clear(): void {
    for (const layer of [...this.layers]) this.dispose(layer);
    this.optionsChanged = true;
  }

  /** Every layer's stats added up. */
  stats(): BleedingViewStats {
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
    return total;
  }

  private layerForNewCut(): Layer {
    const current = this.layers[this.layers.length - 1];
    if (current && !this.optionsChanged && !current.failed) return current;
    const settings = this.settings();
    const bleeding = new Bleeding(settings.surface, settings.bleeding);
    const view = new BleedingView(bleeding, { ...settings.view, surface: settings.surface });
    // An empty layer made with old options is replaced, not kept.
    if (current && current.view.stats().sources === 0) this.dispose(current);
    const layer = { bleeding, view, failed: false };
    this.layers.push(layer);
    this.parent.add(view);
    this.optionsChanged = false;
    return layer;
  }

  private dispose(layer: Layer): void {
    layer.view.dispose();
    layer.bleeding.free();
    this.layers = this.layers.filter((l) => l !== layer);
  }
}
