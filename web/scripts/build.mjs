// `npm run build`: the package's files (dist/: modules, .d.ts, .wasm, the prebuilt element,
// the CLI) and the demo site (dist/site/).
import { buildSite, ensureBuilt, main } from "./toolchain.mjs";

main("build", () => {
  ensureBuilt();
  buildSite();
});
