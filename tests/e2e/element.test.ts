// The <bloodstream-organ> element end to end (web/element.html: an article with two elements):
// the first shows the default organ, bleeds from a click inside its own box and downhill;
// the second has a src that is not there and shows a readable error; the page carries on.
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import type { Page } from "playwright-core";
import { launch, type Browser, type Problem } from "./browser.js";
import { bloodPixels, type Region } from "./pixels.js";
import type { BloodstreamOrgan } from "../../web/src/element/BloodstreamOrgan.js";

interface OrganEvent {
  type: string;
  id: string;
  detail: unknown;
}

declare global {
  interface Window {
    /** Every load and error event the elements sent, in order. */
    organEvents: OrganEvent[];
    /** The element with this id. */
    organ(id: string): BloodstreamOrgan;
    /** An element taken out of the page. */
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
  // Runs before the page's own scripts: records every load and error the elements send
  // (they do not bubble: a capturing listener on the document sees them on the way down;
  // not one on the window, which load events never reach).
  await page.addInitScript(() => {
    window.organ = (id) => document.getElementById(id) as BloodstreamOrgan;
    const events: OrganEvent[] = (window.organEvents = []);
    for (const type of ["load", "error"]) {
      document.addEventListener(
        type,
        (e) => {
          const id = (e.target as HTMLElement).id;
          if (e instanceof CustomEvent) events.push({ type, id, detail: e.detail });
        },
        true,
      );
    }
  });
});

afterAll(async () => {
  await browser?.close();
});

