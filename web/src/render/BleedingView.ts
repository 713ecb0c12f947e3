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
// Per frame the view steps the bleeding and queues every source's new static balls (groove,
// resting droplet, pool); within a time budget it takes them into a TileGrid and has
// TileMeshes polygonize the tiles they changed, once per stretch of groove: while a front
// moves, its newest balls stay "undrawn" and its FrontBlock (a small box around the
// droplet) draws them with the droplet every frame, so the tiles behind are redone only
// when the block hands a stretch over, and then freeze. Wound marks and falling drops are
// drawn beside. It tells what happens as events (start, stop, pool, drip, error: see
// events.ts). `removeBalls` takes blood out (suction) and redoes only the tiles it was in.

import { Group, Matrix4, Object3D, Vector3, type Material, type Mesh, type Ray } from "three";
import { bloodstreamError, errorMessage, isBloodstreamError } from "../core/errors.js";
import { Bleeding, SOURCE_BALL_STRIDE, type FlowOptions } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import { dropletRadius, movingDropletBall } from "./balls.js";
import { BleedSource } from "./BleedSource.js";
import { Drops } from "./Drops.js";
import type { BleedingEventDetails, BleedingEventType, BleedingViewEventMap } from "./events.js";
import { reach, type FieldBall } from "./field.js";
import { FrontBlock } from "./FrontBlock.js";
import { createBloodMaterial } from "./materials.js";
import { surfaceFromMesh, worldScale } from "./meshSurface.js";
import { pickSurface, type Picked } from "./pick.js";
import type { StainSink } from "./stain.js";
import { TileGrid, type Tile } from "./TileGrid.js";
import { BYTES_PER_VERTEX, TileMeshes } from "./TileMeshes.js";
import {
  resolveViewOptions,
  type BleedingViewOptions,
  type MeshBleedingOptions,
  type ResolvedViewOptions,
} from "./viewOptions.js";
import { WoundMarks } from "./WoundMarks.js";

export type { BleedingViewOptions, MeshBleedingOptions } from "./viewOptions.js";

export interface BleedingViewStats {
  sources: number;
  moving: number;
  pools: number;
  tiles: number;
  frozenTiles: number;
  /** Front blocks drawn in the last update (one per moving front, and per front whose last stretch the tiles have not drawn yet). */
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

/** A static ball waiting to go into the tiles, and the source that laid it (null: none to draw it meanwhile). */
interface Incoming {
  ball: FieldBall;
  source: number;
}

/**
 * A source's static blood in the order it came: groove records as the core gave them
 * (SOURCE_BALL_STRIDE floats each, made into balls as the budget allows), or balls made
 * already (a resting droplet, a pool's sheet) that wait behind them.
 */
interface RawGroove {
  source: BleedSource;
  records: Float32Array;
  /** The first record not made into a ball yet (float index). */
  next: number;
  balls?: FieldBall[];
}

/** Groove records made into balls at a time (between looks at the clock). */
const GROOVE_RUN = 64;

/** Estimated bytes of one FieldBall object (the floats, the axis, the origin) plus its place in a tile's list. */
const BYTES_PER_BALL_OBJECT = 160;

/** What the view bleeds on, and what of it the view made (and so frees). */
interface Target {
  bleeding: Bleeding;
  surface: Surface | null;
  owned: boolean;
  /** Mesh-local units per surface meter (mesh targets): the view's scale in the mesh. */
  scale: number;
}

export class BleedingView extends Object3D<BleedingViewEventMap> {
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
  /** Told of every static ball laid and every drop that lands, for stains that outlast the blood (stain.ts). */
  stainSink: StainSink | null = null;

