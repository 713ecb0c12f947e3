import { raw } from "./wasm.js";
import type { Vec3 } from "./types.js";

export interface SurfaceInfo {
  triangles: number;
  /** After welding seams. */
  vertices: number;
  boundaryEdges: number;
  nonManifoldEdges: number;
  degenerateTriangles: number;
  skippedPrimitives: number;
  bbox: { min: Vec3; max: Vec3 };
}

export interface SurfaceOptions {
  /** Weld distance as a fraction of the bounding-box diagonal (default 1e-6). */
  weldTolerance?: number;
  /** Bytes of an external glTF buffer (`"uri": "x.bin"`), or undefined if missing. */
  resolve?: (uri: string) => Uint8Array | undefined;
}

/** The welded mesh the droplet walks on; draw this to keep one source of truth. */
export interface MeshArrays {
  positions: Float32Array;
  normals: Float32Array;
  indices: Uint32Array;
}

export interface SurfaceHit {
  position: Vec3;
  normal: Vec3;
}

const DEFAULT_WELD = 1e-6;

/** A walkable surface held in WASM memory: call `free()` when done. */
export class Surface {
  private constructor(readonly raw: raw.RawSurface) {}

  /** glTF (.glb/.gltf), STL or OBJ bytes; the format is read from the bytes. */
  static fromBytes(bytes: Uint8Array, options: SurfaceOptions = {}): Surface {
    const resolve = options.resolve ?? (() => undefined);
    return new Surface(raw.RawSurface.fromBytes(bytes, resolve, options.weldTolerance ?? DEFAULT_WELD));
  }

  /** Any triangle geometry: xyz triples and (optionally) index triples. */
  static fromArrays(
    positions: ArrayLike<number>,
    indices?: ArrayLike<number>,
    options: Pick<SurfaceOptions, "weldTolerance"> = {},
  ): Surface {
    const p = Float32Array.from(positions);
    const i = indices ? Uint32Array.from(indices) : Uint32Array.from({ length: p.length / 3 }, (_, k) => k);
    return new Surface(raw.RawSurface.fromArrays(p, i, options.weldTolerance ?? DEFAULT_WELD));
  }

  info(): SurfaceInfo {
    return JSON.parse(this.raw.infoJson()) as SurfaceInfo;
  }

  mesh(): MeshArrays {
    return { positions: this.raw.positions(), normals: this.raw.normals(), indices: this.raw.indices() };
  }

  /** The surface point closest to `p`, with its smooth normal. */
  closestPoint(p: Vec3): SurfaceHit {
    const r = this.raw.closestPoint(p[0], p[1], p[2]);
    return { position: [r[0], r[1], r[2]], normal: [r[3], r[4], r[5]] };
  }

  free(): void {
    this.raw.free();
  }
}
