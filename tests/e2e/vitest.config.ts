import { defineConfig } from "vitest/config";
import { fileURLToPath } from "node:url";

// End-to-end: the demo in headless Chromium (software WebGL). The global setup serves the
// page with the demo's own vite config on 127.0.0.1 and a free port.
export default defineConfig({
  root: fileURLToPath(new URL("../..", import.meta.url)),
  test: {
    include: ["tests/e2e/**/*.test.ts"],
    globalSetup: ["tests/e2e/globalSetup.ts"],
    environment: "node",
    fileParallelism: false,
    testTimeout: 360_000,
    hookTimeout: 180_000,
  },
});
