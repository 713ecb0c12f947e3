// Baseline for the frame bench (issue 9): the tile strategy as it was before the sparse
// rewrite, kept verbatim (imports adjusted) so the bench can run both side by side.
// BleedingView: draws a `Bleeding` (any number of cuts on one surface) as metaballs
// (paper §1.3) through three.js MarchingCubes, tiled so that the groove is static.
//
//   On your own mesh (the view makes and frees the Surface and the Bleeding):
//     const blood = new BleedingView(mesh);        // a child of the mesh: follows it
//     blood.cut(raycastHit.point);                 // a world point
//     each frame: blood.update(dt);  at the end: blood.dispose();
//   On a Bleeding you made (the caller frees it and its surface):
//     const view = new BleedingView(bleeding, { surface });
//     organ.add(view); view.addSource([x, y, z]);  // in the surface's frame, meters
//
// Gravity is a world direction (default down): every update turns it into the view's own
// frame, so blood laid stays on the tissue while new blood runs toward the new "down".
// Per frame the view steps the bleeding, takes every source's new groove balls into a
// TileGrid, adds the front droplets as moving balls, and has TileMeshes polygonize only the
// tiles the grid names (near the fronts and growing pools); tiles left behind freeze into
// static meshes. Wound marks and falling drops are drawn beside. It tells what happens as
// events (start, stop, pool, drip, error: see events.ts).

import { Matrix4, Object3D, Vector3, type Material, type Mesh } from "three";
import { bloodstreamError, errorMessage, isBloodstreamError } from "../../../web/src/core/errors.js";
import { Bleeding, SOURCE_BALL_STRIDE, type FlowOptions } from "../../../web/src/core/stream.js";
import type { Surface } from "../../../web/src/core/surface.js";
import type { Vec3 } from "../../../web/src/core/types.js";
import { dropletRadius, movingDropletBall } from "./balls.js";
import { BleedSource } from "./BleedSource.js";
import { Drops } from "../../../web/src/render/Drops.js";
import type { BleedingEventDetails, BleedingEventType, BleedingViewEventMap } from "../../../web/src/render/events.js";
import type { FieldBall } from "./field.js";
import { createBloodMaterial } from "../../../web/src/render/materials.js";
import { surfaceFromMesh, worldScale } from "../../../web/src/render/meshSurface.js";
import { TileGrid } from "./TileGrid.js";
import { TileMeshes } from "./TileMeshes.js";
import {
  resolveViewOptions,
  type BleedingViewOptions,
  type MeshBleedingOptions,
  type ResolvedViewOptions,
} from "./viewOptions.js";
import { WoundMarks } from "../../../web/src/render/WoundMarks.js";

export type { BleedingViewOptions, MeshBleedingOptions } from "./viewOptions.js";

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

const DOWN: Vec3 = [0, -1, 0];
/** Seconds between looks at a pool the core fills (it grows slowly). */
const POOL_POLL = 0.2;

/** What the view bleeds on, and what of it the view made (and so frees). */
interface Target {
  bleeding: Bleeding;
  surface: Surface | null;
  owned: boolean;
  /** Mesh-local units per surface meter (mesh targets): the view's scale in the mesh. */
  scale: number;
}

export class BaselineBleedingView extends Object3D<BleedingViewEventMap> {
  readonly bleeding: Bleeding;
  readonly grid: TileGrid;
  readonly material: Material;
  readonly surface: Surface | null;
  /** World direction of gravity (normalized by the core). */
  readonly gravity: Vector3;
  readonly ballRadius: number;
  readonly ballSpacing: number;
  /** Bleeding or drawing threw: the view stopped (an "error" event said why). */
  failed = false;

  private readonly options: ResolvedViewOptions;
  private readonly owned: boolean;
  private readonly ownsMaterial: boolean;
  private readonly tiles: TileMeshes;
  private readonly wounds: WoundMarks;
  private readonly drops: Drops;
  private readonly sources: BleedSource[] = [];
  /** Gravity in the view's frame, as last given to the bleeding. */
  private readonly localDown: Vector3;
  private readonly inverseWorld = new Matrix4();
  private time = 0;
  private ballCount = 0;
  private polygonizedLast = 0;

