// The <bloodstream-organ> widget end to end (web/widget.html: an article with two widgets):
// the first shows the default organ, bleeds from a click inside its own box and downhill;
// the second has a src that is not there and shows a readable error; the page carries on.
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import type { Page } from "playwright-core";
import { launch, type Browser, type Problem } from "./browser.js";
import { bloodPixels, type Region } from "./pixels.js";
import type { BloodstreamOrgan } from "../../web/src/widget/BloodstreamOrgan.js";

interface WidgetEvent {
  type: string;
  id: string;
  detail: unknown;
}

declare global {
  interface Window {
    /** Every event the widgets sent, in order. */
    widgetEvents: WidgetEvent[];
    /** The widget with this id. */
    widget(id: string): BloodstreamOrgan;
    /** A widget taken out of the page. */
    detached?: BloodstreamOrgan;
  }
}

const BAD_SRC = "missing-organ.glb";

let browser: Browser;
let page: Page;
let box: Region;

beforeAll(async () => {
  browser = await launch();
  page = browser.page;
  // Runs before the page's own scripts: records every event the widgets send.
  await page.addInitScript(() => {
    window.widget = (id) => document.getElementById(id) as BloodstreamOrgan;
    const events: WidgetEvent[] = (window.widgetEvents = []);
    for (const type of ["bloodstream-ready", "bloodstream-error"]) {
      window.addEventListener(type, (e) => {
        events.push({ type, id: (e.target as HTMLElement).id, detail: (e as CustomEvent).detail ?? null });
      });
    }
  });
});

afterAll(async () => {
  await browser?.close();
});