  private readonly options: ResolvedViewOptions;
  private readonly owned: boolean;
  private readonly ownsMaterial: boolean;
  private readonly tiles: TileMeshes;
  private readonly fronts = new Group();
  /** Front blocks by source id. */
  private readonly blocks = new Map<number, FrontBlock>();
  private incoming: Incoming[] = [];
  private incomingHead = 0;
  /** The core's new groove records, oldest first, not yet made into balls (a flood of them, catching up, waits for the budget). */
  private rawGrooves: RawGroove[] = [];
  /** Tiles blood was taken out of: redone first, whatever a front holds. */
  private readonly urgent = new Set<Tile>();
  /** A front hands its undrawn balls to the tiles once it holds this many (half a tile's length of groove: each tile is redone about twice as a front crosses it). */
  private readonly handOver: number;
  /** The farthest any static ball reaches (where to look for a ball to remove). */
  private maxReach = 0;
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
    this.grid = new TileGrid({ cellSize: o.cellSize, tileCells: o.tileCells });
    this.handOver = Math.max(4, Math.ceil((0.5 * this.grid.tileSize) / o.ballSpacing));
    this.ownsMaterial = !options.material;
    this.material = options.material ?? createBloodMaterial();
    this.tiles = new TileMeshes(this.grid, this.material);
    this.wounds = new WoundMarks(o.ballRadius);
    this.drops = new Drops(this.material);
    this.fronts.name = "fronts";
    this.add(this.tiles, this.fronts, this.wounds, this.drops);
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

  /**
   * The first point of the surface a world ray meets (e.g. `raycaster.ray` from a click),
   * through the surface's BVH: on a large mesh far quicker than `Raycaster.intersectObject`.
   * Null for a miss, or on a Bleeding given without its surface.
   */
  pick(ray: Ray): Picked | null {
    return this.surface ? pickSurface(this.surface, this, ray) : null;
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
    if (this.polygonizedLast > 0 || this.drops.count > 0 || this.blocks.size > 0) return true;
    if (this.incomingHead < this.incoming.length || this.rawGrooves.length > 0 || this.grid.pending.size > 0)
      return true;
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
      activeTiles: this.blocks.size,
      polygonized: this.polygonizedLast,
      polygonizations: grid.total,
      balls: this.ballCount,
      drops: this.drops.count,
    };
  }

  /**
   * Takes blood out of the drawing: `flat` holds balls in SOURCE_BALL_STRIDE layout (as
   * `takeAllNewBalls` gave them, e.g. the core's `takeRemovedBalls`), matched by their
   * exact x, y, z. Only the tiles that held one are polygonized again. Returns how many
   * balls were taken out.
   */
  removeBalls(flat: Float32Array): number {
    const keys = new Set<string>();
    for (let i = 0; i + SOURCE_BALL_STRIDE <= flat.length; i += SOURCE_BALL_STRIDE) {
      keys.add(originKey(flat[i + 1], flat[i + 2], flat[i + 3]));
    }
    if (keys.size === 0) return 0;
    this.makeGrooveBalls(Infinity); // removal is rare: every record a ball first, so it can be found
    const removed = new Set<FieldBall>();
    const named = (b: FieldBall) => {
      const hit = b.origin !== undefined && keys.has(originKey(b.origin[0], b.origin[1], b.origin[2]));
      if (hit) removed.add(b);
      return hit;
    };
    const left = this.incoming.slice(this.incomingHead).filter((item) => !named(item.ball));
    this.incoming = left;
    this.incomingHead = 0;
    const queuedOut = removed.size;
    const candidates = new Set<Tile>();
    for (let i = 0; i + SOURCE_BALL_STRIDE <= flat.length; i += SOURCE_BALL_STRIDE) {
      this.tilesNear(flat[i + 1], flat[i + 2], flat[i + 3], candidates);
    }
    for (const tile of this.grid.removeBalls(candidates, named)) this.urgent.add(tile);
    for (const block of this.blocks.values()) block.undrawn = block.undrawn.filter((u) => !removed.has(u.ball));
    this.ballCount -= removed.size - queuedOut;
    return removed.size;
  }

  /** Bytes the drawing holds: vertex data of tiles and fronts, warm fields, and the balls. */
  memory(): { vertexBytes: number; fieldBytes: number; ballBytes: number } {
    let frontVertices = 0;
    let frontIndices = 0;
    for (const block of this.blocks.values()) {
      frontVertices += block.vertices;
      frontIndices += block.mesh.geometry.drawRange.count;
    }
    const n = this.grid.size ** 3;
    let refs = 0;
    for (const tile of this.grid.tiles.values()) refs += tile.balls.length;
    return {
      vertexBytes: this.tiles.bytes + frontVertices * BYTES_PER_VERTEX + frontIndices * 4,
      fieldBytes: this.grid.warm.size * n * 12,
      ballBytes: this.ballCount * BYTES_PER_BALL_OBJECT + refs * 8,
    };
  }

