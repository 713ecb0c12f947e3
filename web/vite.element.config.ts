import { defineConfig } from "vite";
import { fileURLToPath } from "node:url";

const here = (path: string) => fileURLToPath(new URL(path, import.meta.url));

// The prebuilt element, dist/bloodstream-organ.js: one ES module with the core, the add-on
// and the element inside, importing nothing but "three" (three's addons are bundled: they
// import only "three" themselves). The .wasm is a file beside it, found with
// `new URL(…, import.meta.url)`: never inlined (a data: URL would need a looser CSP).
export default defineConfig({
  root: here("."),
  base: "./",
  publicDir: false,
  logLevel: "warn",
  // The surface worker (a module worker from a file, beside the element; its .wasm is the same file).
  worker: {
    format: "es",
    rollupOptions: { output: { entryFileNames: "bloodstream-surface-worker.js", assetFileNames: "[name][extname]" } },
  },
  build: {
    outDir: here("../dist"),
    emptyOutDir: false,
    target: "es2022",
    assetsInlineLimit: 0,
    modulePreload: false,
    rollupOptions: {
      input: here("src/element/bundle.ts"),
      external: ["three"],
      preserveEntrySignatures: "strict",
      output: { format: "es", entryFileNames: "bloodstream-organ.js", assetFileNames: "[name][extname]" },
    },
  },
});