describe("widget page", () => {
  it("shows the default organ in the first widget, ready to cut", async () => {
    await page.goto(`${inject("baseUrl")}widget.html`);
    await page.waitForFunction(() => window.widget("organ")?.ready === true, null, { timeout: 180_000 });
    box = (await page.locator("#organ").boundingBox())!;
    expect(box).toMatchObject({ width: 640, height: 360 });
    expect(box.y + box.height).toBeLessThanOrEqual(640); // on screen without scrolling
    expect(await page.evaluate(() => window.widget("organ").sourceCount)).toBe(0);
  });

  it("bleeds from a click on the organ's middle, inside the widget's box, downhill over time", async () => {
    const middle = { x: Math.round(box.x + box.width / 2), y: Math.round(box.y + box.height / 2) };
    expect(await page.evaluate(({ x, y }) => window.widget("organ").pick(x, y) !== null, middle)).toBe(true);
    const beforeShot = await browser.shot("widget-0-before");
    // Count only what changed in the widget's box (the camera stays put until the drag below).
    const options = { region: box, baseline: beforeShot };
    await page.mouse.click(middle.x, middle.y);
    await page.waitForFunction(() => window.widget("organ").sourceCount === 1, null, { timeout: 30_000 });

    // Wait for the blood to get somewhere, not for a time: software WebGL runs at a few fps
    // and the view never steps more than 1/20 s per frame. One ball is laid every 0.5 mm.
    const laid = (balls: number) =>
      page.waitForFunction((n) => (window.widget("organ").stats()?.balls ?? 0) >= n, balls, { timeout: 90_000 });
    await laid(12); // 6 mm of track
    const early = await bloodPixels(page, await browser.shot("widget-1-early"), [middle], options);
    await laid(50); // 2.5 cm
    const lateShot = await browser.shot("widget-2-late");
    const late = await bloodPixels(page, lateShot, [middle], options);
    const wholePage = await bloodPixels(page, lateShot, [], { baseline: beforeShot });
    console.log("widget blood pixels", { early, late, wholePage: wholePage.count });

    // Blood appears at the cut…
    expect(early.count).toBeGreaterThan(40);
    expect(early.near[0]).toBeGreaterThan(15);
    // …and extends downhill (down the screen) as it runs…
    expect(late.count).toBeGreaterThan(early.count * 1.2);
    expect(late.bottom).toBeGreaterThan(early.bottom + 5);
    expect(late.cy).toBeGreaterThan(early.cy);
    expect(late.bottom).toBeGreaterThan(middle.y + 10);
    // …all of it inside the widget's box.
    expect(wholePage.count).toBe(late.count);

    const stats = (await page.evaluate(() => window.widget("organ").stats()))!;
    console.log("widget stats", stats);
    expect(stats.sources).toBe(1);
    expect(stats.moving).toBe(1);
    expect(stats.frozenTiles).toBeGreaterThan(0);
  });

  it("orbits on a drag without cutting", async () => {
    const x = Math.round(box.x + box.width / 2 + 60);
    const y = Math.round(box.y + box.height / 2 + 40);
    await page.mouse.move(x, y);
    await page.mouse.down();
    await page.mouse.move(x + 40, y + 10, { steps: 5 });
    await page.mouse.up();
    await browser.wait(300);
    expect(await page.evaluate(() => window.widget("organ").sourceCount)).toBe(1);
  });

  it("shows a readable error in the widget with a bad src, and sends it as an event", async () => {
    await page.waitForFunction(() => window.widget("broken").error !== null, null, { timeout: 30_000 });
    const message = `could not load ${BAD_SRC}: could not fetch ${inject("baseUrl")}${BAD_SRC}: HTTP 404`;
    const shown = page.locator("#broken").locator(".error"); // inside its (open) shadow root
    expect(await shown.textContent()).toBe(message);
    expect(await shown.isVisible()).toBe(true);
    expect(await page.evaluate(() => window.widget("broken").ready)).toBe(false);
    await shown.scrollIntoViewIfNeeded();
    await browser.shot("widget-3-error");
    const events = await page.evaluate(() => window.widgetEvents);
    expect(events.sort((a, b) => a.id.localeCompare(b.id))).toEqual([
      { type: "bloodstream-error", id: "broken", detail: message },
      { type: "bloodstream-ready", id: "organ", detail: null },
    ]);
  });

  it("reloads when src changes: the broken widget shows the default organ", async () => {
    await page.evaluate(() => (window.widget("broken").src = "organ.glb"));
    await page.waitForFunction(() => window.widget("broken").ready, null, { timeout: 60_000 });
    expect(await page.evaluate(() => window.widget("broken").error)).toBeNull();
    expect(await page.locator("#broken").locator(".error").isVisible()).toBe(false);
  });

  it("frees its WebGL context and organ when removed from the page", async () => {
    const after = await page.evaluate(() => {
      const el = (window.detached = window.widget("organ"));
      const canvas = el.shadowRoot!.querySelector("canvas")!;
      el.remove();
      const gl = canvas.getContext("webgl2");
      return { ready: el.ready, stats: el.stats(), canvasGone: !canvas.isConnected, lost: gl?.isContextLost() ?? null };
    });
    expect(after).toEqual({ ready: false, stats: null, canvasGone: true, lost: true });
    await browser.wait(500); // the page keeps running without it
    expect(await page.evaluate(() => window.widget("broken").ready)).toBe(true);
  });

  it("loads afresh when put back into the page", async () => {
    await page.evaluate(() => document.querySelector("figure")!.prepend(window.detached!));
    await page.waitForFunction(() => window.widget("organ")?.ready === true, null, { timeout: 60_000 });
    const state = await page.evaluate(() => {
      const el = window.widget("organ");
      return { sources: el.sourceCount, canvases: el.shadowRoot!.querySelectorAll("canvas").length, error: el.error };
    });
    expect(state).toEqual({ sources: 0, canvases: 1, error: null });
  });

  it("logged nothing but the bad src's 404", () => {
    const url = `${inject("baseUrl")}${BAD_SRC}`;
    const expected: Problem[] = [
      {
        kind: "console error",
        text: "Failed to load resource: the server responded with a status of 404 (Not Found)",
        url,
      },
      { kind: "http error", text: "HTTP 404", url },
    ];
    const order = (p: Problem) => `${p.kind} ${p.url} ${p.text}`;
    expect([...browser.problems].sort((a, b) => order(a).localeCompare(order(b)))).toEqual(expected);
  });
});
