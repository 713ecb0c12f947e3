// Memory: 100 cycles of create <bloodstream-organ>, load, cut, bleed, remove (the host's
// app/cycles.ts). WASM memory grows in pages and never shrinks, so what is freed is reused:
// after a warm-up it stays flat. So do the shared renderer's geometries and the live WebGL
// contexts; once no element is left, the context itself is given back.
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import type { Browser } from "../e2e/browser.js";
import { launchWatched } from "./hostPage.js";

interface Sample {
  cycle: number;
  wasm: number;
  contexts: number;
  geometries: number;
  balls: number;
}

declare global {
  interface Window {
    cycles(count: number): Promise<Sample[]>;
  }
}

const CYCLES = 100;
const WARM_UP = 10;
let browser: Browser;

beforeAll(async () => {
  browser = await launchWatched();
});

afterAll(async () => {
  await browser?.close();
});

describe("100 create / cut / remove cycles", () => {
  it("leave WASM memory, GPU geometries and live WebGL contexts flat, and free the context at the end", async () => {
    const page = browser.page;
    await page.goto(`${inject("hostUrl")}app/dist/cycles.html`);
    const samples = await page.evaluate((n) => window.cycles(n), CYCLES);
    expect(samples).toHaveLength(CYCLES);
    const warm = samples[WARM_UP - 1];
    const last = samples[CYCLES - 1];
    console.log("memory", { first: samples[0], warm, last });
    for (const s of samples) {
      expect(s.balls).toBeGreaterThanOrEqual(3); // each cycle did bleed
      expect(s.contexts).toBe(1);
    }
    // Geometries held while one organ is shown (its tissue and its blood's tiles, which vary
    // a little with how far it bled): no more at the end than during the warm-up.
    const most = (from: number, to: number) => Math.max(...samples.slice(from, to).map((s) => s.geometries));
    expect(most(CYCLES - WARM_UP, CYCLES)).toBeLessThanOrEqual(most(0, WARM_UP));
    // An organ leaked per cycle would be ≥ 0.5 MB each: 45 MB over the last 90 cycles.
    expect(last.wasm).toBeLessThanOrEqual(warm.wasm + 1024 * 1024);
    expect(await page.evaluate(() => window.liveWebglContexts())).toBe(1);
    await page.waitForFunction(() => window.liveWebglContexts() === 0, null, { timeout: 60_000 });
    expect(await page.evaluate(() => window.cspViolations)).toEqual([]);
    expect(browser.problems).toEqual([]);
  });
});
