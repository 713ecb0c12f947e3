// Sparse marching cubes over a FieldBlock, with three.js MarchingCubes' own tables
// (edgeTable, triTable: same corner and edge numbering, same winding). Three's
// MarchingCubes.update() walks every cube of its block and fills fixed-size buffers every
// frame; a groove fills a few percent of a tile, so this walks only the sample rows that
// hold some blood, emits only the cells crossing the iso surface (or, for a front's block,
// only the cells where the moving blood is), and writes exactly as many vertices as it made.
// Pure math, no WebGL: positions come out in the grid's (the view's) frame.
import { edgeTable, triTable } from "three/examples/jsm/objects/MarchingCubes.js";
import type { FieldBlock } from "./field.js";

/**
 * Growable vertex arrays: position, normal and the `color` data (born s, depth mm, groove
 * 1/droplet 0), and the triangles' vertex indices when polygonized `indexed`.
 */
export class MeshBuffers {
  positions = new Float32Array(3 * 1024);
  normals = new Float32Array(3 * 1024);
  colors = new Float32Array(3 * 1024);
  indices = new Uint32Array(3 * 1024);
  /** Vertices written (not indexed: three per triangle, as MarchingCubes draws). */
  count = 0;
  /** Indices written (indexed: three per triangle). */
  indexCount = 0;

  reset(): void {
    this.count = 0;
    this.indexCount = 0;
  }

  /** Room for `more` indices. */
  reserveIndices(more: number): void {
    const need = this.indexCount + more;
    if (need <= this.indices.length) return;
    const b = new Uint32Array(Math.max(need, 2 * this.indices.length));
    b.set(this.indices.subarray(0, this.indexCount));
    this.indices = b;
  }

  /** Room for `more` vertices. */
  reserve(more: number): void {
    const need = (this.count + more) * 3;
    if (need <= this.positions.length) return;
    const size = Math.max(need, 2 * this.positions.length);
    const grow = (a: Float32Array) => {
      const b = new Float32Array(size);
      b.set(a.subarray(0, this.count * 3));
      return b;
    };
    this.positions = grow(this.positions);
    this.normals = grow(this.normals);
    this.colors = grow(this.colors);
  }
}

export interface PolygonizeOptions {
  iso: number;
  cellSize: number;
  /** Cells to walk, inclusive: cell (i, j, k) spans samples i … i+1. Keep one sample clear of the block's faces (normals). */
  cells: readonly [number, number, number, number, number, number];
  /** Emit only cells with a corner set here (the samples a front's block draws). */
  mask?: Uint8Array;
  /** The static (groove) part of the field: the `color` b is its share. Without, b = 1. */
  groove?: Float32Array;
  /** Per sample row (j, k) of the block, lo and hi of the samples worth looking at (a front's block: near its mask). */
  rows?: Int16Array;
  /** Each edge vertex written once and the triangles as indices (a front's block: a third of the data to write and upload). */
  indexed?: boolean;
  /** Per sample row (j, k), lo and hi of the samples set in `mask` (hi < lo: none), when the caller knows them. */
  maskRows?: Int16Array;
}

/** Corners as three numbers them (bit c of the cube index: corner c is outside). */
const CORNERS = [
  [0, 0, 0],
  [1, 0, 0],
  [1, 1, 0],
  [0, 1, 0],
  [0, 0, 1],
  [1, 0, 1],
  [1, 1, 1],
  [0, 1, 1],
] as const;
const CORNER_XYZ = Int8Array.from(CORNERS.flat());
/** Edge e joins corners EDGES[2e] → EDGES[2e + 1] (interpolated in that direction, as three does). */
const EDGES = Int8Array.from([0, 1, 1, 2, 3, 2, 0, 3, 4, 5, 5, 6, 7, 6, 4, 7, 0, 4, 1, 5, 2, 6, 3, 7]);

/** The axis each edge runs along (0 x, 1 y, 2 z). */
const EDGE_AXIS = Int8Array.from([0, 1, 0, 1, 0, 1, 0, 1, 2, 2, 2, 2]);

