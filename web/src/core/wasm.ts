// The only TypeScript file that touches the wasm-bindgen glue directly.
import init, * as raw from "../wasm/pkg/bloodstream_core.js";

export { raw };

let ready: Promise<void> | undefined;
let memory: WebAssembly.Memory | undefined;

/**
 * Loads the WASM core once. In the browser it fetches the `.wasm` next to the
 * glue; in node pass the bytes (see `./node.ts`).
 */
export function initCore(wasm?: BufferSource | URL | Response): Promise<void> {
  ready ??= start(wasm).then((exports) => {
    memory = exports.memory;
  });
  return ready;
}

/**
 * Bytes are compiled here (off the main thread) and instantiated by `initSync`: the
 * glue's own path tests `typeof Response` and `Request` first, which in node loads its
 * whole fetch implementation (some 25 ms of a cold start).
 */
async function start(wasm?: BufferSource | URL | Response): Promise<raw.InitOutput> {
  if (wasm instanceof ArrayBuffer || ArrayBuffer.isView(wasm)) {
    return raw.initSync({ module: await WebAssembly.compile(wasm) });
  }
  return init(wasm === undefined ? undefined : { module_or_path: wasm });
}

/** Bytes of WASM memory in use (it grows, never shrinks): for memory checks. */
export function wasmMemoryBytes(): number {
  return memory?.buffer.byteLength ?? 0;
}
