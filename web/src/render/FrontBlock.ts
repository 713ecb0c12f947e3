// What moves is drawn apart from the tiles: each stream's front droplet, and the groove
// balls it laid that the tiles have not drawn yet ("undrawn": their tiles wait, so a
// tile is polygonized once per stretch of groove instead of every frame). The block is
// a small box of the global grid around them; its field is the tiles' static field
// (read from their warm fields) plus the droplets, and it emits only the cells with a
// corner where that moving or undrawn blood reaches. Everywhere else its field equals
// what the tiles drew, so its surface meets theirs edge for edge; inside, the tiles' older
// surface lies within its own (the field only grew), hidden.
import { BufferAttribute, BufferGeometry, Mesh, Sphere, Vector3, type Material } from "three";
import { ISOLATION, accumulateBall, type FieldBall, type FieldBlock } from "./field.js";
import { MeshBuffers, polygonize } from "./polygonize.js";
import type { Tile, TileGrid } from "./TileGrid.js";

/** A static ball the tiles have not all drawn yet, with the tiles it is in. */
export interface Undrawn {
  ball: FieldBall;
  tiles: Tile[];
}

type Box = [number, number, number, number, number, number];

/**
 * The field arrays every block draws into, one after the other (shared: they stay in the
 * cache however many fronts move; only the vertex buffers are each block's own).
 */
const scratch = {
  block: {
    dims: [0, 0, 0],
    first: [0, 0, 0],
    field: new Float32Array(0),
    born: new Float32Array(0),
    depth: new Float32Array(0),
  } as FieldBlock,
  groove: new Float32Array(0),
  mask: new Uint8Array(0),
};

/** A block does not draw blood deeper than this many cells below the tissue plane (hidden; the margin covers a curved tissue's bulge). */
const HIDDEN_BELOW = 0.5;

/** A block larger than this (samples) is not drawn: its balls wait for the tiles. */
const MAX_BLOCK_SAMPLES = 1 << 18;

export class FrontBlock {
  readonly mesh: Mesh;
  /** The moving front droplet this frame, or null once it stopped. */
  droplet: FieldBall | null = null;
  undrawn: Undrawn[] = [];
  /** The block draws at most this many of the newest undrawn balls… */
  maxDrawn: number;
  /** …and, while its droplet moves, only those this close to it (meters). */
  near: number;
  /** Triangles drawn in the last `draw` (indexed: the draw range counts their indices). */
  triangles = 0;
  /** Vertices drawn in the last `draw`. */
  vertices = 0;
  private readonly buffers = new MeshBuffers();
  private attributeArrays: Float32Array | null = null;

  constructor(material: Material, maxDrawn = 64, near = Infinity) {
    this.maxDrawn = maxDrawn;
    this.near = near;
    const geometry = new BufferGeometry();
    geometry.boundingSphere = new Sphere(new Vector3(), 0);
    this.mesh = new Mesh(geometry, material);
    this.mesh.name = "front";
    this.mesh.matrixAutoUpdate = false;
    this.mesh.frustumCulled = true;
  }

  /** Nothing left to draw: no moving droplet, every ball drawn by the tiles. */
  get idle(): boolean {
    return this.droplet === null && this.undrawn.length === 0;
  }

  /** Forgets the balls whose tiles have all been polygonized since they came. */
  settle(): void {
    let kept = 0;
    for (const u of this.undrawn) if (u.tiles.some((t) => t.dirty)) this.undrawn[kept++] = u;
    this.undrawn.length = kept;
  }

  /** Every tile an undrawn ball is in. */
  heldTiles(into: Set<Tile>): void {
    for (const u of this.undrawn) for (const t of u.tiles) into.add(t);
  }

