// `npm run bench`: vitest's bench mode, so compared cases run side by side in one process.
import { join } from "node:path";
import { ROOT, ensureBuilt, main, npmBin, run } from "./toolchain.mjs";

main("npm run bench", () => {
  ensureBuilt();
  run(npmBin("vitest"), ["bench", "--run", "--config", join(ROOT, "tests", "vitest.config.ts")]);
});
