// Node entry (`bloodstream` in node, or `bloodstream/node`): everything of the browser entry,
// with an initCore that reads the .wasm shipped beside this module from disk (node's fetch
// does not read file: URLs).
import { readFile } from "node:fs/promises";
import { initCore as initWith } from "./wasm.js";

export * from "./index.js";

const WASM = new URL("../wasm/pkg/bloodstream_core_bg.wasm", import.meta.url);

/** Loads the WASM core once: the given bytes, Response or URL (file: URLs read from disk), else the shipped .wasm. */
export async function initCore(wasm?: BufferSource | URL | Response): Promise<void> {
  const source = wasm ?? WASM;
  await initWith(source instanceof URL && source.protocol === "file:" ? await readFile(source) : source);
}

/** The same as `initCore()` (kept for callers from before initCore read the file itself). */
export function initNode(): Promise<void> {
  return initCore();
}
