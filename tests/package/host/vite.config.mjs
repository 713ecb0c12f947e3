// The host's own vite build (run with bloodstream's vite: the host installs only the
// tarball and three). Relative paths, so the pages work from /app/dist/ of any server.
export default {
  root: "app",
  base: "./",
  logLevel: "warn",
  build: {
    outDir: "dist",
    emptyOutDir: true,
    target: "es2022",
    chunkSizeWarningLimit: 2048,
    rollupOptions: { input: { index: "app/index.html", cycles: "app/cycles.html" } },
  },
};
