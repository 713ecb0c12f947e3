import { defineConfig } from "vite";
import { fileURLToPath } from "node:url";

const here = (path: string) => fileURLToPath(new URL(path, import.meta.url));

// The pages live in web/ (the demo, index.html, and the element example, element.html),
// static assets (the default organ) in public/. A multi-page app: a missing file is a
// 404, not the demo page served in its place. The built site (dist/site) uses relative
// paths only, so it works from any folder of any static server.
export default defineConfig({
  root: here("."),
  base: "./",
  publicDir: here("../public"),
  appType: "mpa",
  server: { host: "127.0.0.1" },
  preview: { host: "127.0.0.1" },
  worker: { format: "es" }, // the surface worker is a module worker
  build: {
    outDir: here("../dist/site"),
    emptyOutDir: true,
    target: "es2022",
    chunkSizeWarningLimit: 1024, // three.js is most of it
    rollupOptions: { input: { main: here("index.html"), element: here("element.html") } },
  },
});
