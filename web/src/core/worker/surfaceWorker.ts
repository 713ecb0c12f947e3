// The surface worker: fetches a model, builds its Surface in this worker's own WASM
// instance (the part of a load that cannot be cut short) and sends the built arrays to
// the page, which adopts them with a copy, with the mesh to draw (so the page does not
// copy it out of its own WASM memory in one long task). A module worker from a file: no blob or data
// URL, so a strict CSP (worker-src 'self') holds.
import { errorMessage, isBloodstreamError } from "../errors.js";
import { fetchSurface } from "../fetch.js";
import { initCore } from "../wasm.js";
import type { FromWorker, ToWorker } from "./messages.js";

interface WorkerScope {
  onmessage: ((event: MessageEvent<ToWorker>) => void) | null;
  postMessage(message: FromWorker, transfer?: Transferable[]): void;
}

const scope = self as unknown as WorkerScope;

scope.onmessage = ({ data }) => void load(data);

async function load({ url, limits, maxBytes }: ToWorker): Promise<void> {
  try {
    await initCore();
  } catch (e) {
    scope.postMessage({ type: "unavailable", message: errorMessage(e) });
    return;
  }
  try {
    const onProgress = (progress: FromWorker & { type: "progress" }) => scope.postMessage(progress);
    let bytes: Uint8Array<ArrayBuffer> | null = null;
    const surface = await fetchSurface(url, {
      ...limits,
      maxBytes,
      worker: false,
      onProgress: (progress) => onProgress({ type: "progress", progress }),
      onBytes: (fetched) => (bytes = fetched),
    });
    const parts = surface.toParts();
    const mesh = surface.mesh();
    surface.free();
    const transfer = [
      parts.floats.buffer,
      parts.ints.buffer,
      mesh.positions.buffer,
      mesh.normals.buffer,
      mesh.indices.buffer,
    ];
    // (TypeScript cannot see the callback above assign it.)
    const sent = bytes as Uint8Array<ArrayBuffer> | null;
    if (sent) transfer.push(sent.buffer);
    scope.postMessage({ type: "built", parts, mesh, bytes: sent }, transfer);
  } catch (e) {
    const kind = isBloodstreamError(e) ? e.kind : "io";
    scope.postMessage({ type: "error", kind, message: errorMessage(e) });
  }
}
