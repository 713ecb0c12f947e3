// The demo as an exercise: the tool picked, the exercise running on the organ (free
// practice, or a scenario with its cuts and time limit), the HUD, the tool cursor and the
// marks the tools leave. The Demo calls `beforeStep(dt)` and `afterStep()` around each step
// of the blood, so every held tool acts for exactly the step that is logged.
import type { Vec3 } from "../core/types.js";
import { ToolCursor } from "../exercise/cursor.js";
import { downloadText } from "../exercise/download.js";
import { Exercise, type Wound } from "../exercise/Exercise.js";
import { Hud } from "../exercise/hud.js";
import { ToolMarks } from "../exercise/marks.js";
import { ToolPointer, type SurfaceHit } from "../exercise/pointer.js";
import type { BleedType } from "../exercise/presets.js";
import type { Scenario, ScenarioCut } from "../exercise/scenario.js";
import { stageBridge } from "../exercise/stageBridge.js";
import { toolForKey, toolInfo, type ToolName } from "../exercise/tools.js";
import type { Unit } from "../core/surface.js";
import type { CutOptions, OrganStage } from "../stage/OrganStage.js";

/** What Training reads of the demo. */
export interface TrainingHost {
  stage: OrganStage;
  canvas: HTMLCanvasElement;
  /** The next cut's preset and rate (mL/min of a click-length cut). */
  nextCut(): { type: BleedType; rate: number };
  cutOptions(): CutOptions;
  /** The model shown: its name, unit and SHA-256 (null until known). */
  model(): { name: string; units: Unit; sha256: string | null } | null;
  /** The line that says what the tool does. */
  hint(text: string): void;
  /** A passing message (what just happened, or why nothing did). */
  say(text: string): void;
  error(message: string): void;
}

/** A clip's or burn's size, meters: about a wound's. */
const MARK_SIZE = 0.006;
/** How far from a bleeding point a clip, cautery or pressure still finds it, meters. */
const SOURCE_REACH = 0.008;

export class Training {
  exercise: Exercise | null = null;
  tool: ToolName = "view";
  /** The scenario running or about to start (null: free practice). */
  scenario: { name: string; scenario: Scenario } | null = null;
  /** Screenshots of the blood's area counted in the tests want the cursor hidden. */
  showCursor = true;
  /** Called with each new exercise (the GUI puts its tool settings in). */
  onExercise: ((exercise: Exercise) => void) | null = null;
  readonly hud: Hud;
  private readonly host: TrainingHost;
  private readonly pointer: ToolPointer;
  private readonly cursor = new ToolCursor();
  private readonly marks = new ToolMarks();
  private pending: ScenarioCut[] = [];
  private summaryShown = false;

  constructor(host: TrainingHost) {
    this.host = host;
    host.stage.cutOnClick = false;
    host.stage.scene.add(this.cursor);
    host.stage.model.add(this.marks);
    this.hud = new Hud(document.body, {
      pickTool: (t) => this.pickTool(t),
      remove: (w) => this.remove(w),
      undo: () => this.undo(),
      resetCamera: () => host.stage.resetCamera(),
      start: () => this.startScenario(),
      download: () => this.download(),
      again: () => this.again(),
      closeSummary: () => this.hud.hideSummary(),
    });
    this.pointer = new ToolPointer(host.canvas, {
      tool: () => this.tool,
      exercise: () => this.exercise,
      pick: (x, y) => host.stage.pick(x, y),
      cut: (at, lengthMm) => this.cutNext(at, lengthMm),
      closed: (w, tool) => this.closed(w, tool),
      reach: (tool) => this.reach(tool),
      say: (text) => host.say(text),
      hover: (hit, active) => this.hover(hit, active),
    });
    window.addEventListener("keydown", (e) => this.key(e));
    this.pickTool("view");
  }

  /** A new exercise on the organ shown: the blood and the marks go; a scenario waits for "start". */
  restart(scenario: { name: string; scenario: Scenario } | null = this.scenario): void {
    this.host.stage.reset();
    this.marks.removeAll();
    this.hud.hideSummary();
    this.summaryShown = false;
    this.scenario = scenario;
    this.pending = [];
    const model = this.host.model();
    this.exercise = null;
    if (!model) return;
    if (scenario) {
      this.hud.showIntro(scenario.scenario);
      return;
    }
    this.hud.hideIntro();
    this.exercise = this.newExercise(Infinity);
  }

  /** Starts the scenario shown in the intro: its cuts open on time. */
  startScenario(): void {
    const s = this.scenario;
    if (!s) return;
    this.host.stage.reset();
    this.marks.removeAll();
    this.hud.hideIntro();
    this.exercise = this.newExercise(s.scenario.timeLimit, s.name);
    this.pending = [...s.scenario.cuts].sort((a, b) => a.time - b.time);
    this.openDueCuts();
  }

  pickTool(tool: ToolName): void {
    this.tool = tool;
    this.pointer.configure(this.host.stage.controls, tool);
    this.hud.setTool(tool);
    this.host.hint(toolInfo(tool).hint);
  }