  /** Polygonizes the block around the droplet and the undrawn balls; `droplets` are all moving droplets (neighbours merge). */
  draw(grid: TileGrid, droplets: readonly FieldBall[]): void {
    const c = grid.cellSize;
    // Only the newest undrawn balls: when a flood arrives at once (catching up) the older
    // ones show as the tiles take them, oldest first, and the block stays small.
    let drawn = this.undrawn.length > this.maxDrawn ? this.undrawn.slice(-this.maxDrawn) : this.undrawn;
    const d = this.droplet;
    if (d)
      drawn = drawn.filter(({ ball: b }) => (b.x - d.x) ** 2 + (b.y - d.y) ** 2 + (b.z - d.z) ** 2 < this.near ** 2);
    const own: FieldBall[] = drawn.map((u) => u.ball);
    if (this.droplet) own.push(this.droplet);
    this.buffers.reset();
    this.triangles = 0;
    if (own.length > 0) {
      const box = boxOf(own, c);
      const others = droplets.filter((d) => d !== this.droplet && overlaps(dropletBox(d, c), box));
      const dims: [number, number, number] = [box[3] - box[0] + 1, box[4] - box[1] + 1, box[5] - box[2] + 1];
      if (dims[0] * dims[1] * dims[2] > MAX_BLOCK_SAMPLES) {
        // A flood of undrawn balls spread far (a stopped stream's): the tiles will show them.
        this.upload();
        return;
      }
      const block = this.prepare(dims, [box[0], box[1], box[2]]);
      const mask = scratch.mask;
      const masked = emptyRanges(0, dims[1] * dims[2]);
      const hidden = HIDDEN_BELOW * c;
      const moving = this.droplet ? [this.droplet, ...others] : others;
      for (const u of drawn) markBall(block, c, mask, masked, u.ball, hidden, true);
      for (const d of moving) markBall(block, c, mask, masked, d, hidden, false);
      // Only the samples the cells to draw read are made: zeroed, then the droplets and the static field.
      const rows = neededRanges(block, masked);
      setStatic(grid, block, scratch.groove, rows);
      for (const d of moving) accumulateBall(block, c, d, undefined, rows);
      const cells = [1, dims[0] - 3, 1, dims[1] - 3, 1, dims[2] - 3] as const;
      const options = {
        iso: ISOLATION,
        cellSize: c,
        cells,
        mask,
        groove: scratch.groove,
        rows,
        maskRows: masked,
        indexed: true,
      };
      this.triangles = polygonize(block, options, this.buffers);
      clearRows(mask, dims[0], masked, dims[1] * dims[2]);
      this.bound(box, c);
    }
    this.upload();
  }

  dispose(): void {
    this.mesh.geometry.dispose();
    this.mesh.removeFromParent();
  }

  /** The block's arrays for `dims` samples at `first` (kept between frames, grown as needed; the mask all clear, the rest set by `setStatic` where needed). */
  private prepare(dims: [number, number, number], first: [number, number, number]): FieldBlock {
    const n = dims[0] * dims[1] * dims[2];
    if (scratch.block.field.length < n) {
      const size = Math.ceil(n * 1.5);
      scratch.block.field = new Float32Array(size);
      scratch.block.born = new Float32Array(size);
      scratch.block.depth = new Float32Array(size);
      scratch.groove = new Float32Array(size);
      scratch.mask = new Uint8Array(size);
    }
    const b = scratch.block;
    b.dims = dims;
    b.first = first;
    return { dims, first, field: b.field, born: b.born, depth: b.depth };
  }

  private bound(box: Box, c: number): void {
    const sphere = this.mesh.geometry.boundingSphere!;
    sphere.center.set(((box[0] + box[3]) / 2) * c, ((box[1] + box[4]) / 2) * c, ((box[2] + box[5]) / 2) * c);
    sphere.radius = (Math.hypot(box[3] - box[0], box[4] - box[1], box[5] - box[2]) / 2) * c;
  }

  /** Hands this frame's vertices and indices to the geometry (the arrays are shared; re-set when they grew). */
  private upload(): void {
    const g = this.mesh.geometry;
    const b = this.buffers;
    if (this.attributeArrays !== b.positions) {
      this.attributeArrays = b.positions;
      g.setAttribute("position", new BufferAttribute(b.positions, 3));
      g.setAttribute("normal", new BufferAttribute(b.normals, 3));
      g.setAttribute("color", new BufferAttribute(b.colors, 3));
    }
    if (g.index?.array !== b.indices) g.setIndex(new BufferAttribute(b.indices, 1));
    for (const name of ["position", "normal", "color"]) {
      const a = g.getAttribute(name) as BufferAttribute;
      a.clearUpdateRanges();
      a.addUpdateRange(0, b.count * 3);
      a.needsUpdate = true;
    }
    const index = g.index!;
    index.clearUpdateRanges();
    index.addUpdateRange(0, b.indexCount);
    index.needsUpdate = true;
    g.setDrawRange(0, b.indexCount);
    this.vertices = b.count;
    this.mesh.visible = b.indexCount > 0;
  }
}

