import { defineConfig } from "vitest/config";
import { fileURLToPath } from "node:url";

// The figures `npm run bench` records for the core (web/scripts/bench.mjs runs this after the
// native bench): each *.figures.ts measures side by side in one process and records its
// section of bench/results.json. Not part of `npm test`: nothing here asserts a time.
export default defineConfig({
  root: fileURLToPath(new URL("../..", import.meta.url)),
  test: {
    include: ["tests/bench/*.figures.ts"],
    environment: "node",
    fileParallelism: false,
    testTimeout: 600_000,
    hookTimeout: 600_000,
  },
});
