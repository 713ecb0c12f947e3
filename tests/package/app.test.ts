// The host's vite app (tests/package/host/app), built from the installed tarball and served
// under a strict Content-Security-Policy: two <bloodstream-organ> elements and one three.js
// scene with the add-on on the host's own mesh bleed on click and send their events; a
// missing and a too-large model each show their error in their own element; the rest runs on.
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import { readdirSync, readFileSync } from "node:fs";
import { join } from "node:path";
import type { Page } from "playwright-core";
import type { Browser } from "../e2e/browser.js";
import { bloodPixels, type Region } from "../e2e/pixels.js";
import { CSP } from "./server.js";
import { launchWatched, organPoint, styleInjectionIsBlocked } from "./hostPage.js";

interface HostEvent {
  from: string;
  type: string;
  detail: Record<string, unknown>;
}

interface Host {
  events: HostEvent[];
  sceneReady: boolean;
  sceneError: string | null;
  view: { stats(): { balls: number } } | null;
  memory(): { wasm: number; shared: { contexts: number; geometries: number } };
  organ(id: string): {
    loaded: boolean;
    error: { message: string; kind: string; src: string | null } | null;
    sourceCount: number;
    stats(): { balls: number } | null;
  };
  sceneTarget: { x: number; y: number } | null;
}

declare global {
  interface Window {
    host: Host;
  }
}

let browser: Browser;
let page: Page;
const boxes: Record<string, Region> = {};
const events = (from: string, type?: string) =>
  page.evaluate(([from, type]) => window.host.events.filter((e) => e.from === from && (!type || e.type === type)), [
    from,
    type,
  ] as const);
const balls = (id: string) => page.evaluate((id) => window.host.organ(id).stats()?.balls ?? 0, id);

beforeAll(async () => {
  browser = await launchWatched({ width: 960, height: 720 });
  page = browser.page;
});

afterAll(async () => {
  await browser?.close();
});

