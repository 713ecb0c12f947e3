import { Surface, type SurfaceOptions } from "./surface.js";
import { bloodstreamError } from "./errors.js";
import { raw } from "./wasm.js";
import { loadInWorker } from "./worker/load.js";
import type { LoadProgress } from "./worker/messages.js";

export type { LoadPhase, LoadProgress } from "./worker/messages.js";

/** Default `maxBytes`: a model file, and each of its buffers, may be this large. */
export const DEFAULT_MAX_BYTES = 256 * 1024 * 1024;

export interface FetchOptions extends SurfaceOptions {
  /** Bytes a model file, or one external buffer, may have (default 256 MiB). */
  maxBytes?: number;
  signal?: AbortSignal;
  /** Hears where the load is (phase and fraction), from the fetch's bytes to the built surface. */
  onProgress?: (progress: LoadProgress) => void;
  /**
   * Hears the model file's bytes once fetched (a checksum, a cache): from a load in the
   * worker they are handed back to the page, so the file is fetched once either way.
   */
  onBytes?: (bytes: Uint8Array<ArrayBuffer>) => void;
  /**
   * Build the surface in a module worker, keeping the page responsive (default true; used
   * where the page has Worker and no `resolve` is given, else the load runs in place).
   */
  worker?: boolean;
}

/** An external buffer a glTF names: `path` is decoded once, by the core, and checked. */
export interface ExternalBuffer {
  uri: string;
  path: string;
  byteLength: number;
}

/** The external buffer files of glTF bytes (none for GLB without them, STL, OBJ). Throws for a URI that may not be read. */
export function externalBuffers(bytes: Uint8Array): ExternalBuffer[] {
  return JSON.parse(raw.externalBuffersJson(bytes)) as ExternalBuffer[];
}

/**
 * Loads a model by URL in the browser. A `.gltf` has its external buffers
 * fetched first, since the WASM loader is synchronous: only files in the
 * model's folder or below it (no `..`, no absolute paths, no other schemes or
 * hosts), each no larger than `maxBytes` and read only up to its `byteLength`.
 */
export async function fetchSurface(url: string | URL, options: FetchOptions = {}): Promise<Surface> {
  const { maxBytes = DEFAULT_MAX_BYTES, signal, onProgress, onBytes, worker = true, ...surfaceOptions } = options;
  const model = new URL(url, globalThis.location?.href);
  if (worker && !surfaceOptions.resolve) {
    const { resolve: _, ...limits } = surfaceOptions;
    const built = await loadInWorker(model, { limits, maxBytes, signal, onProgress, onBytes });
    if (built) return built;
  }
  const progress = onProgress ? (fraction: number) => onProgress({ phase: "fetch", fraction }) : undefined;
  const bytes = await fetchBytes(model, maxBytes, signal, "refuse", progress);
  onBytes?.(bytes);
  const buffers = await fetchExternalBuffers(bytes, model, maxBytes, signal);
  const resolve = (path: string, byteLength: number) => buffers.get(path) ?? options.resolve?.(path, byteLength);
  onProgress?.({ phase: "build", fraction: 0 });
  const surface = Surface.fromBytes(bytes, { ...surfaceOptions, resolve });
  onProgress?.({ phase: "build", fraction: 1 });
  return surface;
}

/** The URL of `path` (decoded, relative) in the model's folder, encoded back segment by segment. */
export function bufferUrl(model: URL, path: string): URL {
  const folder = new URL(".", model);
  const url = new URL(path.split("/").map(encodeURIComponent).join("/"), folder);
  if (url.origin !== folder.origin || !url.pathname.startsWith(folder.pathname)) {
    throw bloodstreamError("invalid", `buffer "${path}" is outside the model's folder ${folder.href}`);
  }
  return url;
}

async function fetchExternalBuffers(
  bytes: Uint8Array,
  model: URL,
  maxBytes: number,
  signal?: AbortSignal,
): Promise<Map<string, Uint8Array>> {
  const wanted = externalBuffers(bytes);
  const tooLarge = wanted.find((b) => b.byteLength > maxBytes);
  if (tooLarge) {
    throw bloodstreamError(
      "limit",
      `buffer "${tooLarge.path}" declares ${tooLarge.byteLength} bytes, more than maxBytes (${maxBytes})`,
    );
  }
  const fetched = wanted.map(async (b) => {
    const bytes = await fetchBytes(bufferUrl(model, b.path), b.byteLength, signal, "cut");
    return [b.path, bytes] as const;
  });
  return new Map(await Promise.all(fetched));
}

/**
 * A response body of at most `limit` bytes. Past the limit it is refused
 * ("refuse", by its Content-Length when it has one) or read no further ("cut":
 * a buffer's bytes past its byteLength are never used).
 */
async function fetchBytes(
  url: URL,
  limit: number,
  signal?: AbortSignal,
  past: "refuse" | "cut" = "refuse",
  onFraction?: (fraction: number) => void,
): Promise<Uint8Array<ArrayBuffer>> {
  const response = await fetch(url, { signal });
  if (!response.ok) throw bloodstreamError("io", `could not fetch ${url.href}: HTTP ${response.status}`);
  const declared = Number(response.headers.get("content-length") ?? NaN);
  if (past === "refuse" && declared > limit) throw tooMany(url, `${declared} bytes`, limit);
  const reader = response.body?.getReader();
  if (!reader) return new Uint8Array(await response.arrayBuffer());
  const chunks: Uint8Array[] = [];
  let total = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    if (total + value.byteLength > limit) {
      await reader.cancel();
      if (past === "refuse") throw tooMany(url, `more than ${limit} bytes`, limit);
      chunks.push(value.subarray(0, limit - total));
      total = limit;
      break;
    }
    total += value.byteLength;
    chunks.push(value);
    onFraction?.(declared > 0 ? Math.min(1, total / declared) : NaN);
  }
  onFraction?.(1);
  const out = new Uint8Array(total);
  let at = 0;
  for (const chunk of chunks) {
    out.set(chunk, at);
    at += chunk.byteLength;
  }
  return out;
}

function tooMany(url: URL, size: string, limit: number): Error {
  return bloodstreamError("limit", `${url.href} has ${size}, more than allowed here (${limit} bytes)`);
}
