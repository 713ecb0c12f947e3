// A host page in headless Chromium, watched: every CSP violation and every WebGL context
// the page makes are recorded by a script that runs before the page's own.
import type { Page } from "playwright-core";
import { launch, type Browser } from "../e2e/browser.js";

export interface Violation {
  directive: string;
  blocked: string;
  source: string;
}

declare global {
  interface Window {
    cspViolations: Violation[];
    /** WebGL contexts made so far that are not lost. */
    liveWebglContexts(): number;
  }
}

/** Launches Chromium with the watchers installed. */
export async function launchWatched(viewport = { width: 960, height: 640 }): Promise<Browser> {
  const browser = await launch(viewport);
  await browser.page.addInitScript(() => {
    const violations: Violation[] = (window.cspViolations = []);
    document.addEventListener("securitypolicyviolation", (e) =>
      violations.push({ directive: e.violatedDirective, blocked: e.blockedURI, source: e.sourceFile }),
    );
    const contexts: (WebGLRenderingContext | WebGL2RenderingContext)[] = [];
    const getContext = HTMLCanvasElement.prototype.getContext;
    HTMLCanvasElement.prototype.getContext = function (this: HTMLCanvasElement, ...args: unknown[]) {
      const context = (getContext as (...a: unknown[]) => RenderingContext | null).apply(this, args);
      const gl = context as WebGLRenderingContext | null;
      const isWebgl = context instanceof WebGLRenderingContext || context instanceof WebGL2RenderingContext;
      if (gl && isWebgl && !contexts.includes(gl)) contexts.push(gl);
      return context;
    } as typeof getContext;
    window.liveWebglContexts = () => contexts.filter((c) => !c.isContextLost()).length;
  });
  return browser;
}

/**
 * Proves the page's policy is enforced: an injected <style> element is refused. What the
 * refusal logs is taken out of the records again (it is this probe's, not the page's).
 */
export async function styleInjectionIsBlocked(browser: Browser): Promise<boolean> {
  const logged = browser.problems.length;
  const blocked = await browser.page.evaluate(async () => {
    const before = window.cspViolations.length;
    const style = document.createElement("style");
    style.textContent = "body { outline: 1px solid red; }";
    document.head.append(style);
    await new Promise((resolve) => setTimeout(resolve, 50));
    const refused = window.cspViolations.slice(before).some((v) => v.directive.startsWith("style-src"));
    const applied = getComputedStyle(document.body).outlineStyle === "solid";
    style.remove();
    window.cspViolations.length = before;
    return refused && !applied;
  });
  const mine = browser.problems.slice(logged).filter((p) => /inline style violates/.test(p.text));
  for (const p of mine) browser.problems.splice(browser.problems.indexOf(p), 1);
  return blocked;
}

/** A client point on the organ of `<bloodstream-organ id=…>`, near its middle, or null. */
export async function organPoint(page: Page, id: string): Promise<{ x: number; y: number } | null> {
  return page.evaluate((id) => {
    const organ = document.getElementById(id) as HTMLElement & { pick(x: number, y: number): unknown };
    const box = organ.getBoundingClientRect();
    const cx = box.left + box.width / 2;
    const cy = box.top + box.height / 2;
    for (let r = 0; r < Math.min(box.width, box.height) / 2; r += 8) {
      for (let a = 0; a < 2 * Math.PI; a += Math.PI / 4) {
        const p = { x: Math.round(cx + r * Math.cos(a)), y: Math.round(cy + r * Math.sin(a)) };
        if (organ.pick(p.x, p.y)) return p;
        if (r === 0) break;
      }
    }
    return null;
  }, id);
}