/** Global sample box of the balls' reach, widened by `margin` (2: room for the cells and their normals). */
function boxOf(balls: readonly FieldBall[] | FieldBall, c: number, margin = 2): Box {
  const box: Box = [Infinity, Infinity, Infinity, -Infinity, -Infinity, -Infinity];
  for (const b of Array.isArray(balls) ? balls : [balls]) {
    for (let k = 0; k < 3; k++) {
      const p = k === 0 ? b.x : k === 1 ? b.y : b.z;
      const r = halfExtent(b, k);
      box[k] = Math.min(box[k], Math.ceil((p - r) / c) - margin);
      box[k + 3] = Math.max(box[k + 3], Math.floor((p + r) / c) + margin);
    }
  }
  return box;
}

/** Each moving droplet's box (margin 2), made once a frame however many blocks look at it. */
const dropletBoxes = new WeakMap<FieldBall, Box>();
function dropletBox(d: FieldBall, c: number): Box {
  let box = dropletBoxes.get(d);
  if (!box) {
    box = boxOf(d, c);
    dropletBoxes.set(d, box);
  }
  return box;
}

/** Half the extent of a ball's support along world axis `k` (an ellipsoid: R·s along its axis, R across). */
function halfExtent(b: FieldBall, k: number): number {
  const s = b.stretch ?? 1;
  if (!b.axis || s === 1) return b.radius;
  const a = b.axis[k];
  return b.radius * Math.sqrt(s * s * a * a + (1 - a * a));
}

function overlaps(a: Box, b: Box): boolean {
  return a[0] <= b[3] && b[0] <= a[3] && a[1] <= b[4] && b[1] <= a[4] && a[2] <= b[5] && b[2] <= a[5];
}

/**
 * Sets `mask` where `ball` reaches (its support; `asBox`: its support's box), except where
 * it lies more than `hidden` below the ball's tissue plane: a cell there with no other
 * masked corner is not drawn (hidden in the tissue), so the block's surface ends below the
 * tissue line, never at it. `masked` gets each sample row's masked lo and hi.
 */
function markBall(
  block: FieldBlock,
  c: number,
  mask: Uint8Array,
  masked: Int16Array,
  ball: FieldBall,
  hidden: number,
  asBox: boolean,
): void {
  const [nx, ny, nz] = block.dims;
  const f = block.first;
  const box = boxOf(ball, c, 0);
  const j0 = Math.max(0, box[1] - f[1]);
  const j1 = Math.min(ny - 1, box[4] - f[1]);
  const k0 = Math.max(0, box[2] - f[2]);
  const k1 = Math.min(nz - 1, box[5] - f[2]);
  const t = ball.tissue;
  const s = ball.stretch ?? 1;
  const beta = ball.axis && s !== 1 ? 1 - 1 / (s * s) : 0;
  const [ax, ay, az] = ball.axis ?? [0, 0, 0];
  // The support's chord along a row: A·dx² + B·dx + C < R² (as accumulateBall), a hair wider.
  const qa = 1 - beta * ax * ax;
  const r2 = ball.radius * ball.radius * (1 + 1e-6);
  for (let k = k0; k <= k1; k++) {
    const z = (f[2] + k) * c;
    for (let j = j0; j <= j1; j++) {
      const y = (f[1] + j) * c;
      let lo = Math.max(0, box[0] - f[0]);
      let hi = Math.min(nx - 1, box[3] - f[0]);
      if (!asBox) {
        const dy = y - ball.y;
        const dz = z - ball.z;
        const yzAlong = dy * ay + dz * az;
        const qb = -2 * beta * ax * yzAlong;
        const disc = qb * qb - 4 * qa * (dy * dy + dz * dz - beta * yzAlong * yzAlong - r2);
        if (disc <= 0) continue;
        const root = Math.sqrt(disc);
        lo = Math.max(lo, Math.ceil((ball.x + (-qb - root) / (2 * qa)) / c) - f[0]);
        hi = Math.min(hi, Math.floor((ball.x + (-qb + root) / (2 * qa)) / c) - f[0]);
      }
      if (t) {
        // Samples at height ≥ −hidden: t0·x ≥ t3 − hidden − t1·y − t2·z.
        const need = t[3] - hidden - t[1] * y - t[2] * z;
        if (Math.abs(t[0]) < 1e-9) {
          if (need > 0) continue;
        } else if (t[0] > 0) lo = Math.max(lo, Math.ceil(need / (t[0] * c)) - f[0]);
        else hi = Math.min(hi, Math.floor(need / (t[0] * c)) - f[0]);
      }
      if (lo > hi) continue;
      const r = k * ny + j;
      for (let q = r * nx + lo, end = r * nx + hi; q <= end; q++) mask[q] = 1; // short: no fill call
      if (lo < masked[2 * r]) masked[2 * r] = lo;
      if (hi > masked[2 * r + 1]) masked[2 * r + 1] = hi;
    }
  }
}

