// Stains: tissue that blood has run over stays darker and wetter, also after the blood
// is cleared. The painter raises the tissue geometry's per-vertex `stain` (0–1, which the
// tissue material reads) around every static ball the view lays (groove, resting droplet,
// pool) and around a drop that lands on the tissue (a splash). Vertices are found through
// a uniform grid built once, so a ball costs a few cell lookups: cheap enough per frame.
import { BufferAttribute, type BufferGeometry } from "three";
import type { BleedingEvent } from "../core/stream.js";
import type { Vec3 } from "../core/types.js";
import type { FieldBall } from "./field.js";
import { GROOVE_SUPPORT } from "./field.js";
import { STAIN_ATTRIBUTE } from "./tissueMaterial.js";

/** What a BleedingView tells about the blood it lays, for marks that outlast it. */
export interface StainSink {
  /** Static balls just laid (the view's frame, meters). */
  stainBalls(balls: readonly FieldBall[]): void;
  /** A drop landed (event kinds "land", on tissue, and "floor", on the floor). */
  stainSplash(event: BleedingEvent): void;
}

/** Vertices `TissueStain.indexSteps` indexes between yields. */
const INDEX_RUN = 1 << 17;

/** The stain reaches this far beyond the film's half-width (a wet margin). */
export const STAIN_MARGIN = 1.3;
/** A landed drop's splash radius per cube root of its volume in mL, meters. */
const SPLASH_PER_CBRT_ML = 0.018;

export class TissueStain {
  readonly attribute: BufferAttribute;
  private readonly positions: ArrayLike<number>;
  private readonly cell: number;
  private readonly min: Vec3;
  private readonly dims: [number, number, number];
  /** Vertices of cell k: cellVertices[cellStart[k] .. cellStart[k + 1]). */
  private readonly cellStart: Int32Array;
  private readonly cellVertices: Int32Array;

  /**
   * Adds a zero `stain` attribute to `geometry` (positions in meters) and indexes its
   * vertices in cells of `cell` m; `indexNow` false leaves the index to `indexSteps`.
   */
  constructor(geometry: BufferGeometry, cell = 0.004, indexNow = true) {
    const position = geometry.getAttribute("position");
    this.positions = position.array as ArrayLike<number>;
    const count = position.count;
    this.attribute = new BufferAttribute(new Float32Array(count), 1);
    geometry.setAttribute(STAIN_ATTRIBUTE, this.attribute);
    // The organ's geometry comes with its box (a million-vertex pass less while it loads).
    if (!geometry.boundingBox) geometry.computeBoundingBox();
    const box = geometry.boundingBox!;
    this.cell = cell;
    this.min = [box.min.x, box.min.y, box.min.z];
    const size = [box.max.x - box.min.x, box.max.y - box.min.y, box.max.z - box.min.z];
    this.dims = size.map((s) => Math.max(1, Math.ceil(s / cell) + 1)) as [number, number, number];
    this.cellStart = new Int32Array(this.dims[0] * this.dims[1] * this.dims[2] + 1);
    this.cellVertices = new Int32Array(count);
    if (indexNow) for (const _ of this.indexSteps());
  }

  /** Indexes the vertices (a counting sort by cell), yielding every INDEX_RUN vertices: a large organ's page stays live. */
  *indexSteps(): Generator<void, void, void> {
    const count = this.cellVertices.length;
    const cells = new Int32Array(count);
    const counts = this.cellStart;
    const p = this.positions;
    for (let start = 0; start < count; start += INDEX_RUN) {
      for (let v = start, end = Math.min(count, start + INDEX_RUN); v < end; v++) {
        const k = this.cellIndex(this.coord(p[3 * v], 0), this.coord(p[3 * v + 1], 1), this.coord(p[3 * v + 2], 2));
        cells[v] = k;
        counts[k + 1]++;
      }
      yield;
    }
    for (let k = 1; k < counts.length; k++) counts[k] += counts[k - 1];
    const fill = counts.slice();
    for (let start = 0; start < count; start += INDEX_RUN) {
      for (let v = start, end = Math.min(count, start + INDEX_RUN); v < end; v++)
        this.cellVertices[fill[cells[v]]++] = v;
      yield;
    }
  }

  /** Stains around each ball: the film's half-width is its support over GROOVE_SUPPORT. */
  paintBalls(balls: readonly FieldBall[]): void {
    for (const b of balls) this.paint([b.x, b.y, b.z], (STAIN_MARGIN * b.radius) / GROOVE_SUPPORT, 1, 0);
  }

  /** A splash of a landed drop of `volume` mL at `at`: a blot with a ragged edge. */
  paintSplash(at: Vec3, volume: number): void {
    const radius = SPLASH_PER_CBRT_ML * Math.cbrt(Math.max(0.005, volume));
    this.paint(at, radius, 1, 1 + Math.floor(at[0] * 1e4) * 0.37);
  }

  /** Every vertex clean again (a new organ starts clean; a blood reset does not call this). */
  clear(): void {
    (this.attribute.array as Float32Array).fill(0);
    this.attribute.needsUpdate = true;
  }

  /** Raises the stain to `strength` within `radius` of `at` (soft edge; `ragged` ≠ 0 makes the edge uneven). */
  private paint(at: Vec3, radius: number, strength: number, ragged: number): void {
    const stain = this.attribute.array as Float32Array;
    const p = this.positions;
    const lo = [0, 1, 2].map((a) => this.coord(at[a] - radius, a));
    const hi = [0, 1, 2].map((a) => this.coord(at[a] + radius, a));
    let changed = false;
    for (let z = lo[2]; z <= hi[2]; z++) {
      for (let y = lo[1]; y <= hi[1]; y++) {
        for (let x = lo[0]; x <= hi[0]; x++) {
          const k = this.cellIndex(x, y, z);
          for (let i = this.cellStart[k]; i < this.cellStart[k + 1]; i++) {
            const v = this.cellVertices[i];
            const dx = p[3 * v] - at[0];
            const dy = p[3 * v + 1] - at[1];
            const dz = p[3 * v + 2] - at[2];
            let reach = radius;
            if (ragged !== 0) reach *= 0.75 + 0.25 * Math.sin(5 * Math.atan2(dz, dx) + ragged) ** 2;
            const d = Math.sqrt(dx * dx + dy * dy + dz * dz) / reach;
            if (d >= 1) continue;
            const s = strength * (1 - d * d * d * d);
            if (s > stain[v]) {
              stain[v] = s;
              changed = true;
            }
          }
        }
      }
    }
    if (changed) this.attribute.needsUpdate = true;
  }

  private coord(value: number, axis: number): number {
    const c = Math.floor((value - this.min[axis]) / this.cell);
    return Math.min(this.dims[axis] - 1, Math.max(0, c));
  }

  private cellIndex(x: number, y: number, z: number): number {
    return x + this.dims[0] * (y + this.dims[1] * z);
  }
}
