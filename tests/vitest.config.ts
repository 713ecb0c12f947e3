import { defineConfig } from "vitest/config";
import { fileURLToPath } from "node:url";

// Unit tests (node, no browser, no WebGL). The end-to-end test has its own config in tests/e2e/.
export default defineConfig({
  root: fileURLToPath(new URL("..", import.meta.url)),
  test: {
    include: ["tests/**/*.test.ts"],
    exclude: ["tests/e2e/**", "**/node_modules/**"],
    environment: "node",
  },
});
