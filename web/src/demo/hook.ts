// The exercise's test hook, on `window.bloodstreamDemo`: what the end-to-end test reads
// and does (the same actions the HUD and the pointer take).
//   state()             tool, exercise clock, totals, bleeds, summary (plain data)
//   scenario(name)      loads a built-in scenario (null: free practice), resolves when its brief shows
//   start()             starts the scenario shown
//   pickTool(name)      as the tool bar does
//   settings(partial)   the tool settings (suction mL/s, radii in meters, …)
//   woundScreen(n)      client px of bleed #n, or null
//   trackScreen(n)      client px along bleed #n's rivulet, from the cut to its front
//   log()               the event log (JSON lines) as downloaded
//   showCursor(on)      the tool ring (hidden for pixel counts)
//   finish()            ends the exercise (the summary shows)
import { Vector3 } from "three";
import type { Vec3 } from "../core/types.js";
import type { ExerciseSettings, Summary, WoundState } from "../exercise/Exercise.js";
import type { Totals } from "../exercise/log.js";
import type { ToolName } from "../exercise/tools.js";
import { toClient, type ClientPoint } from "../stage/screen.js";
import type { Demo } from "./Demo.js";

export interface DemoState {
  tool: ToolName;
  /** An exercise is running (free practice, or a scenario after "start"). */
  running: boolean;
  scenario: string | null;
  t: number;
  elapsed: number;
  totals: Totals | null;
  rateNow: number;
  wounds: { number: number; state: WoundState; grade: number; rate: number; type: string }[];
  holding: { tool: ToolName; full: number } | null;
  summary: Summary | null;
}

export interface BloodstreamDemoHook {
  state(): DemoState;
  scenario(name: string | null): Promise<boolean>;
  start(): void;
  pickTool(tool: ToolName): void;
  settings(partial: Partial<ExerciseSettings>): void;
  woundScreen(n: number): ClientPoint | null;
  trackScreen(n: number): ClientPoint[];
  log(): string | null;
  showCursor(on: boolean): void;
  finish(): void;
}

export function exerciseHook(demo: Demo, scenario: (name: string | null) => Promise<boolean>): BloodstreamDemoHook {
  const training = demo.training;
  const screen = (p: Vec3): ClientPoint =>
    toClient(demo.stage.model.localToWorld(new Vector3(...p)), demo.stage.camera, demo.renderer.domElement);
  const wound = (n: number) => training.exercise?.wounds.find((w) => w.number === n) ?? null;
  return {
    state: () => {
      const ex = training.exercise;
      return {
        tool: training.tool,
        running: ex !== null,
        scenario: training.scenario?.name ?? null,
        t: ex?.t ?? 0,
        elapsed: ex?.elapsed ?? 0,
        totals: ex?.currentTotals ?? null,
        rateNow: ex?.rateNow ?? 0,
        wounds: (ex?.wounds ?? []).map((w) => ({
          number: w.number,
          state: w.state,
          grade: w.grade,
          rate: w.rate,
          type: w.type,
        })),
        holding: ex?.holding ?? null,
        summary: ex?.summary ?? null,
      };
    },
    scenario,
    start: () => training.startScenario(),
    pickTool: (tool) => training.pickTool(tool),
    settings: (partial) => {
      if (training.exercise) Object.assign(training.exercise.settings, partial);
    },
    woundScreen: (n) => {
      const w = wound(n);
      return w ? screen(w.position) : null;
    },
    trackScreen: (n) => wound(n)?.track.map(screen) ?? [],
    log: () => training.exercise?.log.text() ?? null,
    showCursor: (on) => {
      training.showCursor = on;
    },
    finish: () => training.finish(),
  };
}
