import { defineConfig } from "vitest/config";
import { fileURLToPath } from "node:url";

// Unit tests (node, no browser, no WebGL). The end-to-end tests (tests/e2e/) and the package
// tests (tests/package/) have their own configs.
export default defineConfig({
  root: fileURLToPath(new URL("..", import.meta.url)),
  test: {
    include: ["tests/**/*.test.ts"],
    exclude: ["tests/e2e/**", "tests/package/**", "**/node_modules/**"],
    environment: "node",
    // A limit for a hang, not a measure of speed (that is `npm run bench`): tests that spawn
    // the CLI took 30 s a file on a slow host, past vitest's 5 s default.
    testTimeout: 60_000,
    hookTimeout: 60_000,
  },
});
