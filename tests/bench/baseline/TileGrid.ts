// Baseline for the frame bench (issue 9): the tile strategy as it was before the sparse
// rewrite, kept verbatim (imports adjusted) so the bench can run both side by side.
// The paper's key to speed, kept: the groove is static. Space (organ space) is cut into a
// cubic grid of tiles; each tile is one marching-cubes block. A tile holds every ball that
// reaches any of its field samples, from any source, so two neighbouring tiles compute the
// same field where they meet and their surfaces join without a seam. A tile is
// polygonized while a front droplet (a "dynamic" ball) touches it or new balls land in
// it; once both have left it is polygonized one last time and then never again: frozen.
// Pure logic, no WebGL: the renderer (BleedingView) asks `plan()` which tiles to redo.
//
// Cell layout of one tile (per axis, `size` samples, local index 0 … size−1):
//   sample i sits at global cell index  first + i  =  t·stride − 1 + i,
//   MarchingCubes polygonizes the cubes between samples 1 and size−2 (samples 0 and
//   size−1 only feed its normals), so tile t covers global cells [t·stride, (t+1)·stride]
//   with stride = size − 3, and neighbouring tiles share exactly one plane of samples.

import { accumulateBall, reach, type FieldBall } from "./field.js";

export interface TileGridOptions {
  /** Edge of one field cell in meters (set it from the ball radius: radius / cells-per-radius). */
  cellSize: number;
  /** Field samples along a tile edge, the MarchingCubes resolution (default 24). */
  tileCells?: number;
}

export class Tile {
  readonly key: string;
  /** Tile index (tx, ty, tz). */
  readonly index: readonly [number, number, number];
  /** Global cell index of local sample (0, 0, 0). */
  readonly first: readonly [number, number, number];
  /** Every static ball (any source) that reaches a sample of this tile, in the order added. */
  readonly balls: FieldBall[] = [];
  /** Dynamic balls (front droplets) touching the tile this frame. */
  dynamic: FieldBall[] = [];
  /** Static balls were added since the last polygonization. */
  dirty = false;
  /** Dynamic balls were in the field at the last polygonization. */
  drewDynamic = false;
  /** How many times this tile was polygonized. */
  polygonizations = 0;
  /** The static part of the field, kept only while the tile is not frozen. */
  staticField: Float32Array | null = null;

  constructor(index: readonly [number, number, number], stride: number) {
    this.index = index;
    this.key = index.join(",");
    this.first = [index[0] * stride - 1, index[1] * stride - 1, index[2] * stride - 1];
  }

  get active(): boolean {
    return this.dynamic.length > 0;
  }

  /** Polygonized with exactly its static balls and nothing moving in it: it will not be redone. */
  get frozen(): boolean {
    return this.polygonizations > 0 && !this.dirty && !this.active && !this.drewDynamic;
  }
}

export interface TileGridStats {
  tiles: number;
  frozen: number;
  active: number;
  /** Polygonizations in the last `plan()`'s batch (as reported by `markPolygonized`). */
  lastFrame: number;
  total: number;
}

export class TileGrid {
  readonly cellSize: number;
  /** Samples per tile edge. */
  readonly size: number;
  /** Cells between the first polygonized sample of neighbouring tiles. */
  readonly stride: number;
  readonly tiles = new Map<string, Tile>();
  private readonly pending = new Set<Tile>();
  private active = new Set<Tile>();
  private lastFrame = 0;
  private total = 0;

  constructor(options: TileGridOptions) {
    const size = options.tileCells ?? 24;
    if (!(options.cellSize > 0)) throw new Error(`cellSize must be positive, got ${options.cellSize}`);
    if (!(Number.isInteger(size) && size >= 6)) throw new Error(`tileCells must be an integer ≥ 6, got ${size}`);
    this.cellSize = options.cellSize;
    this.size = size;
    this.stride = size - 3;
  }

  /** Edge of the region a tile draws, meters. */
  get tileSize(): number {
    return this.stride * this.cellSize;
  }

  /** World box of a tile's field samples (what a ball must reach to be included). */
  fieldBox(tile: Tile): { min: [number, number, number]; max: [number, number, number] } {
    const c = this.cellSize;
    const min = tile.first.map((f) => f * c) as [number, number, number];
    const max = tile.first.map((f) => (f + this.size - 1) * c) as [number, number, number];
    return { min, max };
  }

  /** World box a tile polygonizes (neighbours share its faces). */
  drawBox(tile: Tile): { min: [number, number, number]; max: [number, number, number] } {
    const c = this.cellSize;
    const min = tile.first.map((f) => (f + 1) * c) as [number, number, number];
    const max = tile.first.map((f) => (f + this.size - 2) * c) as [number, number, number];
    return { min, max };
  }

