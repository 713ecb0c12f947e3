// BleedingView: draws a `Bleeding` (any number of cuts on one surface) as metaballs
// (paper §1.3) through three.js MarchingCubes, tiled so that the groove is static.
//
//   const view = new BleedingView(bleeding, { surface });
//   organ.add(view);                 // the view lives in the organ's (model) space
//   view.addSource([x, y, z]);       // a cut, in model coordinates
//   each frame: view.setGravity(modelSpaceDown); view.update(dt);
//   view.dispose();                  // frees what the view made; the caller frees bleeding/surface
//
// Per frame the view steps the bleeding, takes the new groove balls of every source into a
// TileGrid, adds the front droplets as moving balls, and polygonizes only the tiles the
// grid names (near the fronts and growing pools). A tile left behind is polygonized one
// last time, its triangles are copied into a plain static mesh and its MarchingCubes
// block goes back to a small pool: the groove costs nothing per frame however long it is.

import {
  BufferAttribute,
  BufferGeometry,
  CircleGeometry,
  Group,
  Mesh,
  Object3D,
  SphereGeometry,
  Vector3,
  type Material,
} from "three";
import { MarchingCubes } from "three/examples/jsm/objects/MarchingCubes.js";
import type { Bleeding, DropletState } from "../core/stream.js";
import { BALL_STRIDE } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import type { StopReason, Vec3 } from "../core/types.js";
import {
  GROOVE_SUPPORT,
  ISOLATION,
  blobWeight,
  grooveWeight,
  offsetAlongNormal,
  sheetWeight,
  type FieldBall,
} from "./field.js";
import { DripTimer, PoolGrowth, tangentFrame } from "./pool.js";
import { TileGrid, type Tile } from "./TileGrid.js";
import { createBloodMaterial, createWoundMaterial } from "./materials.js";

export interface BleedingViewOptions {
  /** Lets pools hug the tissue (their balls are put on the closest surface point). */
  surface?: Surface | null;
  /** Groove ball radius r, meters: give the Bleeding's own `ballRadius` (core default 0.002). */
  ballRadius?: number;
  /** Nominal groove ball spacing, meters (the Bleeding's; default r/4). Weights use the actual spacing. */
  ballSpacing?: number;
  /** Marching-cubes resolution per world size: field cells per ball radius (default 3.5). */
  cellsPerRadius?: number;
  /** Field samples per tile edge (default 24: a tile draws 21 cells, 6 radii at 3.5 cells/r). */
  tileCells?: number;
  /** Ball centres sit this fraction of the groove's height above the surface along its normal (default 0.35). */
  normalOffset?: number;
  /** Groove height / width: < 1 squashes the tube along the normal into a flatter rivulet (default 0.7). */
  flatten?: number;
  /** Front droplet radius / r when the core does not give one (default 1.6). */
  dropletScale?: number;
  /** How much the droplet elongates at `referenceSpeed` (default 0.9: 1.9× as long). */
  elongation?: number;
  /** Speed (m/s) of full elongation (default 0.04, the core's c1). */
  referenceSpeed?: number;
  /** Wobble of the droplet's size and stretch, fraction (default 0.06). */
  wobble?: number;
  /** m³/s of blood still coming out of each cut once its front stopped (default 2e-8, 0.02 mL/s). */
  bleedRate?: number;
  /** Pools stop growing at this radius, meters (default 6·r). */
  poolMaxRadius?: number;
  /** Volume of one drop that drips off a mesh boundary, m³ (default: a sphere of radius 1.5·r). */
  dropVolume?: number;
  /** Drops fade out after falling this far, meters (default 0.08). */
  dropFall?: number;
  /** Draw a dark slit where each cut is (default true). */
  woundMarks?: boolean;
  /** Material of the blood (default: createBloodMaterial(); a given one is not disposed). */
  material?: Material;
  /** Step the bleeding in `update(dt)` (default true; false if you step it yourself). */
  stepBleeding?: boolean;
  /** Longest step per update, seconds (default 1/20): slow frames slow the blood, never jump it. */
  maxStep?: number;
}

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