describe("element page", () => {
  it("shows the default organ in the first element, ready to cut", async () => {
    await page.goto(`${inject("baseUrl")}element.html`);
    await page.waitForFunction(() => window.organ("organ")?.loaded === true, null, { timeout: 180_000 });
    box = (await page.locator("#organ").boundingBox())!;
    expect(box).toMatchObject({ width: 640, height: 360 });
    expect(box.y + box.height).toBeLessThanOrEqual(640); // on screen without scrolling
    expect(await page.evaluate(() => window.organ("organ").sourceCount)).toBe(0);
  });

  it("bleeds from a click on the organ's middle, inside the element's box, downhill over time", async () => {
    // A cut just below the organ's top edge, a little left of the box's middle (the right lobe's
    // slope facing the camera): its blood runs a long way down (in the middle it hangs from a lip).
    const middle = (await page.evaluate(
      ({ x, top, bottom }) => {
        for (let y = top; y < bottom; y += 3) if (window.organ("organ").pick(x, y)) return { x, y: y + 15 };
        return null;
      },
      { x: Math.round(box.x + 0.44 * box.width), top: Math.round(box.y), bottom: box.y + box.height },
    ))!;
    expect(middle).not.toBeNull();
    expect(await page.evaluate(({ x, y }) => window.organ("organ").pick(x, y) !== null, middle)).toBe(true);
    const beforeShot = await browser.shot("element-0-before");
    // Count only what changed in the element's box (the camera stays put until the drag below).
    const options = { region: box, baseline: beforeShot };
    await page.mouse.click(middle.x, middle.y);
    await page.waitForFunction(() => window.organ("organ").sourceCount === 1);

    // Wait for the blood to get somewhere, not for a time: software WebGL runs at a few fps
    // and the view never steps more than 1/20 s per frame. One ball is laid every 0.5 mm.
    const laid = (balls: number) =>
      page.waitForFunction((n) => (window.organ("organ").stats()?.balls ?? 0) >= n, balls, { timeout: 90_000 });
    await laid(12); // 6 mm of track
    const early = bloodPixels(await browser.shot("element-1-early"), [middle], options);
    await laid(50); // 2.5 cm
    const lateShot = await browser.shot("element-2-late");
    const late = bloodPixels(lateShot, [middle], options);
    const wholePage = bloodPixels(lateShot, [], { baseline: beforeShot });
    console.log("element blood pixels", { early, late, wholePage: wholePage.count });

    // Blood appears at the cut…
    expect(early.count).toBeGreaterThan(40);
    expect(early.near[0]).toBeGreaterThan(15);
    // …and extends downhill (down the screen) as it runs (at this size the thin film behind
    // the front is a pixel wide, so its reach grows more than its pixel count)…
    expect(late.count).toBeGreaterThan(40);
    expect(late.bottom - late.top).toBeGreaterThan(early.bottom - early.top + 5);
    expect(late.bottom).toBeGreaterThan(early.bottom + 5);
    expect(late.cy).toBeGreaterThan(early.cy);
    expect(late.bottom).toBeGreaterThan(middle.y + 10);
    // …all of it inside the element's box.
    expect(wholePage.count).toBe(late.count);

    const stats = (await page.evaluate(() => window.organ("organ").stats()))!;
    console.log("element stats", stats);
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
    expect(await page.evaluate(() => window.organ("organ").sourceCount)).toBe(1);
  });

  it("shows a readable error in the element with a bad src, and sends it as an event", async () => {
    await page.locator("#broken").scrollIntoViewIfNeeded(); // it loads once on screen
    await page.waitForFunction(() => window.organ("broken").error !== null);
    const message = `could not load ${BAD_SRC}: could not fetch ${inject("baseUrl")}${BAD_SRC}: HTTP 404`;
    const shown = page.locator("#broken").locator(".error"); // inside its (open) shadow root
    expect(await shown.textContent()).toBe(message);
    expect(await shown.isVisible()).toBe(true);
    expect(await page.evaluate(() => window.organ("broken").loaded)).toBe(false);
    await browser.shot("element-3-error");
    const events = await page.evaluate(() => window.organEvents);
    expect(events.sort((a, b) => a.id.localeCompare(b.id))).toEqual([
      { type: "error", id: "broken", detail: { message, kind: "io", src: BAD_SRC } },
      {
        type: "load",
        id: "organ",
        detail: expect.objectContaining({ src: `${inject("baseUrl")}organ.glb`, units: "m", unitsGuessed: true }),
      },
    ]);
  });

  it("reloads when src changes: the broken element shows the default organ", async () => {
    await page.evaluate(() => (window.organ("broken").src = "organ.glb"));
    await page.waitForFunction(() => window.organ("broken").loaded, null, { timeout: 60_000 });
    expect(await page.evaluate(() => window.organ("broken").error)).toBeNull();
    expect(await page.locator("#broken").locator(".error").isVisible()).toBe(false);
  });

  it("frees its organ when removed from the page; the other element carries on", async () => {
    const after = await page.evaluate(() => {
      const el = (window.detached = window.organ("organ"));
      el.remove();
      return { loaded: el.loaded, stats: el.stats(), info: el.info };
    });
    expect(after).toEqual({ loaded: false, stats: null, info: null });
    await browser.wait(500); // the page keeps running without it
    expect(await page.evaluate(() => window.organ("broken").loaded)).toBe(true);
  });

  it("loads afresh when put back into the page", async () => {
    await page.evaluate(() => document.querySelector("figure")!.prepend(window.detached!));
    await page.waitForFunction(() => window.organ("organ")?.loaded === true, null, { timeout: 60_000 });
    const state = await page.evaluate(() => {
      const el = window.organ("organ");
      return { sources: el.sourceCount, canvases: el.shadowRoot!.querySelectorAll("canvas").length, error: el.error };
    });
    expect(state).toEqual({ sources: 0, canvases: 1, error: null });
  });

  it("logged nothing but the bad src's 404", () => {
    const url = `${inject("baseUrl")}${BAD_SRC}`;
    // The model is fetched by the surface worker: Chromium's "Failed to load resource" line
    // goes to the worker's console, not the page's; the response is the page's to see.
    const expected: Problem[] = [{ kind: "http error", text: "HTTP 404", url }];
    const order = (p: Problem) => `${p.kind} ${p.url} ${p.text}`;
    expect([...browser.problems].sort((a, b) => order(a).localeCompare(order(b)))).toEqual(expected);
  });
});
