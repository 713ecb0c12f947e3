// The demo page: `npm start` serves it. Loads the WASM core and the default organ,
// wires the GUI, the file picker / drop, and a small test hook (see below).
import GUI from "lil-gui";
import type { LoadProgress } from "../core/fetch.js";
import { LoadProgressBar } from "../stage/progressBar.js";
import { initCore } from "../core/wasm.js";
import { fetchSurface } from "../core/fetch.js";
import { Demo, DEFAULT_PARAMS } from "./Demo.js";
import { errorMessage } from "../core/errors.js";
import { surfaceFromFiles } from "./files.js";

/** Where the organ shown came from: loaded again when the units change. */
type ModelSource = { url: URL; name: string } | { files: File[] };

/**
 * Test hook for the end-to-end test, on `window.bloodstream`:
 *   ready               true once the default organ is shown and cuts work
 *   error               the message shown to the user, or null
 *   organScreenCenter() client px of the organ's middle (a point that hits it), or null
 *   organScreenBox()    client px box of the organ's projected bounds, or null
 *   hits(x, y)          whether a click at client px (x, y) would land on the organ
 *   normalAt(x, y)      the world normal of the organ there ([x, y, z]), or null
 *   sourceCount()       cuts made so far (all layers)
 *   stats()             tiles, static tiles, polygonizations, fps, …
 */
export interface BloodstreamHook {
  ready: boolean;
  error: string | null;
  organScreenCenter(): { x: number; y: number } | null;
  organScreenBox(): { left: number; top: number; right: number; bottom: number } | null;
  hits(x: number, y: number): boolean;
  normalAt(x: number, y: number): [number, number, number] | null;
  sourceCount(): number;
  stats(): ReturnType<Demo["stats"]>;
}

declare global {
  interface Window {
    bloodstream?: BloodstreamHook;
  }
}

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const statusEl = $("status");
const errorEl = $("error");
const eventEl = $("event");
const fileInput = $<HTMLInputElement>("file");
const progress = new LoadProgressBar($("view"));

let hook: BloodstreamHook | undefined;
let shownSource: ModelSource | null = null;

function showError(message: string | null): void {
  if (hook) hook.error = message;
  errorEl.hidden = message === null;
  errorEl.querySelector("span")!.textContent = message ?? "";
}
errorEl.querySelector("button")!.addEventListener("click", () => showError(null));

async function main(): Promise<void> {
  let demo: Demo;
  try {
    const ui = { status: (t: string) => (statusEl.textContent = t), error: showError, event: showEvent };
    demo = new Demo($("view"), ui);
  } catch (e) {
    statusEl.textContent = "not loaded";
    showError(`WebGL is not available: ${errorMessage(e)}`);
    return;
  }
  hook = {
    ready: false,
    error: null,
    organScreenCenter: () => demo.organScreenCenter(),
    organScreenBox: () => demo.organScreenBox(),
    hits: (x, y) => demo.stage.pick(x, y) !== null,
    normalAt: (x, y) => demo.stage.pick(x, y)?.normal.toArray() ?? null,
    sourceCount: () => demo.sourceCount,
    stats: () => demo.stats(),
  };
  window.bloodstream = hook;
  setupGui(demo);
  setupFiles(demo);

  try {
    await initCore();
  } catch (e) {
    demo.idleStatus = statusEl.textContent = "not loaded";
    showError(`could not load the WASM core (run \`npm run build\`): ${errorMessage(e)}`);
    return;
  }
  // public/organ.glb, next to the page (relative: the built site works from any folder).
  const shown = await show(demo, { url: new URL("organ.glb", document.baseURI), name: "organ.glb" });
  if (shown) hook.ready = true;
  else demo.idleStatus = statusEl.textContent = "no organ: open a model";
}

