// The exercise end to end, in headless Chromium: a built-in scenario (the pulsing arterial
// bleed) run with scripted tool use through the pointer, as a trainee would: suction along
// the rivulet (less blood on screen after it), a clip on the bleeding point (the bleed
// stops: haemostasis, the summary shows the logged totals), and the downloaded event log
// replayed by the CLI to the same blood loss.
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import type { Page } from "playwright-core";
import { createHash } from "node:crypto";
import { spawnSync } from "node:child_process";
import { mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { launch, type Browser } from "./browser.js";
import { bloodPixels } from "./pixels.js";
import type { BloodstreamHook } from "../../web/src/demo/main.js";
import type { BloodstreamDemoHook } from "../../web/src/demo/hook.js";
import { parseLog, type LogLine, type Totals } from "../../web/src/exercise/log.js";

declare global {
  interface Window {
    bloodstream?: BloodstreamHook;
    bloodstreamDemo?: BloodstreamDemoHook;
  }
}

const BIN = fileURLToPath(new URL("../../dist/cli/bin.js", import.meta.url));
const ORGAN = fileURLToPath(new URL("../../public/organ.glb", import.meta.url));

let browser: Browser;
let page: Page;
const shot = (name: string) => browser.shot(name);
const state = () => page.evaluate(() => window.bloodstreamDemo!.state());

/** Requests for the organ's file: the demo loads it once (its hash for the log comes from those bytes). */
let organFetches = 0;

beforeAll(async () => {
  browser = await launch();
  page = browser.page;
  page.on("request", (request) => {
    if (new URL(request.url()).pathname.endsWith("/organ.glb")) organFetches++;
  });
});

afterAll(async () => {
  await browser?.close();
});

/** Exercise seconds, waited for on the page's own clock (software WebGL is slow: wait on state, not time). */
async function waitExercise(seconds: number): Promise<void> {
  const until = (await state()).t + seconds;
  await page.waitForFunction((t) => window.bloodstreamDemo!.state().t >= t, until, { timeout: 240_000 });
}

describe("exercise: pulsing arterial bleed", () => {
  let summaryTotals: Totals;
  let logText: string;

  it("loads the scenario, shows its brief, and starts the cut on 'start'", async () => {
    await page.goto(inject("baseUrl"));
    await page.waitForFunction(() => window.bloodstream?.ready === true, null, { timeout: 180_000 });
    expect(await page.evaluate(() => window.bloodstreamDemo!.scenario("arterial-pulse"))).toBe(true);
    await page.locator("#intro").waitFor({ state: "visible" });
    expect(await page.locator("#intro h2").textContent()).toBe("Pulsing arterial bleed");
    await shot("exercise-0-brief");
    expect((await state()).running).toBe(false);
    // Four logged steps a frame: software WebGL draws about one frame a second.
    await page.evaluate(() => window.bloodstream!.look.fastForward(4));
    // A click waits for the page's next frame: seconds each under software WebGL, far more
    // on a loaded machine (a fresh clone's run here once missed Playwright's 30 s default;
    // `launch` now gives every action 120 s).
    await page.locator("#intro button").click();
    const s = await state();
    expect(s.running).toBe(true);
    expect(s.wounds).toHaveLength(1);
    expect(s.wounds[0].type).toBe("arterial-pulsatile");
  });

  it("shows blood lost, the rate and the bleed's VIBe grade while it bleeds", async () => {
    await waitExercise(6);
    const s = await state();
    expect(s.totals!.lostMl).toBeGreaterThan(1);
    expect(s.wounds[0].grade).toBeGreaterThanOrEqual(3);
    const hud = await page.locator("#measures").textContent();
    expect(hud).toContain("blood lost");
    expect(await page.locator('#bleeds li[data-state="bleeding"] .grade').textContent()).toBe(
      String(s.wounds[0].grade),
    );
    await shot("exercise-1-bleeding");
  });

  // Some thirty page round trips at software WebGL's pace: 346 s on a quiet 2-core machine
  // (the suite's 360 s limit was missed once), so a limit of its own.
  it("suction along the rivulet leaves less blood on screen", async () => {
    await page.evaluate(() => window.bloodstreamDemo!.showCursor(false));
    // Let the rivulet grow 25 mm or more.
    await page.waitForFunction(() => window.bloodstreamDemo!.trackScreen(1).length >= 25, null, { timeout: 240_000 });
    const track = await page.evaluate(() => window.bloodstreamDemo!.trackScreen(1));
    const wound = (await page.evaluate(() => window.bloodstreamDemo!.woundScreen(1)))!;
    // Blood on the organ along the middle of the rivulet (the track runs from the cut down): the
    // wound keeps bleeding while the tip works up to it, so its first stretch re-forms, and the
    // lowest part hangs over the drape, whose puddle keeps growing; neither is counted.
    const middle = track.slice(Math.floor(track.length * 0.35), Math.max(2, Math.ceil(track.length * 0.8)));
    const xs = middle.map((p) => p.x);
    const ys = middle.map((p) => p.y);
    const margin = 15;
    const region = {
      x: Math.min(...xs) - margin,
      y: Math.min(...ys) - margin,
      width: Math.max(...xs) - Math.min(...xs) + 2 * margin,
      height: Math.max(...ys) - Math.min(...ys) + 2 * margin,
    };
    const before = bloodPixels(await shot("exercise-2-before-suction"), [wound], { region });
    await page.evaluate(() => window.bloodstream!.look.fastForward(1)); // the tip's walk up: as little re-forms as may
    await page.keyboard.press("s");
    expect((await state()).tool).toBe("suction");
    await page.evaluate(() => window.bloodstreamDemo!.settings({ suctionRate: 5, suctionRadius: 0.008 }));
    // Up the rivulet from its front to the cut, a moment at each point, then held at the cut,
    // where what the wound gives is taken at once.
    // Eight stops, each a few frames, the pointer jumping from one to the next: under software
    // WebGL each pointer event waits seconds for its frame (three a stop took 18 s), and the
    // stops lie well within the suction's reach of each other.
    const stops = 8;
    const path = Array.from(
      { length: stops },
      (_, i) => track[Math.round(((track.length - 1) * (stops - 1 - i)) / (stops - 1))],
    );
    await page.mouse.move(path[0].x, path[0].y);
    await page.mouse.down();
    for (const p of path.concat(wound)) {
      await page.mouse.move(p.x, p.y);
      await waitExercise(0.1);
    }
    await waitExercise(0.5);
    const after = bloodPixels(await shot("exercise-3-suction-at-the-cut"), [wound], { region });
    await page.mouse.up();
    const s = await state();
    console.log(
      "blood pixels before / during suction",
      before.count,
      after.count,
      "suctioned mL",
      s.totals!.suctionedMl,
    );
    expect(s.totals!.suctionedMl).toBeGreaterThan(0.5);
    expect(s.totals!.suctionSeconds).toBeGreaterThan(1);
    expect(s.totals!.actions.suction).toBe(1);
    // The bleed went on meanwhile (a longer rivulet, a hanging drop): still, clearly less blood.
    expect(before.count).toBeGreaterThan(100);
    expect(after.count).toBeLessThan(before.count * 0.75);
  }, 720_000);

  it("a clip on the bleeding point stops it: haemostasis, and the summary shows the logged totals", async () => {
    await page.evaluate(() => window.bloodstream!.look.fastForward(4));
    await page.evaluate(() => window.bloodstreamDemo!.showCursor(true));
    await page.keyboard.press("k");
    expect((await state()).tool).toBe("clip");
    const wound = (await page.evaluate(() => window.bloodstreamDemo!.woundScreen(1)))!;
    await page.mouse.click(wound.x, wound.y);
    await page.locator("#summary").waitFor({ state: "visible", timeout: 60_000 });
    const s = await state();
    expect(s.wounds[0].state).toBe("clipped");
    expect(s.summary!.reason).toBe("haemostasis");
    expect(s.summary!.haemostasisSeconds).toBeGreaterThan(5);
    summaryTotals = s.summary!.totals;
    await shot("exercise-4-summary");
    const shown = async (key: string) => page.locator(`#summary [data-total="${key}"]`).textContent();
    expect(await shown("lost")).toBe(`${summaryTotals.lostMl.toFixed(1)} mL`);
    expect(await shown("suctioned")).toBe(`${summaryTotals.suctionedMl.toFixed(1)} mL`);
    expect(await shown("actions")).toContain("clip 1");

    const download = page.waitForEvent("download");
    await page.locator("#summary button", { hasText: "download log" }).click();
    const path = join(mkdtempSync(join(tmpdir(), "bloodstream-log-")), "exercise.jsonl");
    await (await download).saveAs(path);
    logText = readFileSync(path, "utf8");
    const lines: LogLine[] = parseLog(logText);
    const sha256 = createHash("sha256").update(readFileSync(ORGAN)).digest("hex");
    expect(lines[0]).toMatchObject({ tool: "start", modelSha256: sha256 });
    expect(organFetches).toBe(1);
    const end = lines[lines.length - 1];
    expect(end.tool).toBe("end");
    expect(end.tool === "end" && end.totals).toEqual(summaryTotals);
    expect(lines.filter((l) => l.tool === "clip")).toHaveLength(1);
    expect(lines.filter((l) => l.tool === "suction").length).toBeGreaterThan(5);
  });

  it("the downloaded log replayed by the CLI gives the same blood loss", () => {
    const dir = mkdtempSync(join(tmpdir(), "bloodstream-replay-"));
    const script = join(dir, "exercise.jsonl");
    writeFileSync(script, logText);
    const r = spawnSync(process.execPath, [BIN, "simulate", ORGAN, "--script", script], { encoding: "utf8" });
    expect(r.stderr).toBe("");
    expect(r.status).toBe(0);
    const last = JSON.parse(r.stdout.trim().split("\n").pop()!) as { totals?: Totals; ledger?: { bled: number } };
    console.log("replayed", last.totals ?? last.ledger, "logged", summaryTotals);
    expect(last.totals?.lostMl ?? last.ledger?.bled).toBe(summaryTotals.lostMl);
    if (last.totals) expect(last.totals.suctionedMl).toBe(summaryTotals.suctionedMl);
  });

  it("logged no console errors", () => {
    expect(browser.problems).toEqual([]);
  });
});
