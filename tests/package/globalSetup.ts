// Makes the host project once for every package test, serves it (with a strict CSP) on
// 127.0.0.1, and removes it afterwards. Tests read inject("host") and inject("hostUrl").
import { existsSync, rmSync } from "node:fs";
import { dirname, join } from "node:path";
import type { TestProject } from "vitest/node";
import { buildHostApp, makeHost, ROOT } from "./hostProject.js";
import { serve, type StaticServer } from "./server.js";

declare module "vitest" {
  export interface ProvidedContext {
    host: string;
    hostUrl: string;
  }
}

let server: StaticServer | undefined;
let host: string | undefined;

export async function setup(project: TestProject): Promise<void> {
  if (!existsSync(join(ROOT, "dist", "bloodstream-organ.js"))) {
    throw new Error("the package is not built: run `npm run build` first");
  }
  host = makeHost();
  buildHostApp(host);
  server = await serve(host);
  project.provide("host", host);
  project.provide("hostUrl", server.url);
}

export async function teardown(): Promise<void> {
  await server?.close();
  if (host) rmSync(dirname(host), { recursive: true, force: true });
}