  /** Work left for later updates (the frame budget ran out): static balls not yet in the tiles, tiles not yet polygonized. */
  backlog(): { queued: number; pendingTiles: number } {
    let raw = 0;
    for (const g of this.rawGrooves) raw += (g.records.length - g.next) / SOURCE_BALL_STRIDE;
    return { queued: this.incoming.length - this.incomingHead + raw, pendingTiles: this.grid.pending.size };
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
    this.removeBalls(this.bleeding.takeRemovedBalls()); // what tools took (suction, gauze, a removed cut)
    const droplets: FieldBall[] = [];
    for (const source of this.sources) {
      const moving = this.updateSource(source);
      if (moving) droplets.push(moving);
    }
    this.forwardCoreEvents();
    this.drops.show(this.bleeding.fallingDrops());
    this.grid.startFrame();
    const start = performance.now();
    this.takeIncoming(start + this.options.frameBudget / 2);
    this.drawTiles(start + this.options.frameBudget);
    for (const [id, block] of this.blocks) {
      block.draw(this.grid, droplets);
      if (block.idle) {
        block.dispose();
        this.blocks.delete(id);
      }
    }
    this.grid.coolIdle();
  }

  /** Takes queued static balls into the tiles, oldest first, until `deadline` (ms); a front's own go to its block as undrawn. */
  private takeIncoming(deadline: number): void {
    let made = false;
    for (;;) {
      const queue = this.incoming;
      let i = this.incomingHead;
      while (i < queue.length) {
        if ((i - this.incomingHead) % 16 === 15 && performance.now() > deadline) break;
        const { ball, source } = queue[i++];
        const tiles = this.grid.addBall(ball);
        this.maxReach = Math.max(this.maxReach, reach(ball));
        this.blocks.get(source)?.undrawn.push({ ball, tiles });
        this.ballCount++;
      }
      const done = i === queue.length;
      if (done) {
        this.incoming = [];
        this.incomingHead = 0;
      } else this.incomingHead = i;
      // The queue is empty: the next run of the core's records while the budget lasts (one
      // run an update whatever the budget, so a starved one still makes progress).
      if (!done || this.rawGrooves.length === 0 || (made && performance.now() > deadline)) return;
      this.makeGrooveBalls(GROOVE_RUN);
      made = true;
    }
  }

  /** Makes up to `count` of the oldest waiting groove records into balls (queued as static). */
  private makeGrooveBalls(count: number): void {
    let left = count;
    while (left > 0 && this.rawGrooves.length > 0) {
      const raw = this.rawGrooves[0];
      if (raw.balls) {
        this.rawGrooves.shift();
        this.addStatic(raw.source.id, raw.balls);
        left -= raw.balls.length;
        continue;
      }
      const end = Math.min(raw.records.length, raw.next + Math.min(left, 1 << 30) * SOURCE_BALL_STRIDE);
      const run = raw.records.subarray(raw.next, end);
      left -= run.length / SOURCE_BALL_STRIDE;
      raw.next = end;
      if (raw.next >= raw.records.length) this.rawGrooves.shift();
      this.addStatic(raw.source.id, raw.source.grooveBalls(run, SOURCE_BALL_STRIDE));
    }
  }

  /**
   * Polygonizes pending tiles until `deadline` (ms), tiles blood left first: all but those
   * holding a moving front's undrawn balls, until that front hands them over. At least one
   * tile per update, so a starved budget still makes progress.
   */
  private drawTiles(deadline: number): void {
    const held = new Set<Tile>();
    for (const block of this.blocks.values()) {
      if (block.droplet && block.undrawn.length < this.handOver) block.heldTiles(held);
    }
    let drawn = 0;
    const draw = (tile: Tile) => {
      if (drawn > 0 && performance.now() > deadline) return false;
      this.tiles.draw(tile);
      drawn++;
      return true;
    };
    for (const tile of this.urgent) {
      if (tile.dirty && !draw(tile)) break;
      this.urgent.delete(tile);
    }
    for (const tile of this.grid.pending) if (!held.has(tile) && !draw(tile)) break;
    for (const block of this.blocks.values()) block.settle();
    this.polygonizedLast = drawn;
  }