  /** A cut with the next cut's preset at `at` (the model's frame); `lengthMm` of a drag scales its rate. */
  cutNext(at: Vec3, lengthMm?: number): Wound | null {
    const ex = this.exercise;
    if (!ex || ex.finished) {
      this.host.say(this.scenario ? "press start to begin the scenario" : "the exercise is over: try again");
      return null;
    }
    const next = this.host.nextCut();
    return this.guard(() => ex.cut(at, next.type, lengthMm, next.rate));
  }

  undo(): void {
    const ex = this.exercise;
    if (!ex) return;
    const w = this.guard(() => ex.undo());
    if (w) this.marks.removeMarks(`wound ${w.number}`);
    this.host.say(w ? `cut #${w.number} taken away` : "no cut to undo");
  }

  remove(wound: Wound): void {
    this.guard(() => this.exercise?.remove(wound));
    this.marks.removeMarks(`wound ${wound.number}`);
  }

  /** Before the blood steps by `dt`: scenario cuts due, the held tool, the log. */
  beforeStep(dt: number): void {
    const ex = this.exercise;
    if (!ex) return;
    this.guard(() => {
      this.openDueCuts();
      ex.beforeStep(dt);
    });
  }

  afterStep(): void {
    const ex = this.exercise;
    if (!ex) return;
    this.guard(() => ex.afterStep());
    if (ex.summary && !this.summaryShown) {
      this.summaryShown = true;
      this.pointer.end();
      this.hud.showSummary(ex.summary, ex);
    }
  }

  /** The HUD's numbers now. */
  updateHud(): void {
    if (this.exercise) this.hud.update(this.exercise);
  }

  /** Ends the exercise now and shows its summary. */
  finish(): void {
    this.exercise?.finish("finished");
    this.afterStep();
  }

  download(): void {
    const ex = this.exercise;
    if (!ex) return;
    const name = (this.scenario?.name ?? "free-practice").replace(/[^\w-]+/g, "-");
    downloadText(`bloodstream-${name}.jsonl`, ex.log.text());
  }

  private again(): void {
    this.restart();
    if (this.scenario) this.startScenario();
  }

  private newExercise(timeLimit: number, scenario?: string): Exercise | null {
    const model = this.host.model();
    if (!model) return null;
    const bridge = stageBridge(this.host.stage, () => this.host.cutOptions());
    const exercise = new Exercise(bridge, {
      model: model.name,
      units: model.units,
      timeLimit,
      ...(model.sha256 ? { modelSha256: model.sha256 } : {}),
      ...(scenario ? { scenario } : {}),
    });
    this.onExercise?.(exercise);
    return exercise;
  }

  private openDueCuts(): void {
    const ex = this.exercise;
    while (ex && this.pending.length > 0 && this.pending[0].time <= ex.t) {
      const c = this.pending.shift()!;
      ex.cut(c.at, c.type, undefined, c.rate);
    }
  }

  private closed(wound: Wound, tool: "clip" | "cautery"): void {
    const key = `wound ${wound.number}`;
    if (tool === "clip") this.marks.clip(key, wound.position, wound.normal, MARK_SIZE);
    else this.marks.burn(key, wound.position, wound.normal, MARK_SIZE * 0.6);
    this.host.say(`#${wound.number} ${tool === "clip" ? "clipped" : "cauterized"}`);
  }

  private reach(tool: ToolName): number {
    const s = this.exercise?.settings;
    if (tool === "suction") return s?.suctionRadius ?? 0.004;
    if (tool === "gauze") return s?.gauzeRadius ?? 0.012;
    if (toolInfo(tool).onSource) return SOURCE_REACH;
    return 0.002;
  }

  private hover(hit: SurfaceHit | null, active: boolean): void {
    if (!hit || this.tool === "view" || !this.showCursor) return this.cursor.hide();
    this.cursor.show(hit.world, hit.normal, this.reach(this.tool), toolInfo(this.tool).color, active);
  }

  private key(e: KeyboardEvent): void {
    const target = e.target as HTMLElement | null;
    if (target && (target.tagName === "INPUT" || target.tagName === "SELECT" || target.isContentEditable)) return;
    if (e.altKey || e.metaKey) return;
    if (e.key === "z" || (e.ctrlKey && e.key === "z")) {
      e.preventDefault();
      return this.undo();
    }
    if (e.ctrlKey) return;
    if (e.key === "0" || e.key === "Home") return this.host.stage.resetCamera();
    if (e.key === "Escape") return this.pickTool("view");
    const tool = toolForKey(e.key);
    if (tool) this.pickTool(tool);
  }

  /** Runs a core call; a failure is shown, never thrown into the frame loop. */
  private guard<T>(fn: () => T): T | null {
    try {
      return fn();
    } catch (e) {
      this.host.error(e instanceof Error ? e.message : String(e));
      return null;
    }
  }
}
