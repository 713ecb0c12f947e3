import { raw } from "./wasm.js";
import { bloodstreamError } from "./errors.js";
import { encodeOptions, vec3Arg } from "./options.js";
import type { Vec3 } from "./types.js";

export interface SurfaceInfo {
  triangles: number;
  /** After welding seams. */
  vertices: number;
  boundaryEdges: number;
  nonManifoldEdges: number;
  degenerateTriangles: number;
  skippedPrimitives: number;
  /** In meters, like everything of a Surface. */
  bbox: { min: Vec3; max: Vec3 };
  /** The model's unit: as given, or guessed for "auto". */
  units: Unit;
  unitsGuessed: boolean;
  /** The model was scaled by this to meters. */
  metersPerUnit: number;
  /** Loaded, but maybe not as meant (e.g. precision lost far from the origin). */
  warnings: string[];
}

/** A request for an external glTF buffer: `path` is decoded, relative, inside the model's folder. */
export type BufferResolver = (path: string, byteLength: number) => Uint8Array | ArrayBuffer | undefined;

export type Unit = "m" | "cm" | "mm";

export interface SurfaceLimits {
  /**
   * The model's unit (default "m", glTF's): the surface is scaled to meters.
   * "auto" guesses from the size: the unit that makes it 2–40 cm across, nearest
   * 9 cm (log scale) when several do; `info()` says what was chosen.
   */
  units?: Unit | "auto";
  /** Weld distance as a fraction of the bounding-box diagonal (default 1e-6). */
  weldTolerance?: number;
  /** Triangles once every glTF mesh instance is placed (default 4,194,304). */
  maxTriangles?: number;
}

export interface SurfaceOptions extends SurfaceLimits {
  /**
   * Bytes of an external glTF buffer, or undefined if there is none. Asked only
   * for paths that stay inside the model's folder; read no more than `byteLength`.
   * A throw is reported with its message.
   */
  resolve?: BufferResolver;
}

/** The welded mesh the droplet walks on; draw this to keep one source of truth. */
export interface MeshArrays {
  positions: Float32Array;
  normals: Float32Array;
  indices: Uint32Array;
}

/** A built surface as flat arrays (`Surface.toParts`); the layout is the core's (surface/parts.rs). */
export interface SurfaceParts {
  floats: Float64Array;
  ints: Uint32Array;
  info: SurfaceInfo;
}

export interface SurfaceHit {
  position: Vec3;
  normal: Vec3;
}

/** Where a ray first meets the surface: `distance` in lengths of its direction, the point and its smooth normal. */
export interface RayHit extends SurfaceHit {
  distance: number;
}

/** The core's default surface options. */
export function defaultSurfaceOptions(): Required<SurfaceLimits> {
  return JSON.parse(raw.defaultSurfaceOptionsJson());
}

