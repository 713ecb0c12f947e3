// The demo end to end, in headless Chromium with software WebGL (SwiftShader): cut the
// organ, watch blood appear at the cut and run downhill, cut again, no console errors.
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import type { Page } from "playwright-core";
import { launch, webglRenderer, type Browser } from "./browser.js";
import { bleedingReaches, bleedingTime } from "./bleedingClock.js";
import { bloodPixels } from "./pixels.js";
import { corpusPath } from "../corpus.js";
import type { BloodstreamHook } from "../../web/src/demo/main.js";

declare global {
  interface Window {
    bloodstream?: BloodstreamHook;
  }
}

let browser: Browser;
let page: Page;
const shot = (name: string) => browser.shot(name);
const wait = (ms: number) => browser.wait(ms);
/** Waits until the bleeding has run `seconds` more. */
const bleedFor = async (seconds: number) => bleedingReaches(page, (await bleedingTime(page)) + seconds, 240_000);

beforeAll(async () => {
  browser = await launch();
  page = browser.page;
});

afterAll(async () => {
  await browser?.close();
});

describe("demo page", () => {
  it("has working WebGL (SwiftShader) in headless Chromium", async () => {
    await page.goto("about:blank");
    const gl = await webglRenderer(page);
    expect(gl).not.toBeNull();
    console.log(`WebGL renderer: ${gl}`);
  });

  it("loads the default organ ready to cut", async () => {
    await page.goto(inject("baseUrl"));
    await page.waitForFunction(() => window.bloodstream?.ready === true, null, { timeout: 180_000 });
    expect(await page.evaluate(() => window.bloodstream!.error)).toBeNull();
    expect(await page.evaluate(() => window.bloodstream!.sourceCount())).toBe(0);
    expect(await page.locator("#hint").textContent()).toBe("click the organ to make a cut");
  });

  it("bleeds from a click, downhill over time, and a second click starts a second stream", async () => {
    const centre = await page.evaluate(() => window.bloodstream!.organScreenCenter());
    const box = await page.evaluate(() => window.bloodstream!.organScreenBox());
    expect(centre).not.toBeNull();
    expect(box).not.toBeNull();
    const first = { x: Math.round(centre!.x), y: Math.round(centre!.y - 0.1 * (box!.bottom - box!.top)) };
    expect(await page.evaluate(({ x, y }) => window.bloodstream!.hits(x, y), first)).toBe(true);

    const beforeShot = await shot("e2e-0-before");
    const hudTopBefore = await page.evaluate(() => document.getElementById("hud-column")!.getBoundingClientRect().top);
    const before = bloodPixels(beforeShot, [first]);
    // Count only new blood: dark tissue at the silhouette is blood-coloured already (the camera stays put).
    const options = { baseline: beforeShot };
    const programsBefore = await page.evaluate(() => window.bloodstream!.shaderPrograms());
    await page.mouse.click(first.x, first.y);
    await page.waitForFunction(() => window.bloodstream!.sourceCount() === 1);

    await bleedFor(0.3);
    const early = bloodPixels(await shot("e2e-1-early"), [first], options);
    // The blood's and the wound's programs were compiled with the stage: the first cut drew without compiling one.
    expect(early.count).toBeGreaterThan(40);
    expect(await page.evaluate(() => window.bloodstream!.shaderPrograms())).toBe(programsBefore);
    await bleedFor(0.6);
    const late = bloodPixels(await shot("e2e-2-late"), [first], options);
    console.log("blood pixels", { before, early, late });

    // Blood appears at the cut (new blood-coloured pixels: the liver's shaded red-brown may count as blood in `before`)…
    expect(early.count).toBeGreaterThan(40);
    expect(early.near[0]).toBeGreaterThan(15);
    // …and extends downhill (down the screen) as time goes on.
    expect(late.count).toBeGreaterThan(early.count * 1.2);
    expect(late.bottom).toBeGreaterThan(early.bottom + 5);
    expect(late.cy).toBeGreaterThan(early.cy);
    expect(late.bottom).toBeGreaterThan(first.y + 10);

    // A second cut beside the first starts its own stream: to the right first, since the HUD
    // (drawn over the canvas, letting the pointer through) covers the organ's upper left.
    const beside = [0.22, 0.3, -0.22].map((dx) => ({
      x: Math.round(first.x + dx * (box!.right - box!.left)),
      y: first.y + 10,
    }));
    const open = await page.evaluate((spots) => spots.map((p) => window.bloodstream!.cuttable(p.x, p.y)), beside);
    const second = beside[open.indexOf(true)];
    expect(second).toBeDefined();
    const beforeSecond = bloodPixels(await shot("e2e-3-before-second"), [second], options);
    await page.mouse.click(second.x, second.y);
    await page.waitForFunction(() => window.bloodstream!.sourceCount() === 2);
    await bleedFor(0.7);
    const after = bloodPixels(await shot("e2e-4-two-streams"), [first, second], options);
    console.log("second stream", { beforeSecond, after });
    expect(beforeSecond.near[0]).toBeLessThan(10);
    expect(after.near[1]).toBeGreaterThan(15);
    expect(after.near[0]).toBeGreaterThan(15);
    expect(after.count).toBeGreaterThan(late.count);

    // The bar's text, with the last event (a stream's front stopped), ends left of the
    // settings panel instead of running under it, and the HUD starts below the bar.
    const layout = await page.evaluate(() => {
      const box = (e: Element | null) => e!.getBoundingClientRect();
      const texts = [...document.querySelectorAll("#bar > *")].map(box).filter((r) => r.width > 0);
      return {
        event: document.getElementById("event")!.textContent,
        textRight: Math.max(...texts.map((r) => r.right)),
        barBottom: Math.max(...texts.map((r) => r.bottom)),
        panelLeft: box(document.querySelector(".lil-gui.lil-auto-place")).left,
        hudTop: box(document.getElementById("hud-column")).top,
      };
    });
    console.log("top bar", layout);
    expect(layout.event).toMatch(/^cut \d: the blood /);
    expect(layout.textRight).toBeLessThanOrEqual(layout.panelLeft);
    expect(layout.hudTop).toBeGreaterThanOrEqual(layout.barBottom);
    // The event has its line in the bar before it comes: the HUD stays where it was.
    expect(layout.hudTop).toBe(hudTopBefore);

    const stats = await page.evaluate(() => window.bloodstream!.stats());
    console.log("stats", stats);
    expect(stats.sources).toBe(2);
    // The groove is static: most tiles are frozen, only a few are redrawn per frame.
    expect(stats.frozenTiles).toBeGreaterThan(stats.tiles / 2);
  });

  it("dragging (orbiting) does not cut", async () => {
    const centre = (await page.evaluate(() => window.bloodstream!.organScreenCenter()))!;
    await page.mouse.move(centre.x + 40, centre.y + 30);
    await page.mouse.down();
    await page.mouse.move(centre.x + 80, centre.y + 40, { steps: 5 });
    await page.mouse.up();
    await wait(500);
    expect(await page.evaluate(() => window.bloodstream!.sourceCount())).toBe(2);
  });

  it("shows a bad file as a readable message and keeps the organ", async () => {
    await page.setInputFiles("#file", {
      name: "broken.glb",
      mimeType: "model/gltf-binary",
      buffer: Buffer.from("nope"),
    });
    await page.waitForFunction(() => window.bloodstream!.error !== null);
    const message = await page.locator("#error").textContent();
    expect(message).toContain("broken.glb");
    expect(await page.locator("#error").isVisible()).toBe(true);
    expect(await page.evaluate(() => window.bloodstream!.sourceCount())).toBe(2);
    await shot("e2e-5-bad-file");
  });

  it("reads a CT organ in millimetres (Liver.stl) as such: blood shows at a click", async () => {
    await page.setInputFiles("#file", corpusPath("organs/openhelp/Liver.stl"));
    await page.waitForFunction(() => window.bloodstream!.sourceCount() === 0, null, { timeout: 60_000 });
    await page.waitForFunction(() =>
      document.getElementById("status")!.textContent!.includes("Liver.stl (mm, guessed)"),
    );
    expect(await page.evaluate(() => window.bloodstream!.error)).toBeNull();
    const centre = (await page.evaluate(() => window.bloodstream!.organScreenCenter()))!;
    expect(centre).not.toBeNull();
    // Cut near the middle where the tissue faces up, so the blood runs over it (under an overhang it hangs).
    const cut = await page.evaluate(({ x, y }) => {
      for (let r = 0; r <= 120; r += 12) {
        for (let a = 0; a < 2 * Math.PI; a += Math.PI / 4) {
          const p = { x: Math.round(x + r * Math.cos(a)), y: Math.round(y + r * Math.sin(a)) };
          if ((window.bloodstream!.normalAt(p.x, p.y)?.[1] ?? -1) > 0.5) return p;
          if (r === 0) break;
        }
      }
      return null;
    }, centre);
    expect(cut).not.toBeNull();
    const before = await shot("e2e-6-mm-before");
    await page.mouse.click(cut!.x, cut!.y);
    await page.waitForFunction(() => window.bloodstream!.sourceCount() === 1);
    // 2 mm balls every 0.5 mm, as on an organ in meters: wait for 6 mm of track.
    await page.waitForFunction(() => window.bloodstream!.stats().balls >= 12, null, { timeout: 90_000 });
    const blood = bloodPixels(await shot("e2e-7-mm-blood"), [cut!], { baseline: before });
    console.log("mm model blood pixels", blood);
    expect(blood.count).toBeGreaterThan(40);
    expect(blood.near[0]).toBeGreaterThan(15);
  });

  it("logged no console errors", () => {
    expect(browser.problems).toEqual([]);
  });
});