/** Loads a model from `source` with the units chosen and shows it; false (with a message) when it fails. */
async function show(demo: Demo, source: ModelSource): Promise<boolean> {
  const units = demo.params.units;
  try {
    if ("url" in source) {
      // Load progress (the stage's bar): the surface is built in a worker, the page stays live.
      const onProgress = (p: LoadProgress) => progress.show(p);
      const surface = await fetchSurface(source.url, { units, onProgress }).finally(() => progress.hide());
      demo.setSurface(surface, source.name);
    } else {
      const { surface, name } = await surfaceFromFiles(source.files, { units });
      demo.setSurface(surface, name);
    }
    shownSource = source;
    showError(null);
    return true;
  } catch (e) {
    const name = "url" in source ? source.name : source.files.map((f) => f.name).join(", ");
    showError(`could not load ${name}: ${errorMessage(e)}`);
    return false;
  }
}

function showEvent(text: string): void {
  eventEl.textContent = text;
}

function setupGui(demo: Demo): void {
  const p = demo.params;
  const gui = new GUI({ title: "bloodstream" });
  const changed = () => demo.bleedingOptionsChanged();
  const reload = () => {
    if (shownSource) void show(demo, shownSource);
  };
  gui.add(p, "units", ["auto", "m", "cm", "mm"]).name("model units").onChange(reload);
  const cuts = gui.addFolder("new cuts");
  cuts.add(p, "c1", 0.005, 0.2, 0.001).name("c1 (m/s)").onChange(changed);
  cuts.add(p, "c2", 0, 4, 0.05).name("c2").onChange(changed);
  cuts.add(p, "speedModel", ["closed-form", "inertial"]).name("speed model").onChange(changed);
  cuts.add(p, "drag", 0.5, 40, 0.5).name("drag (1/s, inertial)").onChange(changed);
  cuts.add(p, "ballRadiusMm", 0.5, 5, 0.1).name("ball radius (mm)").onChange(changed);
  cuts.add(p, "spacing", 0.05, 0.33, 0.01).name("spacing (× radius)").onChange(changed);
  const blood = gui.addFolder("blood");
  blood.add(p, "bleedRate", 0.2, 60, 0.1).name("bleed rate of new cuts (mL/min)");
  blood.add(p, "paused").name("pause");
  blood.add({ reset: () => demo.reset() }, "reset").name("reset (clear all blood)");
  const organ = gui.addFolder("turn organ");
  const turn = () => demo.setTurn(p.yaw, p.pitch);
  organ.add(p, "yaw", -180, 180, 1).name("yaw (°)").onChange(turn);
  organ.add(p, "pitch", -90, 90, 1).name("pitch (°)").onChange(turn);
  organ.add({ open: () => fileInput.click() }, "open").name("open model…");
  gui
    .add(
      {
        defaults: () => {
          const units = p.units;
          Object.assign(p, DEFAULT_PARAMS);
          turn();
          changed();
          if (p.units !== units) reload();
          gui.controllersRecursive().forEach((c) => c.updateDisplay());
        },
      },
      "defaults",
    )
    .name("defaults");
}

function setupFiles(demo: Demo): void {
  const load = async (files: File[]) => {
    if (files.length > 0) await show(demo, { files });
  };
  $("open").addEventListener("click", () => fileInput.click());
  fileInput.addEventListener("change", () => {
    void load([...(fileInput.files ?? [])]);
    fileInput.value = "";
  });
  const overlay = $("drop");
  let depth = 0;
  window.addEventListener("dragenter", (e) => {
    e.preventDefault();
    depth++;
    overlay.hidden = false;
  });
  window.addEventListener("dragleave", () => {
    depth = Math.max(0, depth - 1);
    if (depth === 0) overlay.hidden = true;
  });
  window.addEventListener("dragover", (e) => e.preventDefault());
  window.addEventListener("drop", (e) => {
    e.preventDefault();
    depth = 0;
    overlay.hidden = true;
    void load([...(e.dataTransfer?.files ?? [])]);
  });
}

void main();
