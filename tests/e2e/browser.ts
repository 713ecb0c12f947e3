// Headless Debian Chromium for the end-to-end tests, driven by playwright-core: software
// WebGL (SwiftShader), a throw-away profile, every console error, page error and failed
// HTTP response recorded, and screenshots saved to tests/output/.
import { chromium, type BrowserContext, type CDPSession, type Page } from "playwright-core";
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";

export const OUTPUT = fileURLToPath(new URL("../output/", import.meta.url));
export const CHROMIUM = "/usr/bin/chromium";
export const CHROMIUM_ARGS = [
  "--headless",
  "--no-sandbox",
  "--disable-gpu",
  "--disable-quic",
  "--no-first-run",
  "--disable-background-networking",
  "--disable-component-update",
  "--disable-sync",
  "--use-angle=swiftshader",
  "--enable-unsafe-swiftshader",
];

/** How long an action, a navigation or a `waitForFunction` may wait (ms) unless a test says otherwise. */
const ACTION_TIMEOUT = 120_000;

/** Something the page reported that a test did not ask for. */
export interface Problem {
  kind: "console error" | "page error" | "http error";
  text: string;
  /** The resource or script the message is about ("" when the browser gives none). */
  url: string;
}

export interface Browser {
  context: BrowserContext;
  page: Page;
  /** In the order they happened, since launch. */
  problems: Problem[];
  /** Saves a screenshot of the viewport to tests/output/NAME.png and returns it. */
  shot(name: string): Promise<Buffer>;
  /** Lets the page run for `ms` of wall time (software rendering is slow: be generous). */
  wait(ms: number): Promise<void>;
  close(): Promise<void>;
}

const sessions = new WeakMap<Page, Promise<CDPSession>>();

/**
 * A PNG of the viewport, straight from the DevTools protocol: Playwright's `screenshot()`
 * first hides the caret and waits for fonts and frames, some 7 frames in all, and a frame
 * under software WebGL takes a second or more (8–12 s a shot against 2–3 s).
 */
export async function capture(page: Page): Promise<Buffer> {
  let session = sessions.get(page);
  if (!session) {
    session = page.context().newCDPSession(page);
    sessions.set(page, session);
  }
  const { data } = await (await session).send("Page.captureScreenshot", { format: "png" });
  return Buffer.from(data, "base64");
}

export async function launch(viewport = { width: 960, height: 640 }): Promise<Browser> {
  mkdirSync(OUTPUT, { recursive: true });
  const profile = mkdtempSync(join(tmpdir(), "bloodstream-e2e-"));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: CHROMIUM,
    args: CHROMIUM_ARGS,
    viewport,
    deviceScaleFactor: 1,
  });
  // Every action and navigation waits on a frame of software WebGL, a second or more each, and
  // far more on a loaded machine: Playwright's 30 s defaults ran out on a slow host (a
  // `goto`, a file input). A wait's limit is for a hang, not a measure of speed.
  context.setDefaultTimeout(ACTION_TIMEOUT);
  context.setDefaultNavigationTimeout(ACTION_TIMEOUT);
  const page = context.pages()[0] ?? (await context.newPage());
  const problems: Problem[] = [];
  page.on("console", (m) => {
    if (m.type() === "error") problems.push({ kind: "console error", text: m.text(), url: m.location().url });
  });
  page.on("pageerror", (e) => problems.push({ kind: "page error", text: e.message, url: "" }));
  page.on("response", (r) => {
    if (r.status() >= 400) problems.push({ kind: "http error", text: `HTTP ${r.status()}`, url: r.url() });
  });
  return {
    context,
    page,
    problems,
    async shot(name) {
      const png = await capture(page);
      writeFileSync(join(OUTPUT, `${name}.png`), png);
      return png;
    },
    wait: (ms) => page.waitForTimeout(ms),
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

/** The WebGL 2 renderer's name in this browser, or null without WebGL 2. */
export async function webglRenderer(page: Page): Promise<string | null> {
  return page.evaluate(() => {
    const c = document.createElement("canvas").getContext("webgl2");
    if (!c) return null;
    const info = c.getExtension("WEBGL_debug_renderer_info");
    return info ? String(c.getParameter(info.UNMASKED_RENDERER_WEBGL)) : "webgl2 (renderer hidden)";
  });
}
