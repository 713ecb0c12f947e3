// The exercise's files, without a browser: the built-in scenarios parse, a wrong scenario
// says what is wrong and where, the event log's reader refuses what it cannot replay, and a
// logged exercise replays to the same blood.
import { describe, expect, it } from "vitest";
import { readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { BUILT_IN_SCENARIOS, parseScenario } from "../../web/src/exercise/scenario.js";
import { ExerciseLog, LOG_VERSION, parseLog } from "../../web/src/exercise/log.js";
import { Exercise, type ExerciseStage } from "../../web/src/exercise/Exercise.js";
import { replayLog } from "../../web/src/exercise/replay.js";
import { Bleeding, initCore, Surface, type Vec3 } from "../../web/src/core/node.js";

const ORGAN = fileURLToPath(new URL("../../public/organ.glb", import.meta.url));

const scenarioText = (name: string) =>
  readFileSync(fileURLToPath(new URL(`../../public/scenarios/${name}.json`, import.meta.url)), "utf8");

const GOOD = {
  name: "t",
  model: "organ.glb",
  timeLimit: 60,
  cuts: [{ at: [0, 0.1, 0], type: "venous" }],
};
const bad = (patch: object) => () => parseScenario(JSON.stringify({ ...GOOD, ...patch }), "bad.json");

describe("scenarios", () => {
  it("the three built-in scenarios parse, with their cuts' types", () => {
    const types = BUILT_IN_SCENARIOS.map((n) => parseScenario(scenarioText(n), n).cuts.map((c) => c.type));
    expect(types).toEqual([["capillary"], ["venous", "capillary"], ["arterial-pulsatile"]]);
  });

  it("fills the defaults: units auto, no turn, cuts at time 0", () => {
    const s = parseScenario(JSON.stringify(GOOD));
    expect(s.units).toBe("auto");
    expect(s.turn).toEqual({ pitch: 0, roll: 0 });
    expect(s.cuts[0]).toEqual({ at: [0, 0.1, 0], type: "venous", time: 0 });
  });

  it("names the file and the field that is wrong", () => {
    expect(() => parseScenario("{", "x.json")).toThrow(/^x\.json: not JSON/);
    expect(bad({ cuts: [] })).toThrow("bad.json: cuts is empty");
    expect(bad({ cuts: [{ at: [0, 1], type: "venous" }] })).toThrow("cuts[0].at must be a point [x, y, z]");
    expect(bad({ cuts: [{ at: [0, 0, 0], type: "arterial" }] })).toThrow(
      'cuts[0].type must be one of capillary, venous, arterial-pulsatile, got "arterial"',
    );
    expect(bad({ cuts: [{ at: [0, 0, 0], type: "venous", rate: -1 }] })).toThrow(
      "cuts[0].rate (mL/min) must be a number",
    );
    expect(bad({ timeLimit: 0 })).toThrow("timeLimit (seconds) must be a number in [1, 3600], got 0");
    expect(bad({ colour: "red" })).toThrow('unknown field "colour"');
    expect(bad({ turn: { yaw: 3 } })).toThrow('unknown field "turn.yaw"');
    expect(bad({ units: "inch" })).toThrow("units must be one of m, cm, mm, auto");
  });

  it("refuses a model outside the page's folder or behind a URL", () => {
    for (const model of ["../secret.glb", "/etc/organ.glb", "https://x.org/a.glb", "a/../../b.glb", "organ.exe"]) {
      expect(bad({ model }), model).toThrow("model must be a .glb, .gltf, .stl or .obj file next to the page");
    }
    expect(parseScenario(JSON.stringify({ ...GOOD, model: "organs/liver.stl" })).model).toBe("organs/liver.stl");
  });
});

describe("event log", () => {
  it("writes JSON lines that read back, steps batched, the clock the sum of the steps", () => {
    const log = new ExerciseLog();
    log.add({ tool: "start", version: LOG_VERSION, model: "organ.glb", units: "m" });
    log.step(0.05);
    log.step(0.025);
    log.add({ tool: "clip", layer: 0, source: 0, position: [0, 0, 0] });
    log.step(0.05);
    const lines = parseLog(log.text());
    expect(lines.map((l) => l.tool)).toEqual(["start", "step", "clip", "step"]);
    expect(lines[1]).toEqual({ t: 0, tool: "step", dt: [0.05, 0.025] });
    expect(lines[2].t).toBe(0.05 + 0.025);
  });

  it("says which line is wrong and why", () => {
    const start = JSON.stringify({ t: 0, tool: "start", version: LOG_VERSION, model: "m.glb", units: "m" });
    expect(() => parseLog(`${start}\n{nope`)).toThrow(/^log line 2: not JSON/);
    expect(() => parseLog(`${start}\n{"t":0,"tool":"laser"}`)).toThrow('log line 2: unknown tool "laser"');
    expect(() => parseLog(`${start}\n{"t":0,"tool":"clip","layer":0}`)).toThrow(
      'log line 2: a "clip" line needs "source"',
    );
    expect(() => parseLog(`${start}\n{"t":0,"tool":"step","dt":[2]}`)).toThrow(
      "dt must be a list of seconds in [0, 1]",
    );
    expect(() => parseLog('{"t":0,"tool":"lift"}')).toThrow('the first line must be a "start" line');
    expect(() => parseLog(start.replace(`"version":${LOG_VERSION}`, '"version":99'))).toThrow("version 99");
  });
});

describe("a logged exercise replays to the same blood", () => {
  it("suction, pressure, a clip and an undone cut: the replay's totals and ledger equal the log's, to the bit", async () => {
    await initCore();
    const surface = Surface.fromBytes(new Uint8Array(readFileSync(ORGAN)), { units: "auto" });
    const bleeding = new Bleeding(surface, {});
    try {
      // The stage as the demo's BleedingView drives it: one layer, world down followed before each step and cut.
      let down: Vec3 = [0, -1, 0];
      let taken: Vec3 = [0, -1, 0];
      const follow = () => {
        if ((down[0] - taken[0]) ** 2 + (down[1] - taken[1]) ** 2 + (down[2] - taken[2]) ** 2 < 1e-18) return;
        taken = down;
        bleeding.setGravity(down);
      };
      const stage: ExerciseStage = {
        bleedings: () => [bleeding],
        cut: (at, flow) => {
          follow();
          bleeding.addSource(at, flow);
        },
        cutOptions: () => ({}),
        down: () => down,
      };
      const ex = new Exercise(stage, { model: "organ.glb", units: "m", timeLimit: Infinity });
      const step = (dt: number) => {
        ex.beforeStep(dt);
        follow();
        bleeding.step(dt);
        ex.afterStep();
      };
      const artery = ex.cut([0, 0.1743, 0.0152], "arterial-pulsatile");
      const ooze = ex.cut([-0.0212, 0.1811, 0.0077], "capillary", 20);
      for (let k = 0; k < 40; k++) step(k % 2 ? 1 / 20 : 1 / 30);
      // The organ turns (pitch and roll): new blood runs toward the new down.
      const g = [0.3, -1, 0.1];
      const n = Math.hypot(...g);
      down = [g[0] / n, g[1] / n, g[2] / n];
      for (let k = 0; k < 20; k++) step(1 / 20);
      ex.hold("suction", artery.track[Math.floor(artery.track.length / 2)]);
      for (let k = 0; k < 20; k++) step(1 / 25);
      ex.lift();
      ex.press(ooze);
      for (let k = 0; k < 10; k++) step(1 / 20);
      ex.release();
      const extra = ex.cut([0.0253, 0.1696, 0.0081], "venous");
      step(1 / 20);
      ex.remove(extra);
      ex.close(artery, "clip");
      ex.close(ooze, "cautery");
      step(1 / 20);
      const summary = ex.summary ?? ex.finish();
      expect(summary.reason).toBe("haemostasis");
      expect(summary.totals.suctionedMl).toBeGreaterThan(0);
      expect(parseLog(ex.log.text()).filter((l) => l.tool === "gravity")).toHaveLength(2);
      expect(summary.totals.actions).toEqual({ cut: 3, suction: 1, pressure: 1, remove: 1, clip: 1, cautery: 1 });

      // The undone cut's blood went with it: it is not blood the trainee lost.
      const ledger = ex.ledger();
      expect(ledger.removed).toBeGreaterThan(0);
      expect(summary.totals.lostMl).toBe(ledger.bled - ledger.removed);

      const replay = replayLog(surface, parseLog(ex.log.text()));
      expect(replay.logged).toEqual(summary.totals);
      expect(replay.totals).toEqual(summary.totals);
      expect(replay.ledger).toEqual(ledger);
      // A version 1 log (written before) counted all that bled, and still replays as it did.
      const v1 = ex.log.text().replace(`"version":${LOG_VERSION}`, '"version":1');
      expect(replayLog(surface, parseLog(v1)).totals.lostMl).toBe(ledger.bled);
    } finally {
      bleeding.free();
      surface.free();
    }
  });
});

describe("an exercise's end", () => {
  it("ends at its time limit, counted from the first cut, with no haemostasis", async () => {
    await initCore();
    const surface = Surface.fromBytes(new Uint8Array(readFileSync(ORGAN)), { units: "auto" });
    const bleeding = new Bleeding(surface, {});
    try {
      const stage: ExerciseStage = {
        bleedings: () => [bleeding],
        cut: (at, flow) => void bleeding.addSource(at, flow),
        cutOptions: () => ({}),
        down: () => [0, -1, 0],
      };
      const ex = new Exercise(stage, { model: "organ.glb", units: "m", timeLimit: 1 });
      for (let k = 0; k < 10; k++) ex.afterStep(); // no cut yet: the clock has not started
      expect(ex.finished).toBe(false);
      ex.cut([0, 0.1743, 0.0152], "venous");
      let steps = 0;
      while (!ex.finished && steps < 100) {
        ex.beforeStep(0.05);
        bleeding.step(0.05);
        ex.afterStep();
        steps++;
      }
      expect(steps).toBe(20);
      expect(ex.summary).toMatchObject({ reason: "time limit", haemostasisSeconds: null });
      expect(ex.summary!.totals.lostMl).toBeCloseTo(ex.ledger().bled, 12);
    } finally {
      bleeding.free();
      surface.free();
    }
  });
});
