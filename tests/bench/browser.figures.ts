// The "browser" figures of `npm run bench`: the built site (dist/site) in headless Chromium
// (software WebGL), served on 127.0.0.1. One run, side by side:
//   fpsNoBleed / fpsFiveBleeds: the demo's frames per second (requestAnimationFrame count over
//     a window) with no cut, then with 5 cuts bleeding; ratio = five / none.
//   timeToFirstBloodMs: from a click on the organ to the first frame that has blood.
//   longestTaskMs: the longest main-thread task (PerformanceObserver "longtask", over 50 ms;
//     0 when there is none) while <bloodstream-organ> loads the 1M-triangle bench organ
//     through the surface worker (longestLoadTaskMs: from setting src to its load event), and
//     while 5 cuts bleed (longestBleedTaskMs); longestTaskMs is the larger. The software
//     renderer's own frames are long tasks too (longestFirstDrawTaskMs: drawing the 1M organ).
// Nothing here asserts a time: it records what it measured.
import { createReadStream, existsSync, statSync } from "node:fs";
import { createServer, type Server } from "node:http";
import { extname, join, normalize } from "node:path";
import { fileURLToPath } from "node:url";
import { afterAll, beforeAll, describe, expect, it } from "vitest";
import type { Page } from "playwright-core";
import { launch, type Browser } from "../e2e/browser.js";
import { recordResults } from "./results.js";
import type { BloodstreamOrgan } from "../../web/src/element/BloodstreamOrgan.js";

const ROOT = fileURLToPath(new URL("../..", import.meta.url));
const SITE = join(ROOT, "dist", "site");
const SPHERE = join(ROOT, "tests", "output", "bench", "sphere-1m.glb");
const FPS_WINDOW_MS = 5000;
const TYPES: Record<string, string> = {
  ".html": "text/html",
  ".js": "text/javascript",
  ".wasm": "application/wasm",
  ".glb": "model/gltf-binary",
  ".css": "text/css",
  ".json": "application/json",
};

/** dist/site, and the bench organ at /bench/sphere-1m.glb; nothing outside them. */
function serve(): Promise<{ server: Server; base: string }> {
  const server = createServer((request, response) => {
    const path = decodeURIComponent(new URL(request.url ?? "/", "http://x").pathname);
    const file = path === "/bench/sphere-1m.glb" ? SPHERE : join(SITE, normalize(path === "/" ? "/index.html" : path));
    if (!file.startsWith(SITE) && file !== SPHERE) return void response.writeHead(403).end();
    if (!existsSync(file) || !statSync(file).isFile()) return void response.writeHead(404).end();
    response.writeHead(200, {
      "content-type": TYPES[extname(file)] ?? "application/octet-stream",
      "content-length": statSync(file).size,
    });
    createReadStream(file).pipe(response);
  });
  return new Promise((resolve) =>
    server.listen(0, "127.0.0.1", () => {
      const address = server.address();
      const port = typeof address === "object" && address ? address.port : 0;
      resolve({ server, base: `http://127.0.0.1:${port}/` });
    }),
  );
}

/** Starts recording long tasks in the page (window.longTasks: durations, ms). */
async function watchLongTasks(page: Page): Promise<void> {
  await page.evaluate(() => {
    const w = window as unknown as { longTasks: [number, number][] };
    w.longTasks = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) w.longTasks.push([e.startTime, e.duration]);
    }).observe({ type: "longtask" });
  });
}

/** The longest task recorded that started in [from, to) (page clock, ms); 0 when none. */
async function longestTask(page: Page, from = 0, to = Infinity): Promise<number> {
  await page.evaluate(() => new Promise((r) => setTimeout(r, 300)));
  const tasks = await page.evaluate(() => (window as unknown as { longTasks: [number, number][] }).longTasks);
  return Math.max(0, ...tasks.filter(([start]) => start >= from && start < to).map(([, duration]) => duration));
}

/** Frames per second over `ms` of wall time, counted with requestAnimationFrame. */
function fps(page: Page, ms: number): Promise<number> {
  return page.evaluate(
    (ms) =>
      new Promise<number>((resolve) => {
        let frames = 0;
        const start = performance.now();
        const tick = (now: number) => {
          frames++;
          if (now - start < ms) requestAnimationFrame(tick);
          else resolve((frames - 1) / ((now - start) / 1000));
        };
        requestAnimationFrame(tick);
      }),
    ms,
  );
}

let site: { server: Server; base: string };
let browser: Browser;

beforeAll(async () => {
  expect(existsSync(join(SITE, "index.html")), "build the site first (npm run build)").toBe(true);
  site = await serve();
  browser = await launch();
});

afterAll(async () => {
  await browser?.close();
  site?.server.close();
});