  /** The tiles whose samples lie within the farthest ball reach of a point. */
  private tilesNear(x: number, y: number, z: number, into: Set<Tile>): void {
    const g = this.grid;
    const c = g.cellSize;
    const r = this.maxReach;
    const lo = (p: number) => g.tileIndexOf(Math.floor((p - r) / c) - 1) - 1;
    const hi = (p: number) => g.tileIndexOf(Math.ceil((p + r) / c) + 1) + 1;
    for (let tz = lo(z); tz <= hi(z); tz++) {
      for (let ty = lo(y); ty <= hi(y); ty++) {
        for (let tx = lo(x); tx <= hi(x); tx++) {
          const tile = g.tileAt(tx, ty, tz);
          if (tile) into.add(tile);
        }
      }
    }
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
    for (const block of this.blocks.values()) block.dispose();
    this.blocks.clear();
    this.incoming = [];
    this.incomingHead = 0;
    this.rawGrooves = [];
    this.urgent.clear();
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

  /** Every source's new groove records, taken from the core in one call; made into balls within the budget (`takeIncoming`). */
  private layGrooves(): void {
    const all = this.bleeding.takeAllNewBalls();
    let i = 0;
    while (i < all.length) {
      const id = all[i];
      let end = i;
      while (end < all.length && all[end] === id) end += SOURCE_BALL_STRIDE;
      const source = this.sources[id];
      if (source) this.rawGrooves.push({ source, records: all.subarray(i, end), next: 0 });
      i = end;
    }
  }

  /** Wounds cut, drops letting go and pools starting, as the core tells them. */
  private forwardCoreEvents(): void {
    for (const e of this.bleeding.takeEvents()) {
      if (e.kind === "land" || e.kind === "floor") this.stainSink?.stainSplash(e);
      // Only wounds get a mark: streams from spills and landed drops start without one.
      if (e.kind === "cut" && this.options.woundMarks) {
        this.wounds.mark(e.position, this.bleeding.droplet(e.stream).normal, this.localDown, e.source);
      }
      if (e.kind === "remove") this.wounds.unmark(e.source);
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
      this.addAfterGrooves(source, [source.rest(d, radius, this.bloodTime)]);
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
      if (pool) this.addAfterGrooves(source, source.poolBalls(pool, this.surface, this.bloodTime));
    }
    const block = this.blocks.get(source.id);
    if (d.stop !== null) {
      if (block) block.droplet = null;
      return null;
    }
    const ball = movingDropletBall(d, radius, this.time, source.phase, this.options);
    ball.born = this.bloodTime;
    ball.depth = radius * (1 + this.options.normalOffset) * 1e3;
    this.frontBlock(source.id).droplet = ball;
    return ball;
  }

  /** The bleeding's clock (what the core's ball birth times count in). */
  private get bloodTime(): number {
    const t = this.bleeding.time;
    return Number.isFinite(t) ? t : this.time;
  }

  private frontBlock(id: number): FrontBlock {
    let block = this.blocks.get(id);
    if (!block) {
      const near = 2 * this.handOver * this.ballSpacing + 4 * this.options.dropletRadius;
      block = new FrontBlock(this.material, 2 * this.handOver, near);
      this.blocks.set(id, block);
      this.fronts.add(block.mesh);
    }
    return block;
  }

  /** Queues static balls behind the groove records still waiting (else at once): the tiles take them in the order they came. */
  private addAfterGrooves(source: BleedSource, balls: FieldBall[]): void {
    if (this.rawGrooves.length === 0) this.addStatic(source.id, balls);
    else this.rawGrooves.push({ source, records: new Float32Array(0), next: 0, balls });
  }

  private addStatic(source: number, balls: FieldBall[]): void {
    for (const ball of balls) this.incoming.push({ ball, source });
    this.stainSink?.stainBalls(balls);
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

/** How removal names a ball: its core record's x, y, z, exactly. */
function originKey(x: number, y: number, z: number): string {
  return `${x},${y},${z}`;
}
