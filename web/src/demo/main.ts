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
import { sha256Hex } from "../exercise/download.js";
import { BUILT_IN_SCENARIOS, fetchScenario, type Scenario } from "../exercise/scenario.js";
import { BLEED_TYPES, bleedLabel, type BleedType } from "../exercise/presets.js";
import { TOOLS, type ToolName } from "../exercise/tools.js";
import { exerciseHook, type BloodstreamDemoHook } from "./hook.js";

/** Where the organ shown came from: loaded again when the units change. */
type ModelSource = { url: URL; name: string } | { files: File[] };

/**
 * Test hook for the end-to-end test, on `window.bloodstream`:
 *   ready               true once the default organ is shown and cuts work
 *   error               the message shown to the user, or null
 *   organScreenCenter() client px of the organ's middle (a point that hits it), or null
 *   organScreenBox()    client px box of the organ's projected bounds, or null
 *   hits(x, y)          whether a click at client px (x, y) would land on the organ
 *   cuttable(x, y)      whether it would cut: it lands on the organ and no panel covers the canvas there
 *   normalAt(x, y)      the world normal of the organ there ([x, y, z]), or null
 *   sourceCount()       cuts made so far (all layers)
 *   stats()             tiles, static tiles, polygonizations, fps, …
 *   shaderPrograms()    shader programs the renderer has compiled (a first cut should add none)
 *   look                for the screenshots (npm run shots): turn(yaw°, pitch°[, roll°]), pause(on), reset() the blood,
 *                       ageScale(×) the ageing time-lapse, fastForward(n) bleeding updates
 *                       per frame, bleedingTime() in seconds, floorBlood() mL on the drape,
 *                       viewCosine(x, y) |cos| of the angle between the organ's normal there and the
 *                       ray to the eye (0: seen edge-on), or null off the organ; showBlood(on) shows or
 *                       hides the blood on the organ (where it is: the pixels that change), cutModel([x, y, z])
 *                       cuts at the surface point closest to a point of the model's frame (m)
 */
export interface BloodstreamHook {
  ready: boolean;
  error: string | null;
  organScreenCenter(): { x: number; y: number } | null;
  organScreenBox(): { left: number; top: number; right: number; bottom: number } | null;
  hits(x: number, y: number): boolean;
  cuttable(x: number, y: number): boolean;
  normalAt(x: number, y: number): [number, number, number] | null;
  sourceCount(): number;
  stats(): ReturnType<Demo["stats"]>;
  shaderPrograms(): number;
  look: {
    turn(yaw: number, pitch: number, roll?: number): void;
    pause(paused: boolean): void;
    reset(): void;
    ageScale(scale: number): void;
    fastForward(updates: number): void;
    bleedingTime(): number;
    /** The preset of the next cut (capillary, venous, arterial-pulsatile). */
    bleed(type: BleedType): void;
    floorBlood(): number;
    viewCosine(x: number, y: number): number | null;
    showBlood(visible: boolean): void;
    cutModel(at: [number, number, number]): boolean;
  };
}

declare global {
  interface Window {
    bloodstream?: BloodstreamHook;
    /** The exercise's test hook: see hook.ts. */
    bloodstreamDemo?: BloodstreamDemoHook;
  }
}

