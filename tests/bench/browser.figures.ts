// The "browser" figures of `npm run bench`: the built site (dist/site) in headless Chromium
// (software WebGL), served on 127.0.0.1. One run, side by side:
//   fpsNoBleed / fpsFiveBleeds: the demo's frames per second (requestAnimationFrame count over
//     a window) with no cut, then with 5 cuts bleeding; ratio = five / none.
//   timeToFirstBloodMs: from a click on the organ to the first frame that has blood.
//   pickMs: a pick (click or pointer move) on the 1M-triangle organ, in the page.
//   longestTaskMs: the longest main-thread task (PerformanceObserver "longtask", over 50 ms;
//     0 when there is none) while <bloodstream-organ> loads the 1M-triangle bench organ
//     through the surface worker (longestLoadTaskMs: from setting src to its load event), and
//     while 5 cuts bleed (longestBleedTaskMs); longestTaskMs is the larger. Each is split into
//     frame tasks (holding an animation frame: drawing, which under SwiftShader includes the
//     software GPU work) and script tasks (ours: load steps, messages): ...FrameTaskMs and
//     ...ScriptTaskMs. The software renderer's first frames of the 1M organ are long tasks
//     too (longestFirstDrawTaskMs).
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

/**
 * Starts recording long tasks in the page (window.longTasks: start, duration, ms) and the
 * start of every animation frame callback (window.frameTimes): a long task holding one is
 * a frame (drawing: three.js and, under SwiftShader, the software GPU work it waits on);
 * one without is script (a load step, a message, the simulation's own work).
 */
async function watchLongTasks(page: Page): Promise<void> {
  await page.evaluate(() => {
    const w = window as unknown as { longTasks: [number, number][]; frameTimes: number[] };
    w.longTasks = [];
    w.frameTimes = [];
    new PerformanceObserver((list) => {
      for (const e of list.getEntries()) w.longTasks.push([e.startTime, e.duration]);
    }).observe({ type: "longtask" });
    // The frame's start (rAF's argument: before any of its callbacks ran) and when this
    // callback runs: the argument alone can lie before the task that runs the frame (a
    // frame that waited for a long one before it), and that task would count as script.
    const tick = (frameStart: number) => {
      w.frameTimes.push(frameStart, performance.now());
      requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
}

interface LongTasks {
  /** The longest task of all; 0 when none. */
  all: number;
  /** The longest that held an animation frame (drawing). */
  frame: number;
  /** The longest that held none (script: loading steps, messages). */
  script: number;
  count: number;
}

/** The long tasks recorded that started in [from, to) (page clock, ms), frames and script apart. */
async function longTasks(page: Page, from = 0, to = Infinity): Promise<LongTasks> {
  await page.evaluate(() => new Promise((r) => setTimeout(r, 300)));
  const { tasks, frames } = await page.evaluate(() => {
    const w = window as unknown as { longTasks: [number, number][]; frameTimes: number[] };
    return { tasks: w.longTasks, frames: w.frameTimes };
  });
  const within = tasks.filter(([start]) => start >= from && start < to);
  // Long task times are coarse (whole ms): a frame that started up to 2 ms before the task counts.
  const isFrame = ([start, duration]: [number, number]) => frames.some((t) => t >= start - 2 && t <= start + duration);
  const longest = (list: [number, number][]) => Math.max(0, ...list.map(([, duration]) => duration));
  return {
    all: longest(within),
    frame: longest(within.filter(isFrame)),
    script: longest(within.filter((t) => !isFrame(t))),
    count: within.length,
  };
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
    // Four more cuts around the first, wherever a point of the organ's screen box hits it and
    // no panel (the HUD, the GUI) lies over the canvas there.
    const w = box.right - box.left;
    const h = box.bottom - box.top;
    const spots = [-0.3, -0.15, 0.15, 0.3].flatMap((dy) =>
      [-0.3, -0.15, 0.15, 0.3].map((dx) => ({ x: center.x + dx * w, y: center.y + dy * h })),
    );
    for (const spot of spots) {
      if (sources >= 5) break;
      const open = await page.evaluate(({ x, y }) => window.bloodstream!.cuttable(x, y), spot);
      if (!open) continue;
      await page.mouse.click(spot.x, spot.y);
      await page.waitForFunction((n) => window.bloodstream!.sourceCount() > n, sources, { timeout: 30_000 });
      sources = await page.evaluate(() => window.bloodstream!.sourceCount());
    }
    expect(sources).toBe(5);
    sources = await page.evaluate(() => window.bloodstream!.sourceCount());
    await watchLongTasks(page);
    const fpsFiveBleeds = await fps(page, FPS_WINDOW_MS);
    const bleedTasks = await longTasks(page);
    const longestBleedTaskMs = bleedTasks.all;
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
    const loadTasks = await longTasks(page, load.start, load.end);
    const longestLoadTaskMs = loadTasks.all;
    const longestFirstDrawTaskMs = (await longTasks(page, load.end)).all;
    const triangles = await page.evaluate(() => (document.getElementById("organ") as BloodstreamOrgan).info?.triangles);
    // What a click or a pointer move costs the page on that organ: the stage's pick (the
    // camera's ray through the surface's BVH), at 100 points round the element's middle.
    const pick = await page.evaluate(() => {
      const organ = document.getElementById("organ") as BloodstreamOrgan;
      const r = organ.getBoundingClientRect();
      const start = performance.now();
      let hits = 0;
      for (let i = 0; i < 100; i++) {
        const [x, y] = [r.left + r.width / 2 + (i % 10) - 5, r.top + r.height / 2 + Math.floor(i / 10) - 5];
        if (organ.pick(x, y)) hits++;
      }
      return { ms: (performance.now() - start) / 100, hits };
    });
    expect(pick.hits).toBe(100);

    const figures = {
      fpsNoBleed: round(fpsNoBleed),
      fpsFiveBleeds: round(fpsFiveBleeds),
      ratio: round(fpsFiveBleeds / fpsNoBleed, 3),
      bleeds: sources,
      movingFronts: moving,
      longestTaskMs: round(Math.max(longestLoadTaskMs, longestBleedTaskMs)),
      longestLoadTaskMs: round(longestLoadTaskMs),
      longestLoadScriptTaskMs: round(loadTasks.script),
      longestLoadFrameTaskMs: round(loadTasks.frame),
      loadLongTasks: loadTasks.count,
      longestFirstDrawTaskMs: round(longestFirstDrawTaskMs),
      longestBleedTaskMs: round(longestBleedTaskMs),
      longestBleedScriptTaskMs: round(bleedTasks.script),
      longestBleedFrameTaskMs: round(bleedTasks.frame),
      loadTriangles: triangles,
      loadMs: round(loadMs),
      timeToFirstBloodMs: round(timeToFirstBloodMs),
      pickMs: round(pick.ms, 4),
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
