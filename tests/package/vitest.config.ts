import { defineConfig } from "vitest/config";
import { fileURLToPath } from "node:url";

// The package as a host gets it: packed, installed into a project outside the repository,
// used from node by package name and from a vite app and a plain page in headless Chromium
// under a strict Content-Security-Policy. The global setup makes and serves that project.
export default defineConfig({
  root: fileURLToPath(new URL("../..", import.meta.url)),
  test: {
    include: ["tests/package/**/*.test.ts"],
    globalSetup: ["tests/package/globalSetup.ts"],
    environment: "node",
    fileParallelism: false,
    testTimeout: 300_000,
    hookTimeout: 300_000,
  },
});
