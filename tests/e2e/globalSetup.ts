// Starts the demo's vite dev server (web/vite.config.ts) on 127.0.0.1 and a free port for
// the end-to-end tests, and stops it after them. Tests read the address with inject("baseUrl").
import { createServer as createNetServer } from "node:net";
import { existsSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { createServer, type ViteDevServer } from "vite";
import type { TestProject } from "vitest/node";

declare module "vitest" {
  export interface ProvidedContext {
    baseUrl: string;
  }
}

const ROOT = fileURLToPath(new URL("../..", import.meta.url));

function freePort(): Promise<number> {
  return new Promise((resolve, reject) => {
    const server = createNetServer();
    server.unref();
    server.on("error", reject);
    server.listen(0, "127.0.0.1", () => {
      const address = server.address();
      const port = typeof address === "object" && address ? address.port : 0;
      server.close(() => resolve(port));
    });
  });
}

let server: ViteDevServer | undefined;

export async function setup(project: TestProject): Promise<void> {
  if (!existsSync(`${ROOT}web/src/wasm/pkg/bloodstream_core_bg.wasm`)) {
    throw new Error("the WASM core is not built: run `npm run build` first");
  }
  const port = await freePort();
  server = await createServer({
    configFile: `${ROOT}web/vite.config.ts`,
    server: { host: "127.0.0.1", port, strictPort: true },
    clearScreen: false,
    logLevel: "warn",
  });
  await server.listen();
  project.provide("baseUrl", `http://127.0.0.1:${port}/`);
}

export async function teardown(): Promise<void> {
  await server?.close();
  server = undefined;
}
