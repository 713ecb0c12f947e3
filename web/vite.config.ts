import { defineConfig } from "vite";
import { fileURLToPath } from "node:url";

const here = (path: string) => fileURLToPath(new URL(path, import.meta.url));

// The pages live in web/ (the demo, index.html, and the widget example, widget.html),
// static assets (the default organ) in public/. A multi-page app: a missing file is a
// 404, not the demo page served in its place.
export default defineConfig({
  root: here("."),
  publicDir: here("../public"),
  appType: "mpa",
  server: { host: "127.0.0.1" },
  preview: { host: "127.0.0.1" },
  build: {
    outDir: here("dist/site"),
    emptyOutDir: true,
    target: "es2022",
    rollupOptions: { input: { main: here("index.html"), widget: here("widget.html") } },
  },
});