describe("a host's vite app, under a strict CSP", () => {
  it("is served with the strict policy, which the page enforces", async () => {
    const response = await page.goto(`${inject("hostUrl")}app/dist/index.html`);
    expect(response?.headers()["content-security-policy"]).toBe(CSP);
    expect(await styleInjectionIsBlocked(browser)).toBe(true);
  });

  it("bundles one three.js and one bloodstream core: the host's, shared by all three entry points", () => {
    const assets = join(inject("host"), "app", "dist", "assets");
    const files = readdirSync(assets);
    // The surface worker is its own realm with its own copy of the glue (and the same .wasm).
    const worker = files.filter((f) => f.endsWith(".js") && f.startsWith("surfaceWorker"));
    expect(worker).toHaveLength(1);
    const js = files
      .filter((f) => f.endsWith(".js") && !worker.includes(f))
      .map((f) => readFileSync(join(assets, f), "utf8"));
    const count = (text: string) => js.reduce((n, source) => n + source.split(text).length - 1, 0);
    expect(count("Multiple instances of Three.js being imported")).toBe(1);
    expect(count('"./bloodstream_core_bg.js"')).toBe(1); // the glue's import object: one per copy
    expect(files.filter((f) => f.endsWith(".wasm"))).toHaveLength(1);
  });

  it("shows both organs with the units it read them in", async () => {
    await page.waitForFunction(() => window.host.organ("glb").loaded && window.host.organ("obj").loaded);
    const [glb] = await events("glb", "load");
    const [obj] = await events("obj", "load");
    expect(glb.detail).toMatchObject({ units: "m", unitsGuessed: true, triangles: 30726 });
    expect(obj.detail).toMatchObject({ units: "cm", unitsGuessed: true, metersPerUnit: 0.01, triangles: 4384 });
    const size = obj.detail.size as number[];
    expect(Math.hypot(...size)).toBeGreaterThan(0.02); // 6.4 cm across: an organ, not 6.4 m
    expect(Math.hypot(...size)).toBeLessThan(0.4);
    for (const id of ["glb", "obj", "scene"]) boxes[id] = (await page.locator(`#${id}`).boundingBox())!;
  });

  it("bleeds in each element where it is clicked, with a start event", async () => {
    const before = await browser.shot("host-0-before");
    for (const id of ["glb", "obj"]) {
      const at = await organPoint(page, id);
      expect(at, `a point on #${id}'s organ`).not.toBeNull();
      await page.mouse.click(at!.x, at!.y);
      await page.waitForFunction((id) => window.host.organ(id).sourceCount === 1, id);
    }
    for (const id of ["glb", "obj"]) {
      await page.waitForFunction((id) => (window.host.organ(id).stats()?.balls ?? 0) >= 12, id);
    }
    const after = await browser.shot("host-1-bleeding");
    for (const id of ["glb", "obj"]) {
      const blood = bloodPixels(after, [], { region: boxes[id], baseline: before });
      console.log(`#${id} blood pixels`, blood.count);
      expect(blood.count).toBeGreaterThan(20);
      const starts = await events(id, "start");
      expect(starts).toHaveLength(1);
      expect(starts[0].detail.source).toBe(0);
      expect((starts[0].detail.position as number[]).every(Number.isFinite)).toBe(true);
    }
  });

  it("sends a stop event with its reason, length and time", async () => {
    await page.waitForFunction(() => window.host.events.some((e) => e.from === "obj" && e.type === "stop"), null, {
      timeout: 180_000,
    });
    const [stop] = await events("obj", "stop");
    console.log("stop", stop.detail);
    expect(["minimum", "flat", "boundary", "overhang"]).toContain(stop.detail.reason);
    expect(stop.detail.length).toBeGreaterThan(0);
    expect(stop.detail.length).toBeLessThan(0.3);
    expect(stop.detail.time).toBeGreaterThan(0);
    expect(stop.detail.time).toBeLessThan(60);
  });

  it("bleeds on the host's own mesh (non-indexed, turned, scaled) through the add-on", async () => {
    await page.waitForFunction(() => window.host.sceneReady || window.host.sceneError !== null);
    expect(await page.evaluate(() => window.host.sceneError)).toBeNull();
    const before = await browser.shot("host-2-scene-before");
    const target = (await page.evaluate(() => window.host.sceneTarget))!;
    await page.mouse.click(Math.round(target.x), Math.round(target.y));
    await page.waitForFunction(() => (window.host.view?.stats().balls ?? 0) >= 60);
    const blood = bloodPixels(await browser.shot("host-3-scene-bleeding"), [target], {
      region: boxes.scene,
      baseline: before,
    });
    console.log("add-on blood pixels", blood);
    expect(blood.count).toBeGreaterThan(10);
    const starts = await events("scene", "start");
    expect(starts).toHaveLength(1);
  });

  it("shows a missing and a too-large model's errors in their own elements, as error events", async () => {
    await page.waitForFunction(() => window.host.organ("missing").error && window.host.organ("huge").error);
    const missing = await page.evaluate(() => window.host.organ("missing").error);
    const huge = await page.evaluate(() => window.host.organ("huge").error);
    expect(missing).toMatchObject({ kind: "io", src: "../../models/missing.glb" });
    expect(missing!.message).toMatch(/^could not load \.\.\/\.\.\/models\/missing\.glb: .*HTTP 404$/);
    expect(huge).toMatchObject({ kind: "limit" });
    expect(huge!.message).toMatch(/more than allowed here \(100000 bytes\)/);
    for (const [id, detail] of [
      ["missing", missing],
      ["huge", huge],
    ] as const) {
      expect(await page.locator(`#${id}`).locator(".error").textContent()).toBe(detail!.message);
      expect(await events(id, "error")).toEqual([{ from: id, type: "error", detail }]);
      expect(await page.evaluate((id) => window.host.organ(id).loaded, id)).toBe(false);
    }
    await browser.shot("host-4-errors");
    // The others keep working: a second cut bleeds.
    const before = await balls("glb");
    const at = (await organPoint(page, "glb"))!;
    await page.mouse.click(at.x, at.y); // where the first cut bled: beside it the CT liver may hang
    await page.waitForFunction(() => window.host.organ("glb").sourceCount === 2);
    await page.waitForFunction((n) => (window.host.organ("glb").stats()?.balls ?? 0) > n + 3, before, {
      timeout: 60_000,
    });
    expect(await events("glb", "start")).toHaveLength(2);
  });

  it("draws every element through one WebGL context (the host's scene has its own)", async () => {
    const memory = await page.evaluate(() => window.host.memory());
    expect(memory.shared.contexts).toBe(1);
    expect(await page.evaluate(() => window.liveWebglContexts())).toBe(2);
  });

  it("broke no CSP rule and logged nothing but the missing model's 404", async () => {
    expect(await page.evaluate(() => window.cspViolations)).toEqual([]);
    const url = `${inject("hostUrl")}models/missing.glb`;
    const unexpected = browser.problems.filter((p) => p.url !== url);
    expect(unexpected).toEqual([]);
    // The surface worker fetches the model: Chromium's "Failed to load resource" line goes to
    // the worker's console, not the page's; the 404 response is the page's to see.
    expect(browser.problems.map((p) => p.kind).sort()).toEqual(["http error"]);
  });
});
