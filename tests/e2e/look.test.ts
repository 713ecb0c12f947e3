// The look, end to end: the demo in headless Chromium renders the screenshots of
// `npm run shots` (tests/output/shots/: the organ before a cut, a fresh cut at 5 s, the
// rivulet at 30 s, a pool, a drip, old blood after several minutes of ageing, the turned
// organ, the stain after the blood is cleared) and checks on them what a picture can show:
// blood is a dark saturated red distinct from the tissue, the rivulet is a streak far
// longer than it is thick where it runs across the view, the stain stays after a reset, and old
// blood is darker and browner than fresh. Every wait is on the page's state, not on time.
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import { mkdirSync, writeFileSync } from "node:fs";
import { join } from "node:path";
import type { Page } from "playwright-core";
import { bleedingReaches, bleedingTime } from "./bleedingClock.js";
import { capture, launch, OUTPUT, type Browser } from "./browser.js";
import { regionColors, streak, type Mask, type RegionColors } from "./lookPixels.js";
import type { BloodstreamHook } from "../../web/src/demo/main.js";

declare global {
  interface Window {
    bloodstream?: BloodstreamHook;
  }
}

const SHOTS = join(OUTPUT, "shots");
/** Ageing time-lapse for the "old blood" shot: every bleeding second ages the blood by this many. */
const AGE_SCALE = 12;
/** Bleeding updates per drawn frame: software WebGL draws a frame or two a second, the bleeding runs on. */
const FAST_FORWARD = 20;

/** The turned view of the shots (yaw, degrees): the first rivulet runs across it. */
const TURNED_YAW = 75;
/** Yaws (degrees) that turn the first rivulet's slope away from the eye, toward edge-on (105: about 70 px of it within 20°). */
const GRAZING_YAWS = [105];
/** A point (model frame, m) on the CT liver above the hollow between its lobes, when rolled 90°. */
const ABOVE_HOLLOW: [number, number, number] = [-0.009, 0.057, 0.02];

let browser: Browser;
let page: Page;
const shots = new Map<string, Buffer>();

/** `box` cut to the screenshot (960 × 640). */
function onScreen(box: { left: number; top: number; right: number; bottom: number }) {
  return {
    left: Math.max(0, box.left),
    top: Math.max(0, box.top),
    right: Math.min(960, box.right),
    bottom: Math.min(640, box.bottom),
  };
}

async function shot(name: string): Promise<Buffer> {
  const png = await capture(page);
  writeFileSync(join(SHOTS, `${name}.png`), png);
  shots.set(name, png);
  return png;
}

/** Waits until the bleeding has run `seconds` (simulation time), and one more frame is drawn. */
async function bleedUntil(seconds: number, timeout = 300_000): Promise<void> {
  await bleedingReaches(page, seconds, timeout);
  await frames(2);
}
/** A screenshot of the same moment without the blood on the organ (its stain stays): the bleeding pauses for it. */
async function withoutBlood(): Promise<Buffer> {
  await page.evaluate(() => {
    window.bloodstream!.look.pause(true);
    window.bloodstream!.look.showBlood(false);
  });
  await frames(2);
  const bare = await capture(page);
  await page.evaluate(() => {
    window.bloodstream!.look.showBlood(true);
    window.bloodstream!.look.pause(false);
  });
  await frames(1);
  return bare;
}

/** Lets the page draw `n` more frames. */
async function frames(n: number): Promise<void> {
  await page.evaluate(
    (n) =>
      new Promise<void>((resolve) => {
        let left = n;
        const tick = () => (--left <= 0 ? resolve() : requestAnimationFrame(tick));
        requestAnimationFrame(tick);
      }),
    n,
  );
}

beforeAll(async () => {
  mkdirSync(SHOTS, { recursive: true });
  browser = await launch({ width: 960, height: 640 });
  page = browser.page;
  await page.goto(inject("baseUrl"));
  await page.waitForFunction(() => window.bloodstream?.ready === true, null, { timeout: 180_000 });
  await page.evaluate((n) => window.bloodstream!.look.fastForward(n), FAST_FORWARD);
  // The shots are of the organ and its blood: the exercise's HUD (it appears with the first cut) stays out of them.
  await page.evaluate(() => document.getElementById("hud")?.style.setProperty("visibility", "hidden"));
});

afterAll(async () => {
  await browser?.close();
});

