// `npm start`: build what is missing, then serve the demo on 127.0.0.1.
import { ensureBuilt, run, npmBin, ROOT } from "./toolchain.mjs";
import { join } from "node:path";

ensureBuilt();
const port = process.env.PORT ?? "5173";
run(npmBin("vite"), ["--config", join(ROOT, "web", "vite.config.ts"), "--host", "127.0.0.1", "--port", port]);