interface SourceState {
  id: number;
  /** The previous groove ball's surface point, for the spacing weight. */
  last: Vec3 | null;
  stop: StopReason | null;
  pool: PoolGrowth | null;
  poolAt: Vec3;
  poolNormal: Vec3;
  drip: DripTimer | null;
  dripAt: Vec3;
  phase: number;
}

interface TileRender {
  cubes: MarchingCubes | null;
  frozen: Mesh | null;
}

interface Drop {
  mesh: Mesh;
  velocity: Vector3;
  fallen: number;
}

const POOLING: (StopReason | null)[] = ["minimum", "flat"];

export class BleedingView extends Object3D {
  readonly bleeding: Bleeding;
  readonly grid: TileGrid;
  readonly material: Material;
  surface: Surface | null;
  /** Blood rate after the front stopped (m³/s); applies to pools and drips at once. */
  bleedRate: number;
  readonly ballRadius: number;
  readonly ballSpacing: number;
  readonly normalOffset: number;

  private readonly options: Required<Omit<BleedingViewOptions, "surface" | "material" | "bleedRate">>;
  private readonly ownsMaterial: boolean;
  private readonly tilesGroup = new Group();
  private readonly marks = new Group();
  private readonly dropsGroup = new Group();
  private readonly renders = new Map<string, TileRender>();
  private readonly freeCubes: MarchingCubes[] = [];
  private readonly maxPolyCount: number;
  private readonly sources: SourceState[] = [];
  private readonly drops: Drop[] = [];
  private readonly woundGeometry = new CircleGeometry(1, 24);
  private readonly woundMaterial = createWoundMaterial();
  private readonly dropGeometry = new SphereGeometry(1, 14, 10);
  private gravity = new Vector3(0, -1, 0);
  private time = 0;
  private ballCount = 0;
  private polygonizedLast = 0;
  private overflowWarned = false;