/** Model bytes as the core takes them; anything else is an argument error naming what it got. */
function asBytes(bytes: unknown): Uint8Array {
  if (bytes instanceof Uint8Array) return bytes;
  if (bytes instanceof ArrayBuffer) return new Uint8Array(bytes);
  if (ArrayBuffer.isView(bytes)) return new Uint8Array(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const what = bytes === null ? "null" : typeof bytes;
  throw bloodstreamError("argument", `model bytes must be a Uint8Array, ArrayBuffer or typed array, got ${what}`);
}

/** Values a step copies into WASM memory at once (2 MB of floats: 8 MB took a long task of its own on a busy page). */
const CHUNK = 1 << 18;

function chunks<T extends Float64Array | Uint32Array>(values: T): T[] {
  const out: T[] = [];
  for (let at = 0; at < values.length; at += CHUNK) out.push(values.subarray(at, at + CHUNK) as T);
  return out;
}

/** Work one task of a stepped adoption does before it yields (ms): well under a frame. */
const TASK_BUDGET_MS = 8;

/** Resolves in a later task: the page paints and handles input in between. */
function nextTask(): Promise<void> {
  return new Promise((resolve) => setTimeout(resolve, 0));
}

/** How `Surface.fromPartsInSteps` shares the page. */
export interface AdoptionSteps {
  /** Hears the fraction done (0 → 1) whenever the adoption yields. */
  onFraction?: (fraction: number) => void;
  /** Stops the adoption (rejecting with its reason) at the next yield. */
  signal?: AbortSignal;
  /** Work between yields, ms (default 8: well under a frame). */
  taskBudgetMs?: number;
}

/** A walkable surface held in WASM memory: call `free()` when done. */
export class Surface {
  private constructor(readonly raw: raw.RawSurface) {}

  /** glTF (.glb/.gltf), STL or OBJ bytes; the format is read from the bytes. */
  static fromBytes(bytes: Uint8Array | ArrayBuffer | ArrayBufferView, options: SurfaceOptions = {}): Surface {
    const { resolve, ...limits } = options;
    const resolver = resolve ?? (() => undefined);
    return new Surface(raw.RawSurface.fromBytes(asBytes(bytes), resolver, encodeOptions(limits, "surface")));
  }

  /** Any triangle geometry: xyz triples and (optionally) index triples. */
  static fromArrays(positions: ArrayLike<number>, indices?: ArrayLike<number>, options: SurfaceLimits = {}): Surface {
    const json = encodeOptions(options, "surface");
    const maxTriangles = options.maxTriangles ?? defaultSurfaceOptions().maxTriangles;
    const triangles = (indices?.length ?? positions.length / 3) / 3;
    // Checked before the arrays are copied into WASM memory.
    if (triangles > maxTriangles) {
      throw bloodstreamError("limit", `${Math.floor(triangles)} triangles, more than maxTriangles (${maxTriangles})`);
    }
    const p = Float32Array.from(positions);
    const i = indices ? Uint32Array.from(indices) : Uint32Array.from({ length: p.length / 3 }, (_, k) => k);
    return new Surface(raw.RawSurface.fromArrays(p, i, json));
  }

  /**
   * A surface from another WASM instance's `toParts()` (a worker's): a copy and a check,
   * not a rebuild. Malformed parts are an "invalid" error naming the part.
   */
  static fromParts(parts: SurfaceParts): Surface {
    return new Surface(raw.RawSurface.fromParts(parts.floats, parts.ints, JSON.stringify(parts.info)));
  }

  /**
   * `fromParts` in short steps with the page's event loop running between them (a large
   * organ's adoption would block it for longer than a frame). `onFraction` hears 0 → 1.
   */
  static async fromPartsInSteps(parts: SurfaceParts, steps: AdoptionSteps = {}): Promise<Surface> {
    const { onFraction, signal, taskBudgetMs = TASK_BUDGET_MS } = steps;
    const adoption = new raw.RawAdoption(parts.floats.length, parts.ints.length);
    // Steps run until a task's budget is spent, then the page gets its turn. An aborted
    // load stops there: a newer model must not wait for this one's copy.
    let deadline = performance.now() + taskBudgetMs;
    const breathe = async (fraction: number) => {
      if (performance.now() < deadline) return;
      onFraction?.(fraction);
      await nextTask();
      signal?.throwIfAborted();
      deadline = performance.now() + taskBudgetMs;
    };
    try {
      signal?.throwIfAborted();
      const copies = [...chunks(parts.floats), ...chunks(parts.ints)];
      for (const [i, chunk] of copies.entries()) {
        if (chunk instanceof Float64Array) adoption.pushFloats(chunk);
        else adoption.pushInts(chunk);
        await breathe((0.5 * (i + 1)) / copies.length);
      }
      adoption.start(JSON.stringify(parts.info));
      while (!adoption.step()) await breathe(0.5 + 0.5 * adoption.fraction());
      return new Surface(adoption.finish());
    } finally {
      adoption.free();
    }
  }

  /** The built arrays (welded mesh, normals, adjacency, BVH), to send to `fromParts` elsewhere; transferable. */
  toParts(): SurfaceParts {
    const parts = this.raw.toParts();
    try {
      return { floats: parts.takeFloats(), ints: parts.takeInts(), info: this.info() };
    } finally {
      parts.free();
    }
  }

  info(): SurfaceInfo {
    return JSON.parse(this.raw.infoJson()) as SurfaceInfo;
  }

  mesh(): MeshArrays {
    return { positions: this.raw.positions(), normals: this.raw.normals(), indices: this.raw.indices() };
  }

  /** The surface point closest to `p`, with its smooth normal. */
  closestPoint(p: Vec3): SurfaceHit {
    const [x, y, z] = vec3Arg(p, "point");
    const r = this.raw.closestPoint(x, y, z);
    return { position: [r[0], r[1], r[2]], normal: [r[3], r[4], r[5]] };
  }

  /**
   * The first hit of the ray `origin + t · direction`, 0 < t ≤ `maxDistance`, either side of a
   * face, through the surface's BVH (what a click picks); null for a miss.
   */
  rayCast(origin: Vec3, direction: Vec3, maxDistance = Infinity): RayHit | null {
    const [ox, oy, oz] = vec3Arg(origin, "ray origin");
    const [dx, dy, dz] = vec3Arg(direction, "ray direction");
    const r = this.raw.rayCast(ox, oy, oz, dx, dy, dz, maxDistance);
    if (r.length === 0) return null;
    return { distance: r[0], position: [r[1], r[2], r[3]], normal: [r[4], r[5], r[6]] };
  }

  /**
   * Closest points of many: xyz per point in, `[x, y, z, nx, ny, nz]` per point out (no JSON,
   * one call); with `normals: false`, `[x, y, z]` per point (no smooth normal to read and blend).
   */
  closestPoints(
    points: Float64Array | ArrayLike<number>,
    { normals = true }: { normals?: boolean } = {},
  ): Float64Array {
    return this.raw.closestPoints(Float64Array.from(points), normals);
  }

  /**
   * The first hit of each ray `[ox, oy, oz, dx, dy, dz]` within `maxDistance` ray lengths:
   * `[distance, x, y, z]` per ray, NaN × 4 for a miss. Faces are hit from either side.
   */
  rayCasts(rays: Float64Array | ArrayLike<number>, maxDistance = Infinity): Float64Array {
    return this.raw.rayCasts(Float64Array.from(rays), maxDistance);
  }

  free(): void {
    this.raw.free();
  }
}