/** Clears `mask` within each row's range (what `markBall` set), so it is all clear for the next block. */
function clearRows(mask: Uint8Array, nx: number, rows: Int16Array, count: number): void {
  for (let r = 0; r < count; r++)
    for (let q = r * nx + rows[2 * r], end = r * nx + rows[2 * r + 1]; q <= end; q++) mask[q] = 0;
}

/** `rows` empty row ranges (lo NONE, hi −1) in scratch `which`. */
function emptyRanges(which: number, rows: number): Int16Array {
  const ranges = scratchRanges(which, 2 * rows);
  for (let r = 0; r < rows; r++) {
    ranges[2 * r] = NONE;
    ranges[2 * r + 1] = -1;
  }
  return ranges;
}

/**
 * Where the block's cells read the field: per sample row (j, k), an i range covering the
 * corners of every cell with a masked corner (the masked samples dilated by one sample along
 * each axis at once) and the neighbours their normals read (one more along one axis at a
 * time). Both fit in the masked ranges of the rows within two along j and k, two samples
 * wider: that union (a little more than needed, and two short passes). Rows needing none
 * get an empty range. Two entries a row: lo, hi. `masked` holds each row's masked lo and hi.
 */
function neededRanges(block: FieldBlock, masked: Int16Array): Int16Array {
  const [nx, ny, nz] = block.dims;
  const rows = ny * nz;
  const need = emptyRanges(3, rows);
  // The rows with masked samples, and two rows round them: no other row needs anything.
  let j0 = ny;
  let j1 = -1;
  let k0 = nz;
  let k1 = -1;
  for (let k = 0; k < nz; k++) {
    for (let j = 0; j < ny; j++) {
      const r = 2 * (k * ny + j);
      if (masked[r] > masked[r + 1]) continue;
      if (j < j0) j0 = j;
      if (j > j1) j1 = j;
      if (k < k0) k0 = k;
      if (k > k1) k1 = k;
    }
  }
  if (j1 < 0) return need;
  const ja = Math.max(0, j0 - 2);
  const jb = Math.min(ny - 1, j1 + 2);
  const ka = Math.max(0, k0 - 2);
  const kb = Math.min(nz - 1, k1 + 2);
  // Along j: the union of the masked ranges of rows j − 2 … j + 2 (rows outside hold none).
  const alongJ = scratchRanges(1, 2 * rows);
  for (let k = ka; k <= kb; k++) {
    for (let j = ja; j <= jb; j++) {
      let lo = NONE;
      let hi = -1;
      for (let m = 2 * (k * ny + Math.max(0, j - 2)), end = 2 * (k * ny + Math.min(ny - 1, j + 2)); m <= end; m += 2) {
        if (masked[m] < lo) lo = masked[m];
        if (masked[m + 1] > hi) hi = masked[m + 1];
      }
      alongJ[2 * (k * ny + j)] = lo;
      alongJ[2 * (k * ny + j) + 1] = hi;
    }
  }
  // Along k, then two samples wider along i.
  const step = 2 * ny;
  for (let k = ka; k <= kb; k++) {
    for (let j = ja; j <= jb; j++) {
      let lo = NONE;
      let hi = -1;
      for (let m = 2 * (Math.max(ka, k - 2) * ny + j), end = 2 * (Math.min(kb, k + 2) * ny + j); m <= end; m += step) {
        if (alongJ[m] < lo) lo = alongJ[m];
        if (alongJ[m + 1] > hi) hi = alongJ[m + 1];
      }
      if (lo > hi) continue;
      need[2 * (k * ny + j)] = Math.max(0, lo - 2);
      need[2 * (k * ny + j) + 1] = Math.min(nx - 1, hi + 2);
    }
  }
  return need;
}