  /** The tiles whose field samples a ball reaches (created when `create`). */
  tilesFor(ball: FieldBall, create = true): Tile[] {
    const rb = reach(ball);
    const c = this.cellSize;
    const s = this.stride;
    const n = this.size;
    // `+ 0` turns -0 into 0, so tile indices print and compare plainly.
    const range = (p: number): [number, number] => [
      Math.ceil(((p - rb) / c - n + 2) / s) + 0,
      Math.floor(((p + rb) / c + 1) / s) + 0,
    ];
    const [x0, x1] = range(ball.x);
    const [y0, y1] = range(ball.y);
    const [z0, z1] = range(ball.z);
    const out: Tile[] = [];
    for (let tz = z0; tz <= z1; tz++) {
      for (let ty = y0; ty <= y1; ty++) {
        for (let tx = x0; tx <= x1; tx++) {
          const key = `${tx},${ty},${tz}`;
          let tile = this.tiles.get(key);
          if (!tile) {
            const candidate = new Tile([tx, ty, tz], s);
            if (!this.reaches(ball, candidate, rb)) continue;
            if (!create) continue;
            tile = candidate;
            this.tiles.set(key, tile);
          } else if (!this.reaches(ball, tile, rb)) continue;
          out.push(tile);
        }
      }
    }
    return out;
  }

  /** Sphere (centre, reach) against the tile's sample box. */
  private reaches(ball: FieldBall, tile: Tile, rb: number): boolean {
    const { min, max } = this.fieldBox(tile);
    const p = [ball.x, ball.y, ball.z];
    let d2 = 0;
    for (let k = 0; k < 3; k++) {
      const d = p[k] < min[k] ? min[k] - p[k] : p[k] > max[k] ? p[k] - max[k] : 0;
      d2 += d * d;
    }
    return d2 < rb * rb;
  }

  /** Adds a static (groove or pool) ball to every tile it reaches; those tiles must be redrawn. */
  addBall(ball: FieldBall): Tile[] {
    const tiles = this.tilesFor(ball, true);
    for (const tile of tiles) {
      tile.balls.push(ball);
      if (tile.staticField) accumulateBall(tile.staticField, this.size, tile.first, this.cellSize, ball);
      tile.dirty = true;
      this.pending.add(tile);
    }
    return tiles;
  }

  /**
   * Starts a frame: `dynamic` are this frame's moving balls (front droplets). Returns the
   * tiles to polygonize now: those touched by a dynamic ball, those with new static balls,
   * and those a dynamic ball has just left (one last, clean pass before they freeze).
   * Every other tile is left alone, so the cost of a frame does not grow with the groove.
   */
  plan(dynamic: readonly FieldBall[]): Tile[] {
    for (const tile of this.active) tile.dynamic = [];
    const active = new Set<Tile>();
    for (const ball of dynamic) {
      for (const tile of this.tilesFor(ball, true)) {
        tile.dynamic.push(ball);
        active.add(tile);
      }
    }
    const todo = new Set<Tile>([...active, ...this.pending]);
    for (const tile of this.active) if (tile.drewDynamic) todo.add(tile);
    this.active = active;
    this.lastFrame = 0;
    return [...todo];
  }

  /** The tile's full field now (static balls, then this frame's dynamic balls) into `out` (size³). */
  fillField(tile: Tile, out: Float32Array): void {
    if (!tile.staticField) {
      tile.staticField = new Float32Array(this.size ** 3);
      for (const ball of tile.balls) accumulateBall(tile.staticField, this.size, tile.first, this.cellSize, ball);
    }
    out.set(tile.staticField);
    for (const ball of tile.dynamic) accumulateBall(out, this.size, tile.first, this.cellSize, ball);
  }

  /** Records that `tile` was polygonized with the field `fillField` gave. Returns whether it is now frozen. */
  markPolygonized(tile: Tile): boolean {
    tile.polygonizations++;
    this.total++;
    this.lastFrame++;
    tile.dirty = false;
    tile.drewDynamic = tile.active;
    this.pending.delete(tile);
    if (tile.frozen) tile.staticField = null; // rebuilt from `balls` if a later source reaches it
    return tile.frozen;
  }

  stats(): TileGridStats {
    let frozen = 0;
    for (const tile of this.tiles.values()) if (tile.frozen) frozen++;
    return { tiles: this.tiles.size, frozen, active: this.active.size, lastFrame: this.lastFrame, total: this.total };
  }

  clear(): void {
    this.tiles.clear();
    this.pending.clear();
    this.active.clear();
    this.lastFrame = 0;
    this.total = 0;
  }
}