describe("browser figures", () => {
  it("records frames per second with none and five bleeds, time to first blood and long tasks", async () => {
    const page = browser.page;
    await page.goto(`${site.base}index.html`);
    await page.waitForFunction(() => window.bloodstream?.ready === true, null, { timeout: 120_000 });
    const center = (await page.evaluate(() => window.bloodstream!.organScreenCenter()))!;
    const box = (await page.evaluate(() => window.bloodstream!.organScreenBox()))!;
    expect(center).not.toBeNull();
    const fpsNoBleed = await fps(page, FPS_WINDOW_MS);

    // Time to first blood: the click is dispatched from the page, so the clock starts with it.
    const timeToFirstBloodMs = await page.evaluate(
      ({ x, y }) =>
        new Promise<number>((resolve) => {
          const start = performance.now();
          const canvas = document.querySelector("#view canvas")!;
          const at = { clientX: x, clientY: y, bubbles: true, button: 0, pointerId: 1, isPrimary: true };
          canvas.dispatchEvent(new PointerEvent("pointerdown", at));
          canvas.dispatchEvent(new PointerEvent("pointerup", at));
          canvas.dispatchEvent(new MouseEvent("click", at));
          const check = () => {
            if (window.bloodstream!.stats().balls > 0) resolve(performance.now() - start);
            else requestAnimationFrame(check);
          };
          requestAnimationFrame(check);
        }),
      center,
    );
    let sources = await page.evaluate(() => window.bloodstream!.sourceCount());
    if (sources === 0) {
      await page.mouse.click(center.x, center.y);
      await page.waitForFunction(() => window.bloodstream!.sourceCount() === 1, null, { timeout: 30_000 });
    }
    // Four more cuts around the first, inside the organ's screen box, wherever they hit it.
    const w = box.right - box.left;
    const h = box.bottom - box.top;
    const spots = [-0.18, 0.18].flatMap((dx) =>
      [-0.15, 0.12].map((dy) => ({ x: center.x + dx * w, y: center.y + dy * h })),
    );
    for (const spot of spots) {
      if (await page.evaluate(({ x, y }) => window.bloodstream!.hits(x, y), spot))
        await page.mouse.click(spot.x, spot.y);
    }
    sources = await page.evaluate(() => window.bloodstream!.sourceCount());
    await watchLongTasks(page);
    const fpsFiveBleeds = await fps(page, FPS_WINDOW_MS);
    const longestBleedTaskMs = await longestTask(page);
    const moving = await page.evaluate(() => window.bloodstream!.stats().moving);

    // The 1M-triangle organ through <bloodstream-organ> (the surface worker), long tasks meanwhile.
    await page.goto(`${site.base}element.html`);
    await page.waitForFunction(() => (document.getElementById("organ") as BloodstreamOrgan)?.loaded === true, null, {
      timeout: 120_000,
    });
    await watchLongTasks(page);
    // The load: from setting src to the element's load event (fetch, worker build, adoption,
    // tissue geometry). Its first frames after it are the renderer drawing 1M triangles.
    const load = await page.evaluate(
      () =>
        new Promise<{ start: number; end: number }>((resolve) => {
          const organ = document.getElementById("organ") as BloodstreamOrgan;
          const start = performance.now();
          organ.addEventListener("load", () => resolve({ start, end: performance.now() }), { once: true });
          organ.src = "bench/sphere-1m.glb";
        }),
    );
    await page.waitForTimeout(3000);
    const loadMs = load.end - load.start;
    const longestLoadTaskMs = await longestTask(page, load.start, load.end);
    const longestFirstDrawTaskMs = await longestTask(page, load.end);
    const triangles = await page.evaluate(() => (document.getElementById("organ") as BloodstreamOrgan).info?.triangles);

    const figures = {
      fpsNoBleed: round(fpsNoBleed),
      fpsFiveBleeds: round(fpsFiveBleeds),
      ratio: round(fpsFiveBleeds / fpsNoBleed, 3),
      bleeds: sources,
      movingFronts: moving,
      longestTaskMs: round(Math.max(longestLoadTaskMs, longestBleedTaskMs)),
      longestLoadTaskMs: round(longestLoadTaskMs),
      longestFirstDrawTaskMs: round(longestFirstDrawTaskMs),
      longestBleedTaskMs: round(longestBleedTaskMs),
      loadTriangles: triangles,
      loadMs: round(loadMs),
      timeToFirstBloodMs: round(timeToFirstBloodMs),
      renderer: "SwiftShader (software WebGL), headless Chromium",
    };
    console.log(figures);
    recordResults("browser", figures);
    expect(sources).toBeGreaterThanOrEqual(1);
  });
});

function round(x: number, digits = 1): number {
  const k = 10 ** digits;
  return Math.round(x * k) / k;
}
