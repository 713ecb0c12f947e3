// A large organ loads without freezing the page: <bloodstream-organ> on web/element.html is
// given a generated 300k-triangle sphere; the surface is built in the surface worker (a
// module worker from a file) and the element's progress bar shows the load's phases. The
// page's long tasks during the load are printed, not asserted (a timing on a shared machine):
// `npm run bench` reports them (browser.longestLoadTaskMs).
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import { launch, type Browser } from "./browser.js";
import type { BloodstreamOrgan } from "../../web/src/element/BloodstreamOrgan.js";
// @ts-expect-error: a plain .mjs script without types
import { sphereGlb } from "../../web/scripts/bench-sphere.mjs";

/** 2 × 387 × 387 = 299,538 triangles. */
const SEGMENTS = { width: 387, height: 388 };
const TRIANGLES = 2 * SEGMENTS.width * (SEGMENTS.height - 1);
const SRC = "generated/sphere-300k.glb";

interface Watch {
  phases: string[];
  longTasks: number[];
  loaded: boolean;
}

declare global {
  interface Window {
    loadWatch: Watch;
  }
}

let browser: Browser;
const workers: string[] = [];

beforeAll(async () => {
  browser = await launch();
  const glb: Buffer = sphereGlb(SEGMENTS);
  await browser.context.route(`**/${SRC}`, (route) =>
    route.fulfill({ status: 200, contentType: "model/gltf-binary", body: glb }),
  );
  browser.page.on("worker", (worker) => workers.push(worker.url()));
});

afterAll(async () => {
  await browser?.close();
});

describe("loading a large organ", () => {
  it("builds it in the surface worker and shows its progress phases", async () => {
    const page = browser.page;
    await page.goto(`${inject("baseUrl")}element.html`);
    await page.waitForFunction(() => (document.getElementById("organ") as BloodstreamOrgan).loaded, null, {
      timeout: 180_000,
    });
    const workersBefore = workers.length;
    await page.evaluate((src) => {
      const element = document.getElementById("organ") as BloodstreamOrgan;
      const watch: Watch = (window.loadWatch = { phases: [], longTasks: [], loaded: false });
      new PerformanceObserver((list) => {
        if (!watch.loaded) for (const e of list.getEntries()) watch.longTasks.push(e.duration);
      }).observe({ type: "longtask" });
      const bar = element.shadowRoot!.querySelector("[part=progress]") as HTMLElement;
      new MutationObserver(() => {
        const phase = bar.dataset.phase;
        if (!bar.hidden && phase && watch.phases.at(-1) !== phase) watch.phases.push(phase);
      }).observe(bar, { attributes: true });
      element.addEventListener("load", () => (watch.loaded = true), { once: true });
      element.src = src;
    }, SRC);
    await page.waitForFunction(() => window.loadWatch.loaded, null, { timeout: 180_000 });
    // Let the observer deliver the last entries (it reports after the task ends).
    await page.evaluate(() => new Promise((r) => setTimeout(r, 200)));
    const watch = await page.evaluate(() => window.loadWatch);
    const info = await page.evaluate(() => (document.getElementById("organ") as BloodstreamOrgan).info);

    expect(info?.triangles).toBe(TRIANGLES);
    expect(workers.slice(workersBefore).some((url) => /surfaceWorker|surface-worker/.test(url))).toBe(true);
    expect(watch.phases).toEqual(["fetch", "build", "adopt"]);
    expect(
      await page.evaluate(
        () =>
          (
            (document.getElementById("organ") as BloodstreamOrgan).shadowRoot!.querySelector(
              "[part=progress]",
            ) as HTMLElement
          ).hidden,
      ),
    ).toBe(true);
    console.log("long tasks during the load (ms)", watch.longTasks);
    expect(browser.problems).toEqual([]);
  });
});