  /** On a Mesh: makes the Surface and Bleeding, becomes the mesh's child. */
  constructor(mesh: Mesh, options?: MeshBleedingOptions);
  /** On a Bleeding you made (and free): put the view in the surface's frame yourself. */
  constructor(bleeding: Bleeding, options?: BleedingViewOptions);
  constructor(on: Mesh | Bleeding, options: BleedingViewOptions | MeshBleedingOptions = {}) {
    super();
    this.name = "BleedingView";
    const target = isMesh(on) ? meshTarget(on, options as MeshBleedingOptions) : bleedingTarget(on, options);
    this.bleeding = target.bleeding;
    this.surface = target.surface;
    this.owned = target.owned;
    const core = target.bleeding.options;
    const o = resolveViewOptions(options, core);
    this.options = o;
    this.ballRadius = o.ballRadius;
    this.ballSpacing = o.ballSpacing;
    this.gravity = new Vector3(...(options.gravity ?? DOWN));
    this.localDown = new Vector3(...core.gravity).normalize();
    this.grid = new TileGrid({ cellSize: o.ballRadius / o.cellsPerRadius, tileCells: o.tileCells });
    this.ownsMaterial = !options.material;
    this.material = options.material ?? createBloodMaterial();
    this.tiles = new TileMeshes(this.grid, this.material);
    this.wounds = new WoundMarks(o.ballRadius);
    this.drops = new Drops(this.material);
    this.add(this.tiles, this.wounds, this.drops);
    if (isMesh(on)) {
      this.scale.setScalar(target.scale);
      on.add(this);
    }
  }

  /** Starts a cut at the surface point closest to `at` (the view's frame, meters), bleeding `flow` (else the Bleeding's); returns its stream id. */
  addSource(at: Vec3, flow: FlowOptions = {}): number {
    this.followGravity();
    const id = this.bleeding.addSource(at, flow);
    this.syncSources();
    return id;
  }

  /** Starts a cut at the surface point closest to a world point (e.g. a raycast hit); returns its source id. */
  cut(world: Vector3 | Vec3, flow: FlowOptions = {}): number {
    this.updateWorldMatrix(true, false);
    const p = Array.isArray(world) ? new Vector3(...world) : world.clone();
    const local = this.worldToLocal(p);
    return this.addSource([local.x, local.y, local.z], flow);
  }

  /** Sets the world direction of gravity: new cuts and moving fronts follow it, drops fall along it. */
  setGravity(g: Vec3): void {
    this.gravity.set(g[0], g[1], g[2]);
    this.followGravity();
  }

  /**
   * Advances the blood by `dt` seconds (clamped to `maxStep`) and redraws the tiles that
   * changed. A failure stops the view and is sent as an "error" event, never thrown.
   */
  update(dt: number): void {
    if (this.failed) return;
    try {
      this.advance(Math.min(Math.max(0, Number.isFinite(dt) ? dt : 0), this.options.maxStep));
    } catch (e) {
      this.failed = true;
      const kind = isBloodstreamError(e) ? e.kind : "internal";
      this.emit("error", { message: errorMessage(e), kind, error: e });
    }
  }

  /** Removes all blood (and the cuts from the bleeding); a failed view runs again. */
  reset(): void {
    this.bleeding.clear();
    this.clearDrawing();
    this.failed = false;
  }

  /** Something still changes on screen: a front moves, a pool grows, a drop falls or tiles were redrawn. */
  get busy(): boolean {
    if (this.failed) return false;
    if (this.polygonizedLast > 0 || this.drops.count > 0) return true;
    return this.sources.some((s) => s.stop === null || (s.pools && s.poolGrew));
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

  /** Frees what the view made: meshes, geometries, its material, and (on a Mesh) the Bleeding and Surface. */
  dispose(): void {
    this.clearDrawing();
    this.tiles.dispose();
    this.wounds.dispose();
    this.drops.dispose();
    if (this.ownsMaterial) this.material.dispose();
    this.removeFromParent();
    if (this.owned) {
      this.bleeding.free();
      this.surface?.free();
    }
  }

  private advance(step: number): void {
    this.followGravity();
    if (this.options.stepBleeding && step > 0) this.bleeding.step(step);
    this.time += step;
    this.syncSources();
    this.layGrooves();
    const dynamic: FieldBall[] = [];
    for (const source of this.sources) {
      const moving = this.updateSource(source);
      if (moving) dynamic.push(moving);
    }
    this.forwardCoreEvents();
    this.drops.show(this.bleeding.fallingDrops());
    const todo = this.grid.plan(dynamic);
    for (const tile of todo) this.tiles.draw(tile);
    this.polygonizedLast = todo.length;
  }

  /** World gravity seen from the view (its world matrix may have changed since the last frame). */
  private followGravity(): void {
    this.updateWorldMatrix(true, false);
    const down = this.gravity.clone().transformDirection(this.inverseWorld.copy(this.matrixWorld).invert());
    if (down.lengthSq() === 0 || down.distanceToSquared(this.localDown) < 1e-18) return;
    this.localDown.copy(down);
    this.bleeding.setGravity([down.x, down.y, down.z]);
  }

  private emit<K extends BleedingEventType>(type: K, detail: BleedingEventDetails[K]): void {
    this.dispatchEvent({ type, detail } as never);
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
      this.sources.push(new BleedSource(id, d, this.time, this.options));
      this.emit("start", { source: id, position: d.position, normal: d.normal });
    }
  }

