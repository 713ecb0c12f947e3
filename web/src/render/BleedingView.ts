// BleedingView: draws a `Bleeding` (any number of cuts on one surface) as metaballs
// (paper §1.3) through three.js MarchingCubes, tiled so that the groove is static.
//
//   const view = new BleedingView(bleeding, { surface });
//   organ.add(view);                 // the view lives in the organ's (model) space
//   view.addSource([x, y, z]);       // a cut, in model coordinates
//   each frame: view.setGravity(modelSpaceDown); view.update(dt);
//   view.dispose();                  // frees what the view made; the caller frees bleeding/surface
//
// Per frame the view steps the bleeding, takes the new groove balls of every source
// (BleedSource) into a TileGrid, adds the front droplets as moving balls, and has
// TileMeshes polygonize only the tiles the grid names (near the fronts and growing pools);
// tiles left behind freeze into static meshes. Wound marks and falling drops are drawn beside.

import { Object3D, Vector3, type Material } from "three";
import type { Bleeding } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import { dropletRadius, movingDropletBall } from "./balls.js";
import { BleedSource } from "./BleedSource.js";
import { Drops } from "./Drops.js";
import type { FieldBall } from "./field.js";
import { createBloodMaterial } from "./materials.js";
import { TileGrid } from "./TileGrid.js";
import { TileMeshes } from "./TileMeshes.js";
import { resolveViewOptions, type BleedingViewOptions, type ResolvedViewOptions } from "./viewOptions.js";
import { WoundMarks } from "./WoundMarks.js";

export type { BleedingViewOptions } from "./viewOptions.js";

export interface BleedingViewStats {
  sources: number;
  moving: number;
  pools: number;
  tiles: number;
  frozenTiles: number;
  activeTiles: number;
  /** Tiles polygonized in the last update. */
  polygonized: number;
  /** Polygonizations since the start (or the last clear). */
  polygonizations: number;
  balls: number;
  drops: number;
}

export class BleedingView extends Object3D {
  readonly bleeding: Bleeding;
  readonly grid: TileGrid;
  readonly material: Material;
  surface: Surface | null;
  /** Blood rate after the front stopped (model units³/s: m³/s in meters); applies to pools and drips at once. */
  bleedRate: number;
  readonly ballRadius: number;
  readonly ballSpacing: number;
  readonly normalOffset: number;

  private readonly options: ResolvedViewOptions;
  private readonly ownsMaterial: boolean;
  private readonly tiles: TileMeshes;
  private readonly wounds: WoundMarks;
  private readonly drops: Drops;
  private readonly sources: BleedSource[] = [];
  private gravity = new Vector3(0, -1, 0);
  private time = 0;
  private ballCount = 0;
  private polygonizedLast = 0;

  constructor(bleeding: Bleeding, options: BleedingViewOptions = {}) {
    super();
    this.name = "BleedingView";
    this.bleeding = bleeding;
    this.surface = options.surface ?? null;
    const o = resolveViewOptions(options);
    this.options = o;
    this.ballRadius = o.ballRadius;
    this.ballSpacing = o.ballSpacing;
    this.bleedRate = o.bleedRate;
    this.normalOffset = o.normalOffset;
    this.grid = new TileGrid({ cellSize: o.ballRadius / o.cellsPerRadius, tileCells: o.tileCells });
    this.ownsMaterial = !options.material;
    this.material = options.material ?? createBloodMaterial();
    this.tiles = new TileMeshes(this.grid, this.material);
    this.wounds = new WoundMarks(o.ballRadius);
    this.drops = new Drops(this.material, {
      radius: 1.2 * o.ballRadius,
      fall: o.dropFall,
      unitsPerMeter: o.unitsPerMeter,
    });
    this.add(this.tiles, this.wounds, this.drops);
  }

  /** Starts a cut at the surface point closest to `at` (model space); returns its source id. */
  addSource(at: Vec3): number {
    const id = this.bleeding.addSource(at);
    this.syncSources();
    return id;
  }

  /** Model-space gravity (world down seen from the organ): new cuts and moving fronts follow it, drops fall along it. */
  setGravity(g: Vec3): void {
    this.bleeding.setGravity(g);
    this.gravity.set(g[0], g[1], g[2]).normalize();
  }

  /** Advances the blood by `dt` seconds (clamped to `maxStep`) and redraws the tiles that changed. */
  update(dt: number): void {
    const step = Math.min(Math.max(0, Number.isFinite(dt) ? dt : 0), this.options.maxStep);
    if (this.options.stepBleeding && step > 0) this.bleeding.step(step);
    this.time += step;
    this.syncSources();
    const dynamic: FieldBall[] = [];
    for (const source of this.sources) {
      const moving = this.updateSource(source, step);
      if (moving) dynamic.push(moving);
    }
    this.drops.update(step, this.gravity);
    const todo = this.grid.plan(dynamic);
    for (const tile of todo) this.tiles.draw(tile);
    this.polygonizedLast = todo.length;
  }

  /** Removes all blood (and the cuts from the bleeding). */
  reset(): void {
    this.bleeding.clear();
    this.clearDrawing();
  }

  stats(): BleedingViewStats {
    const grid = this.grid.stats();
    return {
      sources: this.sources.length,
      moving: this.sources.filter((s) => s.stop === null).length,
      pools: this.sources.filter((s) => s.pool).length,
      tiles: grid.tiles,
      frozenTiles: grid.frozen,
      activeTiles: grid.active,
      polygonized: this.polygonizedLast,
      polygonizations: grid.total,
      balls: this.ballCount,
      drops: this.drops.count,
    };
  }

  dispose(): void {
    this.clearDrawing();
    this.tiles.dispose();
    this.wounds.dispose();
    this.drops.dispose();
    if (this.ownsMaterial) this.material.dispose();
    this.removeFromParent();
  }

  private clearDrawing(): void {
    this.tiles.removeAll();
    this.grid.clear();
    this.wounds.clear();
    this.drops.removeAll();
    this.sources.length = 0;
    this.ballCount = 0;
    this.polygonizedLast = 0;
  }

  /** Picks up sources added to the bleeding (by `addSource` or directly). */
  private syncSources(): void {
    const count = this.bleeding.sourceCount;
    while (this.sources.length < count) {
      const id = this.sources.length;
      const d = this.bleeding.droplet(id);
      this.sources.push(new BleedSource(id, d, this.options));
      if (this.options.woundMarks) this.wounds.mark(d.position, d.normal, this.gravity);
    }
  }

  /** Lays one source's new static balls and drops; returns its front droplet while it moves. */
  private updateSource(source: BleedSource, step: number): FieldBall | null {
    this.addStatic(source.grooveBalls(this.bleeding.takeNewBalls(source.id)));
    const d = this.bleeding.droplet(source.id);
    const radius = dropletRadius(d, this.options.dropletScale * this.ballRadius);
    // A droplet come to rest becomes a static ball, so its tiles can freeze.
    if (d.stop !== null && source.stop === null) this.addStatic([source.rest(d, radius, this.bleedRate)]);
    this.addStatic(source.poolBalls(step, this.bleedRate, this.surface));
    this.drops.spawn(source.dropStart, source.dropsDue(step, this.bleedRate));
    return d.stop === null ? movingDropletBall(d, radius, this.time, source.phase, this.options) : null;
  }

  private addStatic(balls: FieldBall[]): void {
    for (const ball of balls) this.grid.addBall(ball);
    this.ballCount += balls.length;
  }
}