// Scratch kept between calls: corner and edge offsets, the cell's edge vertex slots, the edge cache, the vertex store (9 floats a vertex; not indexed only).
const cornerOffsets = new Int32Array(8);
const edgeStart = new Int32Array(12);
const edgeStep = new Int32Array(12);
const edgeSlot = new Int32Array(12);
let stamps = new Uint32Array(0);
let slots = new Int32Array(0);
let generation = 0;
let store = new Float32Array(9 * 1024);

function grown(a: Float32Array, need: number): Float32Array<ArrayBuffer> {
  const b = new Float32Array(Math.max(need, 2 * a.length));
  b.set(a);
  return b;
}

/** Polygonizes `block` into `out` (appending). Returns the triangles added. */
export function polygonize(block: FieldBlock, o: PolygonizeOptions, out: MeshBuffers): number {
  const { dims, first, field, born, depth } = block;
  const [nx, ny] = dims;
  const yd = nx;
  const zd = nx * ny;
  const { iso, cellSize: c, mask, groove } = o;
  const [i0, i1, j0, j1, k0, k1] = o.cells;
  if (i0 > i1 || j0 > j1 || k0 > k1) return 0;
  const offsets = cornerOffsets;
  for (let n = 0; n < 8; n++) offsets[n] = CORNER_XYZ[3 * n] + CORNER_XYZ[3 * n + 1] * yd + CORNER_XYZ[3 * n + 2] * zd;
  // Each edge's lower corner as an offset from the cell's sample, and its step along its axis.
  for (let e = 0; e < 12; e++) {
    edgeStart[e] = offsets[EDGES[2 * e]];
    edgeStep[e] = EDGE_AXIS[e] === 0 ? 1 : EDGE_AXIS[e] === 1 ? yd : zd;
  }
  // Where to look in each sample row: the caller's ranges, else the block's own extent (zero outside it).
  const rows = o.rows ?? block.extent;
  // Per sample row (j, k): the first and last i with a sample inside (and, with a mask, a
  // masked one). A cell emits only with an inside corner (and a masked one): a cell row
  // walks only from one before the first to the last of its four sample rows.
  const rowsY = j1 - j0 + 2;
  const rowCount = rowsY * (k1 - k0 + 2);
  const ranges = rowRanges(4 * rowCount);
  for (let k = k0; k <= k1 + 1; k++) {
    for (let j = j0; j <= j1 + 1; j++) {
      const row = k * zd + j * yd;
      const r = 4 * ((k - k0) * rowsY + (j - j0));
      let inLo = NONE;
      let inHi = -1;
      // Without a mask, no restriction; with one, its range (none: an empty range).
      let mLo = mask ? NONE : -1;
      let mHi = mask ? -1 : NONE;
      const rowAt = 2 * (k * dims[1] + j);
      const lo = rows ? Math.max(i0, rows[rowAt]) : i0;
      const hi = rows ? Math.min(i1 + 1, rows[rowAt + 1]) : i1 + 1;
      for (let i = lo; i <= hi; i++) {
        if (field[row + i] >= iso) {
          inLo = i;
          break;
        }
      }
      if (inLo !== NONE) {
        for (let i = hi; i >= inLo; i--) {
          if (field[row + i] >= iso) {
            inHi = i;
            break;
          }
        }
      }
      if (o.maskRows) {
        if (o.maskRows[rowAt] <= o.maskRows[rowAt + 1]) {
          mLo = o.maskRows[rowAt];
          mHi = o.maskRows[rowAt + 1];
        }
      } else if (mask) {
        for (let i = lo; i <= hi; i++) {
          if (mask[row + i]) {
            if (mLo === NONE) mLo = i;
            mHi = i;
          }
        }
      }
      ranges[r] = inLo;
      ranges[r + 1] = inHi;
      ranges[r + 2] = mLo;
      ranges[r + 3] = mHi;
    }
  }
  // Edge vertices made in this call, by 3·(sample of its lower end) + axis (stamped, never cleared).
  const samples = field.length;
  if (stamps.length < 3 * samples) {
    stamps = new Uint32Array(3 * samples);
    slots = new Int32Array(3 * samples);
  }
  generation = generation === 0xffffffff ? 1 : generation + 1;
  if (generation === 1) stamps.fill(0);
  // Locals for the hot loop (module bindings cost a context load and a hole check each use).
  const stampL = stamps;
  const slotL = slots;
  const gen = generation;
  let st = store;
  const edgeT = edgeTable;
  const triT = triTable;
  const edges = EDGES;
  const edgeAxis = EDGE_AXIS;
  const cornerXyz = CORNER_XYZ;
  const starts = edgeStart;
  const steps = edgeStep;
  const slotOf = edgeSlot;
  const indexed = o.indexed === true;
  const firstVertex = out.count;
  // Indexed: each vertex goes straight to `out` (no store, no second copy).
  let positions = out.positions;
  let normals = out.normals;
  let colors = out.colors;
  let vertices = 0;
  let triangles = 0;
  for (let k = k0; k <= k1; k++) {
    for (let j = j0; j <= j1; j++) {
      const r0 = 4 * ((k - k0) * rowsY + (j - j0));
      let inLo = NONE;
      let inHi = -1;
      let mLo = NONE;
      let mHi = -1;
      for (let n = 0; n < 4; n++) {
        const r = r0 + (n & 1 ? 4 : 0) + (n & 2 ? 4 * rowsY : 0);
        inLo = Math.min(inLo, ranges[r]);
        inHi = Math.max(inHi, ranges[r + 1]);
        mLo = Math.min(mLo, ranges[r + 2]);
        mHi = Math.max(mHi, ranges[r + 3]);
      }
      const from = Math.max(i0, inLo - 1, mLo - 1);
      const to = Math.min(i1, inHi, mHi);
      if (from > to) continue;
      const base = k * zd + j * yd;
      // The x−0 face of the first cell; each cell's x+1 face becomes the next one's x−0 face.
      let f0 = field[base + from];
      let f3 = field[base + from + yd];
      let f4 = field[base + from + zd];
      let f7 = field[base + from + yd + zd];
      for (let i = from; i <= to; i++) {
        const q = base + i;
        const f1 = field[q + 1];
        const f2 = field[q + 1 + yd];
        const f5 = field[q + 1 + zd];
        const f6 = field[q + 1 + yd + zd];
        let cube = 0;
        if (f0 < iso) cube |= 1;
        if (f1 < iso) cube |= 2;
        if (f2 < iso) cube |= 4;
        if (f3 < iso) cube |= 8;
        if (f4 < iso) cube |= 16;
        if (f5 < iso) cube |= 32;
        if (f6 < iso) cube |= 64;
        if (f7 < iso) cube |= 128;
        const bits = edgeT[cube];
        f0 = f1;
        f3 = f2;
        f4 = f5;
        f7 = f6;
        if (bits === 0) continue;
        if (mask && !cellMasked(mask, q, offsets)) continue;
        for (let e = 0; e < 12; e++) {
          if (!(bits & (1 << e))) continue;
          // An edge is shared by up to four cells: its vertex is made once per call (and so
          // comes out bit-identical in each of them). All edges run from corner a toward +axis.
          const qa = q + starts[e];
          const axis = edgeAxis[e];
          const key = 3 * qa + axis;
          if (stampL[key] === gen) {
            slotOf[e] = slotL[key];
            continue;
          }
          const slot = vertices++;
          stampL[key] = gen;
          slotL[key] = slot;
          slotOf[e] = slot;
          const qb = qa + steps[e];
          const fa = field[qa];
          const fb = field[qb];
          const mu = (iso - fa) / (fb - fa);
          const ca = 3 * edges[2 * e];
          const px = (first[0] + i + cornerXyz[ca] + (axis === 0 ? mu : 0)) * c;
          const py = (first[1] + j + cornerXyz[ca + 1] + (axis === 1 ? mu : 0)) * c;
          const pz = (first[2] + k + cornerXyz[ca + 2] + (axis === 2 ? mu : 0)) * c;
          // Outward normal: minus the gradient (central differences), as MarchingCubes.
          const nxv = (1 - mu) * (field[qa - 1] - field[qa + 1]) + mu * (field[qb - 1] - field[qb + 1]);
          const nyv = (1 - mu) * (field[qa - yd] - field[qa + yd]) + mu * (field[qb - yd] - field[qb + yd]);
          const nzv = (1 - mu) * (field[qa - zd] - field[qa + zd]) + mu * (field[qb - zd] - field[qb + zd]);
          const l = Math.sqrt(nxv * nxv + nyv * nyv + nzv * nzv) || 1;
          // Weighted means at both ends (a corner out of every ball's reach takes the other's).
          const wa = fa > 0 ? 1 / fa : 0;
          const wb = fb > 0 ? 1 / fb : 0;
          const ta = fa > 0 ? 1 - mu : 0;
          const tb = fb > 0 ? (fa > 0 ? mu : 1) : 0;
          const t = ta + tb || 1;
          const r = (ta * born[qa] * wa + tb * born[qb] * wb) / t;
          const g = (ta * depth[qa] * wa + tb * depth[qb] * wb) / t;
          const b = groove ? (ta * groove[qa] * wa + tb * groove[qb] * wb) / t : 1;
          if (indexed) {
            if (3 * (firstVertex + vertices) > positions.length) {
              out.count = firstVertex + slot; // what reserve keeps
              out.reserve(vertices - slot + 64);
              ({ positions, normals, colors } = out);
            }
            const w = 3 * (firstVertex + slot);
            positions[w] = px;
            positions[w + 1] = py;
            positions[w + 2] = pz;
            normals[w] = nxv / l;
            normals[w + 1] = nyv / l;
            normals[w + 2] = nzv / l;
            colors[w] = r;
            colors[w + 1] = g;
            colors[w + 2] = b;
          } else {
            if (9 * vertices > st.length) st = grown(st, 9 * vertices);
            const v = 9 * slot;
            st[v] = px;
            st[v + 1] = py;
            st[v + 2] = pz;
            st[v + 3] = nxv / l;
            st[v + 4] = nyv / l;
            st[v + 5] = nzv / l;
            st[v + 6] = r;
            st[v + 7] = g;
            st[v + 8] = b;
          }
        }
        const table = cube << 4;
        if (indexed) {
          if (out.indexCount + 15 > out.indices.length) out.reserveIndices(15);
          const indices = out.indices;
          let w = out.indexCount;
          let t = 0;
          for (; triT[table + t] !== -1; t++) indices[w++] = firstVertex + slotOf[triT[table + t]];
          out.indexCount = w;
          triangles += t / 3;
          continue;
        }
        if (3 * (out.count + 15) > out.positions.length) {
          out.reserve(15);
          ({ positions, normals, colors } = out);
        }
        let w = 3 * out.count;
        let t = 0;
        for (; triT[table + t] !== -1; t++, w += 3) {
          const v = 9 * slotOf[triT[table + t]];
          positions[w] = st[v];
          positions[w + 1] = st[v + 1];
          positions[w + 2] = st[v + 2];
          normals[w] = st[v + 3];
          normals[w + 1] = st[v + 4];
          normals[w + 2] = st[v + 5];
          colors[w] = st[v + 6];
          colors[w + 1] = st[v + 7];
          colors[w + 2] = st[v + 8];
        }
        out.count += t;
        triangles += t / 3;
      }
    }
  }
  if (indexed) out.count = firstVertex + vertices; // the vertices once each, after those already in `out`
  store = st;
  return triangles;
}

function cellMasked(mask: Uint8Array, q: number, offsets: Int32Array): boolean {
  for (let n = 0; n < 8; n++) if (mask[q + offsets[n]]) return true;
  return false;
}

const NONE = 0x7fff;
let ranges = new Int16Array(1024);
/** Scratch for `n` row range entries (kept between calls). */
function rowRanges(n: number): Int16Array {
  if (ranges.length < n) ranges = new Int16Array(2 * n);
  return ranges;
}
