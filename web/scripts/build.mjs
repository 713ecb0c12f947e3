import { ensureBuilt, main } from "./toolchain.mjs";

main("build", ensureBuilt);