  /** Every source's new groove balls, taken from the core in one call. */
  private layGrooves(): void {
    const all = this.bleeding.takeAllNewBalls();
    let i = 0;
    while (i < all.length) {
      const id = all[i];
      let end = i;
      while (end < all.length && all[end] === id) end += SOURCE_BALL_STRIDE;
      const source = this.sources[id];
      if (source) this.addStatic(source.grooveBalls(all.subarray(i, end), SOURCE_BALL_STRIDE));
      i = end;
    }
  }

  /** Wounds cut, drops letting go and pools starting, as the core tells them. */
  private forwardCoreEvents(): void {
    for (const e of this.bleeding.takeEvents()) {
      // Only wounds get a mark: streams from spills and landed drops start without one.
      if (e.kind === "cut" && this.options.woundMarks) {
        this.wounds.mark(e.position, this.bleeding.droplet(e.stream).normal, this.localDown);
      }
      if (e.kind === "drip") this.emit("drip", { source: e.stream, position: e.position, drops: 1 });
      else if (e.kind === "pool") this.emit("pool", { source: e.stream, position: e.position });
    }
  }

  /** A stream's front and the pool the core fills where it stopped; returns its front droplet while it moves. */
  private updateSource(source: BleedSource): FieldBall | null {
    const d = this.bleeding.droplet(source.id);
    const radius = dropletRadius(d, this.options.dropletRadius);
    // A droplet come to rest becomes a static ball, so its tiles can freeze.
    if (d.stop !== null && source.stop === null) {
      this.addStatic([source.rest(d, radius)]);
      const { id } = source;
      this.emit("stop", {
        source: id,
        reason: d.stop,
        length: d.travelled,
        time: this.time - source.startTime,
        position: d.position,
      });
    }
    if (source.pools && this.time - source.polled >= POOL_POLL) {
      source.polled = this.time;
      const pool = this.bleeding.pool(source.id);
      if (pool) this.addStatic(source.poolBalls(pool, this.surface));
    }
    return d.stop === null ? movingDropletBall(d, radius, this.time, source.phase, this.options) : null;
  }

  private addStatic(balls: FieldBall[]): void {
    for (const ball of balls) this.grid.addBall(ball);
    this.ballCount += balls.length;
  }
}

function isMesh(on: unknown): on is Mesh {
  return (on as { isMesh?: boolean } | null)?.isMesh === true;
}

function bleedingTarget(bleeding: Bleeding, options: BleedingViewOptions): Target {
  const b = bleeding as Partial<Bleeding> | null;
  if (typeof b?.takeAllNewBalls !== "function" || typeof b?.addSource !== "function") {
    const what = b === null || typeof b !== "object" ? String(b) : ((b as { type?: string }).type ?? "another object");
    throw bloodstreamError("argument", `BleedingView draws on a THREE.Mesh or a Bleeding, got ${what}`);
  }
  return { bleeding, surface: options.surface ?? null, owned: false, scale: 1 };
}

/** A Surface of the mesh and a Bleeding on it; the surface is freed if the bleeding cannot be made. */
function meshTarget(mesh: Mesh, options: MeshBleedingOptions): Target {
  const { units, weldTolerance, maxTriangles } = options;
  const surface = surfaceFromMesh(mesh, { units, weldTolerance, maxTriangles });
  try {
    const bleeding = new Bleeding(surface, options.bleeding ?? {});
    // Surface meters per mesh-local unit: the world scale baked in, then the scene's unit.
    const metersPerLocalUnit = worldScale(mesh) * surface.info().metersPerUnit;
    return { bleeding, surface, owned: true, scale: 1 / metersPerLocalUnit };
  } catch (e) {
    surface.free();
    throw e;
  }
}
