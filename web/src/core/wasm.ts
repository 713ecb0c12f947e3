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
  ready ??= init(wasm === undefined ? undefined : { module_or_path: wasm }).then((exports) => {
    memory = exports.memory;
  });
  return ready;
}

/** Bytes of WASM memory in use (it grows, never shrinks): for memory checks. */
export function wasmMemoryBytes(): number {
  return memory?.buffer.byteLength ?? 0;
}
