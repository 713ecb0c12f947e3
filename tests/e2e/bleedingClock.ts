// The demo's bleeding clock (`window.bloodstream.look.bleedingTime()`, simulation seconds),
// which the demo and look tests wait on: under software WebGL a frame steps the blood at most
// 1/20 s and takes a second or more, longer on a loaded machine, so wall time says little.
import type { Page } from "playwright-core";
import type { BloodstreamHook } from "../../web/src/demo/main.js";

declare global {
  interface Window {
    bloodstream?: BloodstreamHook;
  }
}

/** Seconds the page's newest bleeding has run. */
export function bleedingTime(page: Page): Promise<number> {
  return page.evaluate(() => window.bloodstream!.look.bleedingTime());
}

/** Waits until the page's bleeding has run `seconds` in all. */
export async function bleedingReaches(page: Page, seconds: number, timeout = 300_000): Promise<void> {
  await page.waitForFunction((s) => window.bloodstream!.look.bleedingTime() >= s, seconds, { timeout, polling: 200 });
}