const NONE = 0x7fff;
const rangeScratch = [new Int16Array(512), new Int16Array(512), new Int16Array(512), new Int16Array(512)];
/** Scratch range array number `which`, `n` long (kept between frames). */
function scratchRanges(which: number, n: number): Int16Array {
  if (rangeScratch[which].length < n) rangeScratch[which] = new Int16Array(2 * n);
  return rangeScratch[which];
}

/**
 * Sets the block to the tiles' static field (and its born and depth sums) where `need`
 * says, row segment by row segment (zero where no tile has blood), and keeps it apart in
 * `groove`; the droplets are added after. Where none reaches, the block's field is then
 * exactly the tiles'.
 */
function setStatic(grid: TileGrid, block: FieldBlock, groove: Float32Array, need: Int16Array): void {
  const [nx, ny, nz] = block.dims;
  const [gx0, gy0, gz0] = block.first;
  const s = grid.stride;
  const n = grid.size;
  const t0 = [grid.tileIndexOf(gx0), grid.tileIndexOf(gy0), grid.tileIndexOf(gz0)];
  const t1 = [grid.tileIndexOf(gx0 + nx - 1), grid.tileIndexOf(gy0 + ny - 1), grid.tileIndexOf(gz0 + nz - 1)];
  const span = [t1[0] - t0[0] + 1, t1[1] - t0[1] + 1, t1[2] - t0[2] + 1];
  // The tiles of the box once (map lookups by string per row would cost more than the copies).
  const fields: (FieldBlock | null)[] = [];
  for (let tz = t0[2]; tz <= t1[2]; tz++) {
    for (let ty = t0[1]; ty <= t1[1]; ty++) {
      for (let tx = t0[0]; tx <= t1[0]; tx++) {
        const tile = grid.tileAt(tx, ty, tz);
        if (tile) tile.used = grid.frame;
        fields.push(tile && tile.balls.length > 0 ? grid.fieldOf(tile) : null);
      }
    }
  }
  const { field, born, depth } = block;
  for (let k = 0; k < nz; k++) {
    const gz = gz0 + k;
    const tz = grid.tileIndexOf(gz);
    const lz = gz - (tz * s - 1);
    for (let j = 0; j < ny; j++) {
      const from = need[2 * (k * ny + j)];
      const to = need[2 * (k * ny + j) + 1];
      if (from > to) continue;
      const gy = gy0 + j;
      const ty = grid.tileIndexOf(gy);
      const ly = gy - (ty * s - 1);
      const row = (k * ny + j) * nx;
      let i = from;
      while (i <= to) {
        const gx = gx0 + i;
        const tx = grid.tileIndexOf(gx);
        const lx = gx - (tx * s - 1);
        const len = Math.min(to + 1 - i, s - lx);
        const f = fields[((tz - t0[2]) * span[1] + (ty - t0[1])) * span[0] + (tx - t0[0])];
        const start = row + i;
        const end = start + len;
        // Only the tile row's samples some ball reached are copied (a groove fills little of
        // a tile); the rest are zeroed, each sample written once. By hand: a few samples a
        // segment, where fill's call costs more than the stores.
        let copyFrom = end;
        let copyTo = end;
        if (f) {
          const ext = f.extent;
          const r = 2 * (lz * n + ly);
          const lo = ext ? Math.max(lx, ext[r]) : lx;
          const hi = ext ? Math.min(lx + len - 1, ext[r + 1]) : lx + len - 1;
          if (lo <= hi) {
            copyFrom = start + (lo - lx);
            copyTo = start + (hi - lx) + 1;
            const off = (lz * n + ly) * n - (start - lx);
            const tf = f.field;
            const tb = f.born;
            const td = f.depth;
            for (let q = copyFrom; q < copyTo; q++) {
              const v = tf[q + off];
              field[q] = v;
              groove[q] = v;
              born[q] = tb[q + off];
              depth[q] = td[q + off];
            }
          }
        }
        for (let q = start; q < copyFrom; q++) {
          field[q] = 0;
          groove[q] = 0;
          born[q] = 0;
          depth[q] = 0;
        }
        for (let q = copyTo; q < end; q++) {
          field[q] = 0;
          groove[q] = 0;
          born[q] = 0;
          depth[q] = 0;
        }
        i += len;
      }
    }
  }
}