describe("the look of blood on the liver", () => {
  let cut: { x: number; y: number };
  let fresh: Mask;

  it("shows the organ on its drape before a cut", async () => {
    await frames(3);
    const png = await shot("1-organ-before-cut");
    const box = onScreen((await page.evaluate(() => window.bloodstream!.organScreenBox()))!);
    // The liver fills a good part of the view (the camera frames where blood goes).
    expect(box.right - box.left).toBeGreaterThan(300);
    // Its tissue is a red-brown, not blood: green and blue stay well up with red.
    const organ = await regionColors(page, png, null, { box, onlyOrgan: true });
    console.log("tissue", organ);
    expect(organ.count).toBeGreaterThan(2_000); // samples every 4 px
    expect(organ.mean.r).toBeGreaterThan(organ.mean.g * 1.4);
    expect(organ.mean.g / organ.mean.r).toBeGreaterThan(0.35);
  });

  it("bleeds a dark, saturated red film distinct from the tissue (5 s, 30 s)", async () => {
    const centre = (await page.evaluate(() => window.bloodstream!.organScreenCenter()))!;
    const box = onScreen((await page.evaluate(() => window.bloodstream!.organScreenBox()))!);
    // A cut high on the front of the organ, where the tissue faces up: the blood runs down toward the viewer.
    const found = await page.evaluate(
      ({ x, top, bottom }) => {
        for (let y = top + 0.2 * (bottom - top); y < bottom; y += 6) {
          const p = { x: Math.round(x), y: Math.round(y) };
          if ((window.bloodstream!.normalAt(p.x, p.y)?.[1] ?? -1) > 0.75) return p;
        }
        return null;
      },
      { x: centre.x, top: box.top, bottom: box.bottom },
    );
    expect(found).not.toBeNull();
    cut = found!;
    // A venous bleed (8 mL/min): a rivulet wide enough on screen (about 2.5 mm) to judge its colour inside the edge.
    await page.evaluate(() => window.bloodstream!.look.bleed("venous"));
    await page.mouse.click(cut.x, cut.y);
    await page.waitForFunction(() => window.bloodstream!.sourceCount() === 1);
    await bleedUntil(5);
    await shot("2-fresh-cut-5s");
    await bleedUntil(30);
    const png = await shot("3-rivulet-30s");
    // Where the blood is: what hiding it changes (the blood stands still meanwhile; its stain stays).
    const bare = await withoutBlood();
    const before = shots.get("1-organ-before-cut")!;
    const blood = await regionColors(page, png, before, { changedFrom: bare, near: cut });
    console.log("fresh blood", blood.mean, blood.count, "tissue before the cut", blood.around);
    fresh = blood.mask;
    // A film running across the view: a streak far longer than it is thick, not a blob.
    const band = streak(blood.mask, 960);
    console.log("rivulet on screen", band);
    expect(band.length).toBeGreaterThan(6 * band.thickness);
    expect(blood.count).toBeGreaterThan(150);
    // Blood: a dark saturated red (green and blue far below red)…
    expect(blood.mean.r).toBeGreaterThan(60);
    expect(blood.mean.g).toBeLessThan(blood.mean.r * 0.3);
    expect(blood.mean.b).toBeLessThan(blood.mean.r * 0.3);
    // …distinct from the tissue there before the cut, which keeps its green and blue.
    expect(blood.around.g / blood.around.r).toBeGreaterThan(2 * (blood.mean.g / blood.mean.r));
    // No glassy grey or white: almost no changed pixel is light and unsaturated.
    expect(blood.greyish).toBeLessThan(0.02 * blood.count);
  });

  it("drips: a falling drop is drawn as a drop", async () => {
    // A drop falls from the edge to the drape in about one update (1/20 s): no fast-forward, and the
    // bleeding pauses (the picture still draws) as soon as one falls.
    await page.evaluate(() => window.bloodstream!.look.fastForward(1));
    await page.waitForFunction(
      () => {
        if (window.bloodstream!.stats().drops === 0) return false;
        window.bloodstream!.look.pause(true);
        return true;
      },
      null,
      { timeout: 400_000, polling: 50 },
    );
    await frames(2);
    await shot("5-drip");
    const s = await page.evaluate(() => window.bloodstream!.stats());
    console.log("drip", s);
    expect(s.drops).toBeGreaterThan(0);
    await page.evaluate((n) => {
      window.bloodstream!.look.pause(false);
      window.bloodstream!.look.fastForward(n);
    }, FAST_FORWARD);
  });

  it("pools: the blood that drips off gathers in a pool on the drape", async () => {
    // On this liver every stream ends hanging from an edge and dripping (no basin on top):
    // the pool is where the drops land.
    await page.waitForFunction(() => window.bloodstream!.look.floorBlood() >= 0.5, null, {
      timeout: 400_000,
      polling: 200,
    });
    await frames(2);
    await shot("4-pool");
    expect(await page.evaluate(() => window.bloodstream!.look.floorBlood())).toBeGreaterThanOrEqual(0.5);
  });

  it("ages: old blood is darker and browner than fresh", async () => {
    const freshColors = await regionColors(page, shots.get("3-rivulet-30s")!, null, { mask: fresh });
    await page.evaluate((k) => window.bloodstream!.look.ageScale(k), AGE_SCALE);
    const t = await bleedingTime(page);
    await bleedUntil(t + 0.5);
    const png = await shot("6-old-blood");
    const old = await regionColors(page, png, null, { mask: fresh });
    console.log("age", { t, ageMinutes: ((t + 0.5) * AGE_SCALE) / 60, fresh: freshColors.mean, old: old.mean });
    const luma = (c: { r: number; g: number; b: number }) => 0.3 * c.r + 0.59 * c.g + 0.11 * c.b;
    expect(luma(old.mean)).toBeLessThan(luma(freshColors.mean) * 0.85);
    // Browner: green gains on red.
    expect(old.mean.g / old.mean.r).toBeGreaterThan((freshColors.mean.g / freshColors.mean.r) * 1.3);
    await page.evaluate(() => window.bloodstream!.look.ageScale(1));
  });

  it("shows the turned organ; blood at a grazing angle stays red; the stain after a reset", async () => {
    await page.evaluate((yaw) => window.bloodstream!.look.turn(yaw, 0), TURNED_YAW);
    await frames(3);
    await shot("7-turned-organ");
    // The blood stands still from here on (the picture still draws): the same blood at every angle.
    await page.evaluate(() => window.bloodstream!.look.pause(true));
    // Turned on, the rivulet's slope is seen more and more edge-on: where blood is (what hiding
    // it changes) and the film is seen within 25° of edge-on, it is still a saturated red.
    let best: RegionColors | null = null;
    for (const yaw of GRAZING_YAWS) {
      await page.evaluate((yaw) => window.bloodstream!.look.turn(yaw, 0), yaw);
      await frames(3);
      const png = await capture(page);
      await page.evaluate(() => window.bloodstream!.look.showBlood(false));
      await frames(2);
      const bare = await capture(page);
      await page.evaluate(() => window.bloodstream!.look.showBlood(true));
      const box = onScreen((await page.evaluate(() => window.bloodstream!.organScreenBox()))!);
      const where = await regionColors(page, png, null, { changedFrom: bare, box });
      const edgeOn = await page.evaluate(
        ({ mask, width }) =>
          mask.filter((i, k) => {
            if (k % 2 !== 0) return false;
            const c = window.bloodstream!.look.viewCosine(i % width, Math.floor(i / width));
            return c !== null && c < Math.sin((25 * Math.PI) / 180);
          }),
        { mask: where.mask, width: 960 },
      );
      const blood = await regionColors(page, png, null, { mask: edgeOn });
      console.log("grazing", {
        yaw,
        blood: where.count,
        edgeOn: blood.count,
        mean: blood.mean,
        greyish: blood.greyish,
      });
      if (!best || blood.count > best.count) {
        best = blood;
        writeFileSync(join(SHOTS, "9-grazing-angle.png"), png);
      }
    }
    expect(best!.count).toBeGreaterThan(20);
    // Still blood: a saturated red (green and blue far below red), no grey or white sheen.
    expect(best!.mean.r).toBeGreaterThan(50);
    expect(best!.mean.g).toBeLessThan(best!.mean.r * 0.3);
    expect(best!.mean.b).toBeLessThan(best!.mean.r * 0.3);
    expect(best!.greyish).toBeLessThan(0.02 * best!.count);

    await page.evaluate(() => window.bloodstream!.look.reset());
    await page.evaluate(() => window.bloodstream!.look.turn(0, 0));
    await frames(3);
    const cleared = await shot("8-stain-after-reset");
    // The stain: where the blood ran, the tissue is darker than it was before the cut, and not blood.
    const before = await regionColors(page, shots.get("1-organ-before-cut")!, null, { mask: fresh });
    const after = await regionColors(page, cleared, null, { mask: fresh });
    console.log("stain", { before: before.mean, after: after.mean });
    expect(after.mean.r + after.mean.g + after.mean.b).toBeLessThan(
      0.85 * (before.mean.r + before.mean.g + before.mean.b),
    );
    expect(after.mean.g / after.mean.r).toBeGreaterThan(0.25);
  });

  it("pools on the organ: turned with its hollow up, a bleed above it fills it", async () => {
    // Resting as it lies, this liver has no hollow facing up (every stream ends hanging from an
    // edge: the core reports no pool). Rolled 90° (its right side up), the hollow between its
    // lobes faces up: a cut above it runs in and the core fills it (basin.rs) until it spills.
    await page.evaluate(() => window.bloodstream!.look.turn(0, 0, 90));
    await page.evaluate((n) => {
      window.bloodstream!.look.pause(false);
      window.bloodstream!.look.fastForward(n);
    }, FAST_FORWARD);
    await frames(3);
    expect(await page.evaluate((at) => window.bloodstream!.look.cutModel(at), ABOVE_HOLLOW)).toBe(true);
    await page.waitForFunction(() => window.bloodstream!.stats().pools > 0, null, { timeout: 300_000, polling: 200 });
    await bleedUntil((await bleedingTime(page)) + 2);
    await shot("4b-pool-on-organ");
    const s = await page.evaluate(() => window.bloodstream!.stats());
    console.log("pool on the organ", s);
    expect(s.pools).toBeGreaterThan(0);
    await page.evaluate(() => window.bloodstream!.look.turn(0, 0, 0));
  });

  it("logged no console errors", () => {
    expect(browser.problems).toEqual([]);
  });
});
