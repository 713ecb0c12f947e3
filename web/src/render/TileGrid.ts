// The paper's key to speed, kept: the groove is static. Space (organ space) is cut into a
// cubic grid of tiles; each tile is one marching-cubes block. A tile holds every static
// ball (groove, pool, resting droplet) that reaches any of its field samples, from any
// source, so two neighbouring tiles compute the same field where they meet and their
// surfaces join without a seam. A tile is polygonized when balls were added to it or taken
// out of it (`pending`), and never again once done: frozen. Moving front droplets are not
// in the tiles: each front has its own small block (FrontBlock) drawn over them.
// A tile keeps its field (`block`) only while it is needed ("warm"): polygonizing, or read
// by a front's block; a frozen tile keeps only its ball list and its mesh.
// Pure logic, no WebGL: the renderer (BleedingView) decides when each pending tile is drawn.
//
// Cell layout of one tile (per axis, `size` samples, local index 0 … size−1):
//   sample i sits at global cell index  first + i  =  t·stride − 1 + i,
//   cubes between samples 1 and size−2 are polygonized (samples 0 and size−1 only feed
//   the normals), so tile t covers global cells [t·stride, (t+1)·stride]
//   with stride = size − 3, and neighbouring tiles share exactly one plane of samples.

import { accumulateBall, fieldBlock, reach, trackExtent, type FieldBall, type FieldBlock } from "./field.js";

/** Cooled tiles' fields kept for reuse (at 24³ samples, 166 kB each). */
const MAX_SPARE_FIELDS = 32;

export interface TileGridOptions {
  /** Edge of one field cell in meters (set it from the ball radius: radius / cells-per-radius). */
  cellSize: number;
  /** Field samples along a tile edge (default 24). */
  tileCells?: number;
}

type Vec3i = readonly [number, number, number];

export class Tile {
  readonly key: string;
  /** Tile index (tx, ty, tz). */
  readonly index: Vec3i;
  /** Global cell index of local sample (0, 0, 0). */
  readonly first: [number, number, number];
  /** Every static ball (any source) that reaches a sample of this tile, in the order added. */
  balls: FieldBall[] = [];
  /** Balls were added or removed since the last polygonization. */
  dirty = false;
  /** How many times this tile was polygonized. */
  polygonizations = 0;
  /** Its field while warm (null: rebuilt from `balls` when next needed). */
  block: FieldBlock | null = null;
  /** The grid's frame when the tile was last polygonized or read by a front's block. */
  used = -1;

  constructor(index: Vec3i, stride: number) {
    this.index = index;
    this.key = index.join(",");
    this.first = [index[0] * stride - 1, index[1] * stride - 1, index[2] * stride - 1];
  }

  /** Polygonized with exactly its balls: it will not be redone unless balls come or go. */
  get frozen(): boolean {
    return this.polygonizations > 0 && !this.dirty;
  }
}

export interface TileGridStats {
  tiles: number;
  frozen: number;
  /** Tiles holding their field. */
  warm: number;
  /** Tiles waiting to be polygonized. */
  pending: number;
  /** Polygonizations since the last `startFrame()`. */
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
  /** Tiles with balls added or removed since they were polygonized. */
  readonly pending = new Set<Tile>();
  /** Tiles holding their field. */
  readonly warm = new Set<Tile>();
  /** Fields of cooled tiles, kept for the next tile made warm (allocating them costs more than zeroing). */
  private readonly spare: FieldBlock[] = [];
  /** Counts `startFrame()` calls (what `Tile.used` refers to). */
  frame = 0;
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

  /** The tile whose samples 0 … stride−1 hold global sample `g` along each axis (every sample has exactly one). */
  tileIndexOf(g: number): number {
    return Math.floor((g + 1) / this.stride);
  }

  tileAt(tx: number, ty: number, tz: number): Tile | undefined {
    return this.tiles.get(`${tx},${ty},${tz}`);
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

  /** Adds a static (groove, pool or resting) ball to every tile it reaches; those tiles are pending. */
  addBall(ball: FieldBall): Tile[] {
    const tiles = this.tilesFor(ball, true);
    for (const tile of tiles) {
      tile.balls.push(ball);
      if (tile.block) accumulateBall(tile.block, this.cellSize, ball);
      tile.dirty = true;
      this.pending.add(tile);
    }
    return tiles;
  }

  /**
   * Takes the balls `remove` names out of `candidates`; returns the tiles that held one
   * (now pending, their field rebuilt from the balls left: subtracting would drift).
   */
  removeBalls(candidates: Iterable<Tile>, remove: (ball: FieldBall) => boolean): Tile[] {
    const changed: Tile[] = [];
    for (const tile of candidates) {
      const kept = tile.balls.filter((b) => !remove(b));
      if (kept.length === tile.balls.length) continue;
      tile.balls = kept;
      this.cool(tile);
      tile.dirty = true;
      this.pending.add(tile);
      changed.push(tile);
    }
    return changed;
  }

  /** The tile's field now (made warm from its balls if it was not). */
  fieldOf(tile: Tile): FieldBlock {
    if (!tile.block) {
      const n = this.size;
      const reused = this.spare.pop();
      if (reused) {
        reused.field.fill(0);
        reused.born.fill(0);
        reused.depth.fill(0);
        reused.first = [...tile.first];
      }
      tile.block = reused ?? fieldBlock([n, n, n], [...tile.first]);
      trackExtent(tile.block);
      for (const ball of tile.balls) accumulateBall(tile.block, this.cellSize, ball);
      this.warm.add(tile);
    }
    return tile.block;
  }

  /** Drops the tile's field (rebuilt from its balls when next needed). */
  cool(tile: Tile): void {
    if (tile.block && this.spare.length < MAX_SPARE_FIELDS) this.spare.push(tile.block);
    tile.block = null;
    this.warm.delete(tile);
  }

  /** Starts counting a frame's polygonizations. */
  startFrame(): void {
    this.frame++;
    this.lastFrame = 0;
  }

  /** Records that `tile` was polygonized with the field `fieldOf` gave. */
  markPolygonized(tile: Tile): void {
    tile.used = this.frame;
    tile.polygonizations++;
    this.total++;
    this.lastFrame++;
    tile.dirty = false;
    this.pending.delete(tile);
  }

  /**
   * Drops the fields of tiles not pending and not used (polygonized, or read by a front's
   * block) in the last `frames` frames: a growing pool's or a passing front's tiles keep
   * theirs, instead of rebuilding it from every ball each time.
   */
  coolIdle(frames = 30): void {
    for (const tile of this.warm) if (!tile.dirty && tile.used < this.frame - frames) this.cool(tile);
  }

  stats(): TileGridStats {
    let frozen = 0;
    for (const tile of this.tiles.values()) if (tile.frozen) frozen++;
    return {
      tiles: this.tiles.size,
      frozen,
      warm: this.warm.size,
      pending: this.pending.size,
      lastFrame: this.lastFrame,
      total: this.total,
    };
  }

  clear(): void {
    for (const tile of this.warm) this.cool(tile);
    this.tiles.clear();
    this.pending.clear();
    this.warm.clear();
    this.lastFrame = 0;
    this.total = 0;
  }
}
