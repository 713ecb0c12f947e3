import { defineConfig } from "vite";
import { fileURLToPath } from "node:url";

const here = (path: string) => fileURLToPath(new URL(path, import.meta.url));

// The demo lives in web/, static assets (the default organ) in public/.
export default defineConfig({
  root: here("."),
  publicDir: here("../public"),
  server: { host: "127.0.0.1" },
  preview: { host: "127.0.0.1" },
  build: { outDir: here("dist/site"), emptyOutDir: true, target: "es2022" },
});
