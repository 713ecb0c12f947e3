// The built demo site (dist/site, `npm run build`) from a folder deep inside a server, as a
// host would put it: every path in it is relative, so it loads there; a copy whose files
// are missing says so instead of "loading…" for ever.
import { afterAll, beforeAll, describe, expect, it } from "vitest";
import { cpSync, existsSync, mkdtempSync, readdirSync, rmSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { launch, type Browser } from "./browser.js";
import { serve, type StaticServer } from "../package/server.js";

const SITE = fileURLToPath(new URL("../../dist/site/", import.meta.url));

let folder: string;
let server: StaticServer;
let browser: Browser;

/** A copy of the site at /a/b/NAME/, less the files named by `drop`. */
function place(name: string, drop: (file: string) => boolean): string {
  const dir = join(folder, "a", "b", name);
  cpSync(SITE, dir, { recursive: true });
  let dropped = 0;
  for (const sub of ["", "assets"]) {
    for (const file of readdirSync(join(dir, sub))) {
      if (drop(file)) {
        rmSync(join(dir, sub, file));
        dropped++;
      }
    }
  }
  if (name !== "whole" && dropped === 0) throw new Error(`nothing dropped from the ${name} copy`);
  return `${server.url}a/b/${name}/index.html`;
}

beforeAll(async () => {
  if (!existsSync(join(SITE, "index.html"))) throw new Error("the demo site is not built: run `npm run build` first");
  folder = mkdtempSync(join(tmpdir(), "bloodstream-site-"));
  server = await serve(folder, { csp: false });
  browser = await launch();
});

afterAll(async () => {
  await browser?.close();
  await server?.close();
  rmSync(folder, { recursive: true, force: true });
});

const status = () => browser.page.locator("#status").textContent();
const error = () => browser.page.locator("#error span").textContent();

describe("the built demo site", () => {
  it("works from a folder deep inside a server", async () => {
    await browser.page.goto(place("whole", () => false));
    await browser.page.waitForFunction(() => window.bloodstream?.ready === true);
    expect(server.requests.filter((r) => r.status !== 200)).toEqual([]);
    expect(server.requests.every((r) => r.path.startsWith("/a/b/whole/"))).toBe(true);
  });

  it("says so when the organ is missing, instead of loading for ever", async () => {
    await browser.page.goto(place("no-organ", (f) => f === "organ.glb"));
    await browser.page.waitForFunction(() => !document.getElementById("error")!.hidden, null, { timeout: 60_000 });
    expect(await error()).toMatch(
      /^could not load organ\.glb: could not fetch .*\/a\/b\/no-organ\/organ\.glb: HTTP 404/,
    );
    expect(await status()).toBe("no organ: open a model");
  });

  it("says so when the WASM core is missing", async () => {
    await browser.page.goto(place("no-wasm", (f) => f.endsWith(".wasm")));
    await browser.page.waitForFunction(() => !document.getElementById("error")!.hidden, null, { timeout: 60_000 });
    expect(await error()).toMatch(/^could not load the WASM core/);
    expect(await status()).toBe("not loaded");
  });
});
