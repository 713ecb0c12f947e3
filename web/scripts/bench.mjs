// `npm run bench`: vitest's bench mode, so compared cases run side by side in one process.
import { join } from "node:path";
import { ROOT, ensureBuilt, npmBin, run } from "./toolchain.mjs";

ensureBuilt();
run(npmBin("vitest"), ["bench", "--run", "--config", join(ROOT, "tests", "vitest.config.ts")]);
