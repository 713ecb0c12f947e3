// The plain page (tests/package/host/many.html): no bundler, three from an import map (the
// inline map allowed by its sha256 hash in the CSP), the prebuilt dist/bloodstream-organ.js,
// and 20 <bloodstream-organ> in a long article. Each loads when scrolled into view, draws,
// and bleeds from a click, through one WebGL context (browsers keep about 16 alive).
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import type { Page } from "playwright-core";
import type { Browser } from "../e2e/browser.js";
import { launchWatched, organPoint, styleInjectionIsBlocked } from "./hostPage.js";

interface Organ extends HTMLElement {
  loaded: boolean;
  sourceCount: number;
  error: unknown;
  stats(): { balls: number } | null;
}

const COUNT = 20;
let browser: Browser;
let page: Page;

const state = () =>
  page.evaluate(() =>
    [...document.querySelectorAll<Organ>("bloodstream-organ")].map((o) => ({
      loaded: o.loaded,
      sources: o.sourceCount,
      error: o.error,
    })),
  );

/** Tissue pixels (not the dark background) in the element's own canvas: it was drawn. */
const drawnPixels = (id: string) =>
  page.evaluate((id) => {
    const canvas = document.getElementById(id)!.shadowRoot!.querySelector("canvas")!;
    const data = canvas.getContext("2d")!.getImageData(0, 0, canvas.width, canvas.height).data;
    let n = 0;
    for (let i = 0; i < data.length; i += 4) if (data[i] > 90 && data[i + 3] > 0) n++;
    return n;
  }, id);

beforeAll(async () => {
  browser = await launchWatched();
  page = browser.page;
});

afterAll(async () => {
  await browser?.close();
});

describe("twenty elements on a plain page with an import map", () => {
  it("is served with the strict policy plus the import map's hash, which the page enforces", async () => {
    const response = await page.goto(`${inject("hostUrl")}many.html`);
    expect(response?.headers()["content-security-policy"]).toMatch(
      /^default-src 'self'; script-src 'self' 'sha256-[A-Za-z0-9+/]+=*' 'wasm-unsafe-eval'; style-src 'self'$/,
    );
    expect(await styleInjectionIsBlocked(browser)).toBe(true);
    await page.waitForFunction(() => (document.getElementById("organ-0") as Organ | null)?.loaded === true);
    const loaded = (await state()).filter((s) => s.loaded).length;
    expect(loaded).toBeGreaterThan(0);
    expect(loaded).toBeLessThan(COUNT); // the rest load when they come on screen
  });

  it("loads, draws and bleeds each one when it is scrolled into view", async () => {
    let cut = 0;
    for (let i = 0; i < COUNT; i++) {
      const id = `organ-${i}`;
      await page.locator(`#${id}`).scrollIntoViewIfNeeded();
      await page.waitForFunction((id) => (document.getElementById(id) as Organ).loaded, id, { timeout: 60_000 });
      await page.waitForFunction(
        (id) => {
          const canvas = document.getElementById(id)!.shadowRoot!.querySelector("canvas")!;
          const data = canvas.getContext("2d")!.getImageData(canvas.width / 2 - 2, canvas.height / 2 - 2, 4, 4).data;
          return data[3] > 0; // something drawn in the middle
        },
        id,
        { timeout: 60_000 },
      );
      expect(await drawnPixels(id), `#${id} shows its organ`).toBeGreaterThan(2000);
      const at = await organPoint(page, id);
      expect(at, `a point on #${id}'s organ`).not.toBeNull();
      await page.mouse.click(at!.x, at!.y);
      await page.waitForFunction((id) => (document.getElementById(id) as Organ).sourceCount === 1, id);
      await page.waitForFunction((id) => ((document.getElementById(id) as Organ).stats()?.balls ?? 0) >= 3, id, {
        timeout: 60_000,
      });
      cut++;
    }
    expect(cut).toBe(COUNT);
    await browser.shot("many-last");
    expect(await state()).toEqual(Array.from({ length: COUNT }, () => ({ loaded: true, sources: 1, error: null })));
  });

  it("drew all twenty through one live WebGL context", async () => {
    expect(await page.evaluate(() => window.liveWebglContexts())).toBe(1);
    await page.locator("#organ-0").scrollIntoViewIfNeeded(); // the first still shows (and bleeds) when back in view
    expect(await drawnPixels("organ-0")).toBeGreaterThan(2000);
  });

  it("broke no CSP rule and logged no errors", async () => {
    expect(await page.evaluate(() => window.cspViolations)).toEqual([]);
    expect(browser.problems).toEqual([]);
  });
});
