// Node entry: reads the .wasm from disk (no fetch of file: URLs in node).
import { readFile } from "node:fs/promises";
import { initCore } from "./wasm.js";

export * from "./index.js";

export async function initNode(): Promise<void> {
  const bytes = await readFile(new URL("../wasm/pkg/bloodstream_core_bg.wasm", import.meta.url));
  await initCore(bytes);
}