const $ = <T extends HTMLElement>(id: string) => document.getElementById(id) as T;
const statusEl = $("status");
const errorEl = $("error");
const eventEl = $("event");
const hintEl = $("hint");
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
    const ui = {
      status: (t: string) => (statusEl.textContent = t),
      hint: (t: string) => (hintEl.textContent = t),
      error: showError,
      event: showEvent,
    };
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
    cuttable: (x, y) => document.elementFromPoint(x, y) === demo.renderer.domElement && demo.stage.pick(x, y) !== null,
    normalAt: (x, y) => demo.stage.pick(x, y)?.normal.toArray() ?? null,
    sourceCount: () => demo.sourceCount,
    stats: () => demo.stats(),
    shaderPrograms: () => demo.renderer.info.programs?.length ?? 0,
    look: {
      turn: (yaw, pitch, roll = demo.params.roll) => demo.stage.turn(yaw, pitch, roll),
      pause: (paused) => (demo.params.paused = paused),
      reset: () => demo.reset(),
      ageScale: (scale) => (demo.stage.bloodAgeScale = scale),
      fastForward: (updates) => (demo.stage.fastForward = updates),
      bleedingTime: () => demo.stage.bleedingTime,
      bleed: (type) => demo.setBleedType(type),
      floorBlood: () => demo.stage.floorPools.volume,
      viewCosine: (x, y) => {
        const hit = demo.stage.pick(x, y);
        return hit ? Math.abs(hit.normal.dot(demo.stage.camera.position.clone().sub(hit.world).normalize())) : null;
      },
      showBlood: (visible) => demo.stage.showBlood(visible),
      cutModel: (at) => {
        try {
          demo.stage.cut(at);
          return true;
        } catch {
          return false;
        }
      },
    },
  };
  window.bloodstream = hook;
  window.bloodstreamDemo = exerciseHook(demo, (name) => startScenario(demo, name));
  setupFiles(demo);

  try {
    await initCore();
  } catch (e) {
    demo.idleStatus = statusEl.textContent = "not loaded";
    showError(`could not load the WASM core (run \`npm run build\`): ${errorMessage(e)}`);
    return;
  }
  // The bleed presets are the core's: the panel is made once it is loaded.
  demo.setBleedType(demo.params.bleedType);
  const panel = setupGui(demo).domElement;
  demo.fitView(panel);
  keepBarBeside(panel);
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
      // The file's own bytes are hashed for the log, as loaded (not fetched a second time).
      let bytes: Uint8Array<ArrayBuffer> | undefined;
      const onBytes = (fetched: Uint8Array<ArrayBuffer>) => (bytes = fetched);
      const surface = await fetchSurface(source.url, { units, onProgress, onBytes }).finally(() => progress.hide());
      await demo.setSurface(surface, source.name, bytes ? await hashOf(Promise.resolve(bytes)) : null);
    } else {
      const { surface, name } = await surfaceFromFiles(source.files, { units });
      const file = source.files.find((f) => f.name === name);
      await demo.setSurface(surface, name, file ? await hashOf(file.arrayBuffer()) : null);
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

/** The model file's SHA-256 for the log (null when it cannot be had: the log then names the model only). */
async function hashOf(bytes: Promise<BufferSource>): Promise<string | null> {
  try {
    return await sha256Hex(await bytes);
  } catch {
    return null;
  }
}

/**
 * Ends the top bar left of the settings panel, so its text wraps there instead of running
 * under it, and starts the HUD's column below the bar, however many lines it takes.
 */
function keepBarBeside(panel: Element): void {
  const bar = $("bar");
  // On a phone the folded panel is a title bar; the bar's text wraps at the screen's edge.
  const place = () => {
    const left = panel.getBoundingClientRect().left;
    bar.style.right = `${innerWidth > 640 && left > 0 ? Math.max(12, innerWidth - left + 12) : 12}px`;
  };
  place();
  addEventListener("resize", place);
  const below = () =>
    document.documentElement.style.setProperty("--hud-top", `${bar.getBoundingClientRect().bottom + 8}px`);
  new ResizeObserver(below).observe(bar);
}

function showEvent(text: string): void {
  eventEl.textContent = text;
}

/** Loads a built-in scenario (public/scenarios/NAME.json), its model if another is shown, and shows its brief. */
async function startScenario(demo: Demo, name: string | null): Promise<boolean> {
  if (name === null) {
    demo.training.restart(null);
    return true;
  }
  let scenario: Scenario;
  try {
    scenario = await fetchScenario(new URL(`scenarios/${name}.json`, document.baseURI));
  } catch (e) {
    showError(errorMessage(e));
    return false;
  }
  demo.params.units = scenario.units;
  const units = demo.stage.info?.units;
  if (demo.stage.name !== scenario.model || (scenario.units !== "auto" && units !== scenario.units)) {
    const shown = await show(demo, { url: new URL(scenario.model, document.baseURI), name: scenario.model });
    if (!shown) return false;
  }
  demo.setTurn(scenario.turn.pitch, scenario.turn.roll);
  demo.training.restart({ name, scenario });
  return true;
}

function setupGui(demo: Demo): GUI {
  const p = demo.params;
  const gui = new GUI({ title: "bloodstream" });
  // On a phone the panel would cover the organ: it starts folded.
  if (window.innerWidth < 700) gui.close();
  const changed = () => demo.bleedingOptionsChanged();
  const reload = () => {
    if (shownSource) void show(demo, shownSource);
  };
  const refresh = () => gui.controllersRecursive().forEach((c) => c.updateDisplay());

  const exercise = gui.addFolder("exercise");
  const names: Record<string, string> = { "free practice": "" };
  for (const n of BUILT_IN_SCENARIOS) names[n.replace(/-/g, " ")] = n;
  // The controls show what the page runs (a scenario or tool picked elsewhere too).
  const pick = {
    get scenario(): string {
      return demo.training.scenario?.name ?? "";
    },
    set scenario(_: string) {},
  };
  exercise
    .add(pick, "scenario", names)
    .name("scenario")
    .onChange((n: string) => void startScenario(demo, n === "" ? null : n))
    .listen();
  exercise.add({ finish: () => demo.training.finish() }, "finish").name("finish: show the summary");
  exercise.add({ download: () => demo.training.download() }, "download").name("download event log");
  const tools = exercise.addFolder("tool settings").close();
  const tool = {
    get name(): ToolName {
      return demo.training.tool;
    },
    set name(t: ToolName) {
      demo.training.pickTool(t);
    },
  };
  tools
    .add(tool, "name", Object.fromEntries(TOOLS.map((t) => [`${t.label} (${t.key.toUpperCase()})`, t.name])))
    .name("tool")
    .listen();
  const settings = () => demo.training.exercise?.settings;
  const s = { suction: 0.5, tipMm: 4, gauzeMm: 12, capacity: 5, pressure: 0.1 };
  const apply = () => {
    const x = settings();
    if (!x) return;
    Object.assign(x, {
      suctionRate: s.suction,
      suctionRadius: s.tipMm / 1000,
      gauzeRadius: s.gauzeMm / 1000,
      gauzeCapacity: s.capacity,
      pressureFactor: s.pressure,
    });
  };
  demo.training.onExercise = apply;
  tools.add(s, "suction", 0.05, 5, 0.05).name("suction (mL/s)").onChange(apply);
  tools.add(s, "tipMm", 1, 15, 0.5).name("suction tip radius (mm)").onChange(apply);
  tools.add(s, "gauzeMm", 4, 30, 1).name("gauze radius (mm)").onChange(apply);
  tools.add(s, "capacity", 0.5, 20, 0.5).name("gauze holds (mL)").onChange(apply);
  tools.add(s, "pressure", 0, 1, 0.05).name("pressure: rate × (held)").onChange(apply);

  const cuts = gui.addFolder("for the next cut");
  const labels = Object.fromEntries(BLEED_TYPES.map((t) => [bleedLabel(t), t]));
  cuts
    .add(p, "bleedType", labels)
    .name("bleed")
    .onChange((t: BleedType) => {
      demo.setBleedType(t);
      refresh();
    });
  cuts.add(p, "bleedRate", 0.2, 120, 0.1).name("rate (mL/min)");
  const advanced = cuts.addFolder("advanced (starts a new layer)").close();
  advanced.add(p, "c1", 0.005, 0.2, 0.001).name("c1 (m/s)").onChange(changed);
  advanced.add(p, "c2", 0, 4, 0.05).name("c2").onChange(changed);
  advanced.add(p, "speedModel", ["closed-form", "inertial"]).name("speed model").onChange(changed);
  advanced.add(p, "drag", 0.5, 40, 0.5).name("drag (1/s, inertial)").onChange(changed);
  advanced.add(p, "ballRadiusMm", 0.5, 5, 0.1).name("ball radius (mm)").onChange(changed);
  advanced.add(p, "spacing", 0.05, 0.33, 0.01).name("spacing (× radius)").onChange(changed);

  const blood = gui.addFolder("for all blood, now");
  blood.add(p, "paused").name("pause");
  blood.add(demo.stage, "bloodAgeScale", 1, 120, 1).name("ageing time-lapse (×)");
  blood.add({ reset: () => demo.reset() }, "reset").name("reset (clear all blood, new exercise)");

  const organ = gui.addFolder("organ and view");
  const turn = () => demo.setTurn(p.pitch, p.roll);
  organ.add(p, "pitch", -90, 90, 1).name("pitch (°)").onChange(turn).listen();
  organ.add(p, "roll", -180, 180, 1).name("roll (°)").onChange(turn).listen();
  organ.add({ reset: () => demo.stage.resetCamera() }, "reset").name("reset camera (0)");
  organ.add(p, "units", ["auto", "m", "cm", "mm"]).name("model units").onChange(reload);
  organ.add({ open: () => fileInput.click() }, "open").name("open model…");
  gui.add(p, "debug").name("debug: tile statistics");
  gui
    .add(
      {
        defaults: () => {
          const units = p.units;
          Object.assign(p, DEFAULT_PARAMS);
          demo.setBleedType(p.bleedType);
          turn();
          changed();
          if (p.units !== units) reload();
          refresh();
        },
      },
      "defaults",
    )
    .name("defaults");
  return gui;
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