  constructor(bleeding: Bleeding, options: BleedingViewOptions = {}) {
    super();
    this.name = "BleedingView";
    this.bleeding = bleeding;
    this.surface = options.surface ?? null;
    const r = options.ballRadius ?? 0.002;
    this.ballRadius = r;
    this.ballSpacing = options.ballSpacing ?? r / 4;
    this.bleedRate = options.bleedRate ?? 2e-8;
    this.options = {
      ballRadius: r,
      ballSpacing: this.ballSpacing,
      cellsPerRadius: options.cellsPerRadius ?? 3.5,
      tileCells: options.tileCells ?? 24,
      normalOffset: options.normalOffset ?? 0.35,
      flatten: Math.min(1, Math.max(0.2, options.flatten ?? 0.7)),
      dropletScale: options.dropletScale ?? 1.6,
      elongation: options.elongation ?? 0.9,
      referenceSpeed: options.referenceSpeed ?? 0.04,
      wobble: options.wobble ?? 0.06,
      poolMaxRadius: options.poolMaxRadius ?? 6 * r,
      dropVolume: options.dropVolume ?? (4 / 3) * Math.PI * (1.5 * r) ** 3,
      dropFall: options.dropFall ?? 0.08,
      woundMarks: options.woundMarks ?? true,
      stepBleeding: options.stepBleeding ?? true,
      maxStep: options.maxStep ?? 1 / 20,
    };
    this.normalOffset = this.options.normalOffset;
    this.grid = new TileGrid({ cellSize: r / this.options.cellsPerRadius, tileCells: this.options.tileCells });
    // Enough triangles for a tile crossed by a few grooves and a pool sheet (top and bottom).
    this.maxPolyCount = 12 * this.grid.size * this.grid.size;
    this.ownsMaterial = !options.material;
    this.material = options.material ?? createBloodMaterial();
    this.tilesGroup.name = "tiles";
    this.marks.name = "wounds";
    this.dropsGroup.name = "drops";
    this.add(this.tilesGroup, this.marks, this.dropsGroup);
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
      this.takeBalls(source);
      const droplet = this.bleeding.droplet(source.id);
      if (droplet.stop === null) dynamic.push(this.dropletBall(source, droplet));
      else if (source.stop === null) this.onStop(source, droplet);
      if (source.pool && !source.pool.done) this.growPool(source, step);
      if (source.drip) this.spawnDrops(source, step);
    }
    this.updateDrops(step);
    const todo = this.grid.plan(dynamic);
    for (const tile of todo) this.polygonize(tile);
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
      drops: this.drops.length,
    };
  }

  dispose(): void {
    this.clearDrawing();
    for (const cubes of this.freeCubes) cubes.geometry.dispose();
    this.freeCubes.length = 0;
    this.woundGeometry.dispose();
    this.woundMaterial.dispose();
    this.dropGeometry.dispose();
    if (this.ownsMaterial) this.material.dispose();
    this.removeFromParent();
  }

  private clearDrawing(): void {
    for (const render of this.renders.values()) this.releaseRender(render);
    this.renders.clear();
    this.grid.clear();
    for (const mark of [...this.marks.children]) mark.removeFromParent();
    for (const drop of this.drops) drop.mesh.removeFromParent();
    this.drops.length = 0;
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
      this.sources.push({
        id,
        last: null,
        stop: null,
        pool: null,
        poolAt: d.position,
        poolNormal: d.normal,
        drip: null,
        dripAt: d.position,
        phase: id * 2.39996,
      });
      if (this.options.woundMarks) this.addWound(d.position, d.normal);
    }
  }

  private addWound(at: Vec3, normal: Vec3): void {
    const n = new Vector3(...normal).normalize();
    // A slit across the slope: along n × down, so the blood runs out of its lower lip.
    const along = new Vector3().crossVectors(n, this.gravity);
    if (along.lengthSq() < 1e-8) along.set(1, 0, 0).cross(n);
    along.normalize();
    const across = new Vector3().crossVectors(n, along);
    const r = this.ballRadius;
    const mark = new Mesh(this.woundGeometry, this.woundMaterial);
    mark.name = "wound";
    mark.matrixAutoUpdate = false;
    mark.matrix.makeBasis(along.multiplyScalar(1.7 * r), across.multiplyScalar(0.55 * r), n.clone().multiplyScalar(1));
    mark.matrix.setPosition(new Vector3(...at).addScaledVector(n, 0.05 * r));
    mark.renderOrder = 1;
    this.marks.add(mark);
  }

  private takeBalls(source: SourceState): void {
    const balls = this.bleeding.takeNewBalls(source.id);
    const r = this.ballRadius;
    const nominal = this.ballSpacing;
    for (let i = 0; i + BALL_STRIDE <= balls.length; i += BALL_STRIDE) {
      const p: Vec3 = [balls[i], balls[i + 1], balls[i + 2]];
      const n: Vec3 = [balls[i + 3], balls[i + 4], balls[i + 5]];
      const spacing = source.last
        ? Math.min(Math.hypot(p[0] - source.last[0], p[1] - source.last[1], p[2] - source.last[2]), 2 * nominal)
        : nominal;
      source.last = p;
      if (spacing <= 0) continue;
      // Squashed along the normal (stretch < 1): the groove is r wide either side, flatten·r high.
      const flatten = this.options.flatten;
      const c = offsetAlongNormal(p, n, this.normalOffset * flatten * r);
      this.grid.addBall({
        x: c[0],
        y: c[1],
        z: c[2],
        radius: GROOVE_SUPPORT * r,
        weight: grooveWeight(spacing, r),
        axis: normalized(n),
        stretch: flatten,
      });
      this.ballCount++;
    }
  }

  /** The front droplet: a larger ball, stretched along its motion with speed, wobbling a little. */
  private dropletBall(source: SourceState, d: DropletState): FieldBall {
    const o = this.options;
    const t = this.time;
    const wobble = o.wobble;
    const speedRatio = Math.min(1, d.speed / o.referenceSpeed);
    let stretch = 1 + o.elongation * speedRatio;
    stretch *= 1 + wobble * speedRatio * Math.sin(2 * Math.PI * 2.9 * t + 1.7 * source.phase);
    stretch = Math.max(1, stretch);
    const size = 1 + wobble * Math.sin(2 * Math.PI * 4.3 * t + source.phase);
    // Keep the volume: the longer it gets, the thinner.
    const iso = (this.dropletRadius(d) * size) / Math.sqrt(stretch);
    const support = 1.6 * iso;
    const v = d.velocity;
    const speed = Math.hypot(v[0], v[1], v[2]);
    const axis: Vec3 = speed > 1e-9 ? [v[0] / speed, v[1] / speed, v[2] / speed] : [1, 0, 0];
    // The centre trails the front a little, so the bulge leads with a rounded nose.
    const c = offsetAlongNormal(d.position, d.normal, this.normalOffset * iso);
    const back = 0.45 * (stretch - 1) * iso;
    return {
      x: c[0] - axis[0] * back,
      y: c[1] - axis[1] * back,
      z: c[2] - axis[2] * back,
      radius: support,
      weight: blobWeight(iso, support),
      axis,
      stretch,
    };
  }

  /** The core's front droplet radius when it gives one, else dropletScale · r. */
  private dropletRadius(d: DropletState): number {
    return Number.isFinite(d.radius) && d.radius > 0 ? d.radius : this.options.dropletScale * this.ballRadius;
  }

  private onStop(source: SourceState, d: DropletState): void {
    source.stop = d.stop;
    // The droplet comes to rest: it becomes a static ball, so its tiles can freeze.
    const iso = this.dropletRadius(d);
    const support = 1.6 * iso;
    const c = offsetAlongNormal(d.position, d.normal, this.normalOffset * iso);
    this.grid.addBall({ x: c[0], y: c[1], z: c[2], radius: support, weight: blobWeight(iso, support) });
    this.ballCount++;
    if (POOLING.includes(d.stop)) {
      const r = this.ballRadius;
      source.pool = new PoolGrowth({
        bleedRate: this.bleedRate,
        thickness: 1.2 * r,
        maxRadius: this.options.poolMaxRadius,
        spacing: 0.6 * r,
      });
      source.poolAt = d.position;
      source.poolNormal = d.normal;
    } else if (d.stop === "boundary") {
      source.drip = new DripTimer(this.bleedRate, this.options.dropVolume);
      source.dripAt = c;
    }
  }

  private growPool(source: SourceState, dt: number): void {
    const pool = source.pool!;
    pool.bleedRate = this.bleedRate;
    const offsets = pool.advance(dt);
    if (offsets.length === 0) return;
    const r = this.ballRadius;
    const support = GROOVE_SUPPORT * r;
    const half = 0.55 * r;
    const weight = sheetWeight(pool.spacing, support, half);
    const [t1, t2] = tangentFrame(normalized(source.poolNormal));
    const o = source.poolAt;
    for (const [u, v] of offsets) {
      let p: Vec3 = [o[0] + u * t1[0] + v * t2[0], o[1] + u * t1[1] + v * t2[1], o[2] + u * t1[2] + v * t2[2]];
      let n = source.poolNormal;
      if (this.surface) {
        const hit = this.surface.closestPoint(p);
        p = hit.position;
        n = hit.normal;
      }
      const c = offsetAlongNormal(p, n, 0.15 * r);
      this.grid.addBall({ x: c[0], y: c[1], z: c[2], radius: support, weight });
      this.ballCount++;
    }
  }

  private spawnDrops(source: SourceState, dt: number): void {
    const drip = source.drip!;
    drip.bleedRate = this.bleedRate;
    const count = drip.advance(dt);
    for (let i = 0; i < count && this.drops.length < 64; i++) {
      const mesh = new Mesh(this.dropGeometry, this.material);
      mesh.name = "drop";
      mesh.position.set(...source.dripAt);
      mesh.scale.setScalar(1.2 * this.ballRadius);
      this.dropsGroup.add(mesh);
      this.drops.push({ mesh, velocity: new Vector3(), fallen: 0 });
    }
  }

  private updateDrops(dt: number): void {
    const g = 9.81;
    const r = 1.2 * this.ballRadius;
    const fall = this.options.dropFall;
    const up = new Vector3(0, 1, 0);
    for (let i = this.drops.length - 1; i >= 0; i--) {
      const drop = this.drops[i];
      drop.velocity.addScaledVector(this.gravity, g * dt);
      const move = drop.velocity.length() * dt;
      drop.mesh.position.addScaledVector(drop.velocity, dt);
      drop.fallen += move;
      // Stretched along its fall, shrinking away once it has fallen `fall` (below the organ).
      const fade = Math.max(0, 1 - Math.max(0, drop.fallen - fall) / (0.5 * fall));
      const stretch = 1 + Math.min(1.2, drop.velocity.length() * 0.6);
      if (drop.velocity.lengthSq() > 0) drop.mesh.quaternion.setFromUnitVectors(up, drop.velocity.clone().normalize());
      drop.mesh.scale.set(r * fade, r * fade * stretch, r * fade);
      if (fade <= 0) {
        drop.mesh.removeFromParent();
        this.drops.splice(i, 1);
      }
    }
  }

  private polygonize(tile: Tile): void {
    let render = this.renders.get(tile.key);
    if (!render) {
      render = { cubes: null, frozen: null };
      this.renders.set(tile.key, render);
    }
    if (render.frozen) {
      // A later cut reached a frozen tile: it opens again until that front has passed.
      render.frozen.geometry.dispose();
      render.frozen.removeFromParent();
      render.frozen = null;
    }
    if (!render.cubes) {
      render.cubes = this.acquireCubes();
      this.place(render.cubes, tile);
      this.tilesGroup.add(render.cubes);
    }
    const cubes = render.cubes;
    this.grid.fillField(tile, cubes.field);
    cubes.normal_cache.fill(0);
    cubes.update();
    if (cubes.count / 3 > this.maxPolyCount && !this.overflowWarned) {
      this.overflowWarned = true;
      console.warn(`BleedingView: tile ${tile.key} needs more than ${this.maxPolyCount} triangles; some are dropped`);
    }
    if (this.grid.markPolygonized(tile)) {
      // Frozen: keep its triangles in a plain static mesh, give the block back.
      render.frozen = this.freeze(cubes);
      if (render.frozen) this.tilesGroup.add(render.frozen);
      cubes.removeFromParent();
      this.freeCubes.push(cubes);
      render.cubes = null;
    }
  }

  private acquireCubes(): MarchingCubes {
    const cubes =
      this.freeCubes.pop() ?? new MarchingCubes(this.grid.size, this.material, false, false, this.maxPolyCount);
    cubes.isolation = ISOLATION;
    cubes.name = "tile";
    // The block spans local [-1, 1]³; the default bounding sphere (radius 1) would cull its corners.
    cubes.geometry.boundingSphere!.radius = Math.sqrt(3);
    return cubes;
  }

  /** Local sample i of the block lies at global cell first + i: centre and half-size in cells. */
  private place(object: Object3D, tile: Tile): void {
    const c = this.grid.cellSize;
    const half = this.grid.size / 2;
    object.position.set((tile.first[0] + half) * c, (tile.first[1] + half) * c, (tile.first[2] + half) * c);
    object.scale.setScalar(half * c);
  }

  private freeze(cubes: MarchingCubes): Mesh | null {
    const vertices = Math.min(cubes.count, this.maxPolyCount * 3);
    if (vertices === 0) return null;
    const geometry = new BufferGeometry();
    geometry.setAttribute("position", new BufferAttribute(cubes.positionArray.slice(0, vertices * 3), 3));
    geometry.setAttribute("normal", new BufferAttribute(cubes.normalArray.slice(0, vertices * 3), 3));
    geometry.computeBoundingSphere();
    const mesh = new Mesh(geometry, this.material);
    mesh.name = "frozen tile";
    mesh.position.copy(cubes.position);
    mesh.scale.copy(cubes.scale);
    mesh.matrixAutoUpdate = false;
    mesh.updateMatrix();
    return mesh;
  }

  private releaseRender(render: TileRender): void {
    if (render.frozen) {
      render.frozen.geometry.dispose();
      render.frozen.removeFromParent();
    }
    if (render.cubes) {
      render.cubes.removeFromParent();
      this.freeCubes.push(render.cubes);
    }
  }
}

function normalized(v: Vec3): Vec3 {
  const l = Math.hypot(v[0], v[1], v[2]) || 1;
  return [v[0] / l, v[1] / l, v[2] / l];
}
