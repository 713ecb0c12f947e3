// `npm start`: build what is missing, then serve the demo on 127.0.0.1.
import { join } from "node:path";
import { ROOT, ensureBuilt, main, npmBin, run } from "./toolchain.mjs";

main("npm start", () => {
  ensureBuilt();
  const port = process.env.PORT ?? "5173";
  run(npmBin("vite"), ["--config", join(ROOT, "web", "vite.config.ts"), "--host", "127.0.0.1", "--port", port]);
});
