// `npm run shots`: renders the look's screenshots of the demo in headless Chromium into
// tests/output/shots/ (the organ before a cut, a fresh cut at 5 s, the rivulet at 30 s, a
// pool, a drip, old blood after minutes of ageing, the turned organ, the stain after a
// reset). They are made, and checked, by the look's end-to-end test
// (tests/e2e/look.test.ts): one scenario for the pictures and for what is asserted on them.
import { existsSync, readdirSync } from "node:fs";
import { join } from "node:path";
import { ROOT, ensureBuilt, npmBin, run } from "./toolchain.mjs";

ensureBuilt();
const config = join(ROOT, "tests", "e2e", "vitest.config.ts");
const folder = join(ROOT, "tests", "output", "shots");
try {
  run(npmBin("vitest"), ["run", "--config", config, join(ROOT, "tests", "e2e", "look.test.ts")]);
} finally {
  // What was rendered, also when a check failed (look at them to see why).
  for (const name of existsSync(folder) ? readdirSync(folder).sort() : [])
    console.log(join("tests", "output", "shots", name));
}
