// The page's side of a load in the surface worker: start it, relay its progress, adopt
// the built surface, and keep the mesh the worker made for drawing it (`takeWorkerMesh`). Resolves null where no worker can run it (no Worker, as in node; the
// worker could not start or load its WASM): the caller then loads in place.
import { bloodstreamError } from "../errors.js";
import { Surface, type MeshArrays, type SurfaceLimits } from "../surface.js";
import type { FromWorker, LoadProgress, ToWorker } from "./messages.js";

export interface WorkerLoad {
  limits: SurfaceLimits;
  maxBytes: number;
  signal?: AbortSignal;
  onProgress?: (progress: LoadProgress) => void;
  /** Hears the model file's bytes, handed back by the worker. */
  onBytes?: (bytes: Uint8Array<ArrayBuffer>) => void;
}

/** The drawn mesh the worker sent with each surface it built (taken once). */
const workerMeshes = new WeakMap<Surface, MeshArrays>();

/** `surface.mesh()` as the worker made it, if `surface` came from the worker (once; null after, or for others). */
export function takeWorkerMesh(surface: Surface): MeshArrays | null {
  const mesh = workerMeshes.get(surface) ?? null;
  workerMeshes.delete(surface);
  return mesh;
}

export function loadInWorker(url: URL, load: WorkerLoad): Promise<Surface | null> {
  if (typeof Worker === "undefined") return Promise.resolve(null);
  let worker: Worker;
  try {
    worker = new Worker(new URL("./surfaceWorker.js", import.meta.url), { type: "module" });
  } catch {
    return Promise.resolve(null);
  }
  const { signal, onProgress, onBytes } = load;
  return new Promise((resolve, reject) => {
    const finish = () => {
      worker.terminate();
      signal?.removeEventListener("abort", abort);
    };
    const abort = () => {
      finish();
      reject(signal?.reason ?? new DOMException("the load was aborted", "AbortError"));
    };
    if (signal?.aborted) return abort();
    signal?.addEventListener("abort", abort, { once: true });
    worker.onerror = (event) => {
      event.preventDefault();
      finish();
      resolve(null);
    };
    worker.onmessage = ({ data }: MessageEvent<FromWorker>) => {
      if (data.type === "progress") return onProgress?.(data.progress);
      finish();
      if (data.type === "unavailable") return resolve(null);
      if (data.type === "error") return reject(bloodstreamError(data.kind, data.message));
      if (data.bytes) onBytes?.(data.bytes);
      onProgress?.({ phase: "adopt", fraction: 0 });
      const onFraction = (fraction: number) => onProgress?.({ phase: "adopt", fraction });
      const { mesh } = data;
      Surface.fromPartsInSteps(data.parts, { onFraction, signal }).then((surface) => {
        workerMeshes.set(surface, mesh);
        resolve(surface);
      }, reject);
    };
    const message: ToWorker = { url: url.href, limits: load.limits, maxBytes: load.maxBytes };
    worker.postMessage(message);
  });
}
