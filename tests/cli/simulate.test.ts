// `bloodstream simulate FILE --script S.json`: a recorded bleed replayed headless.
import { beforeAll, describe, expect, it } from "vitest";
import { spawnSync } from "node:child_process";
import { createHash } from "node:crypto";
import { mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { corpusPath } from "../corpus.js";
import { Bleeding, initNode, Surface, type Vec3 } from "../../web/src/core/node.js";
import { ExerciseLog, type Totals } from "../../web/src/exercise/log.js";

const BIN = fileURLToPath(new URL("../../dist/cli/bin.js", import.meta.url));
const LIVER = corpusPath("organs/openhelp/Liver.stl");

function simulate(script: unknown, ...extra: string[]) {
  const path = join(mkdtempSync(join(tmpdir(), "bloodstream-replay-")), "script.json");
  writeFileSync(path, typeof script === "string" ? script : JSON.stringify(script));
  const r = spawnSync(process.execPath, [BIN, "simulate", LIVER, "--script", path, ...extra], { encoding: "utf8" });
  return { status: r.status, stdout: r.stdout, stderr: r.stderr };
}

const SCRIPT = {
  modelSha256: createHash("sha256").update(readFileSync(LIVER)).digest("hex"),
  units: "auto",
  duration: 30,
  dt: 0.05,
  actions: [
    { time: 0, cut: [-0.05, 0.15, 0.12] },
    { time: 2, cut: [0.0, 0.16, 0.1], flow: { rate: 5, pulse: 0.8 } },
    { time: 15, gravity: [0.4, -1, 0.1] },
  ],
};

describe("bloodstream simulate", () => {
  it("prints the documented events, then a ledger that balances, the same every run", () => {
    const first = simulate(SCRIPT);
    expect(first.stderr).toBe("");
    expect(first.status).toBe(0);
    const lines = first.stdout
      .trim()
      .split("\n")
      .map((l) => JSON.parse(l));
    const { ledger, time } = lines.at(-1);
    const events = lines.slice(0, -1);
    const kinds = new Set(events.map((e: { kind: string }) => e.kind));
    expect(events.filter((e: { kind: string }) => e.kind === "cut")).toHaveLength(2);
    expect(kinds.has("stop")).toBe(true);
    for (const kind of kinds)
      expect(["cut", "stop", "pool", "spill", "drip", "land", "floor", "lost", "drain", "clot"]).toContain(kind);
    expect(time).toBeCloseTo(30, 9);
    // 2 mL/min for 30 s plus about 5 mL/min for 28 s, less a little clotting.
    expect(ledger.bled).toBeGreaterThan(2.8);
    expect(ledger.bled).toBeLessThan(3.4);
    const rest = ledger.onTissue + ledger.inFlight + ledger.onFloor + ledger.lost;
    expect(Math.abs(ledger.bled - rest)).toBeLessThan(1e-9 * ledger.bled);
    expect(simulate(SCRIPT).stdout).toBe(first.stdout);
  });

  it("refuses bad scripts with exit 2 and one error line", () => {
    const bad: [unknown, RegExp][] = [
      ["{ nope", /not JSON/],
      [{ ...SCRIPT, speed: 1 }, /unknown field "speed"/],
      [{ ...SCRIPT, duration: -1 }, /duration/],
      [{ ...SCRIPT, actions: [{ time: 0 }] }, /actions\[0\] needs exactly one of cut, gravity, suction/],
      [{ ...SCRIPT, actions: [{ time: 0, cut: [0, 0, 0], clip: 0 }] }, /actions\[0\] needs exactly one of/],
      [{ ...SCRIPT, actions: [{ time: 0, suction: { at: [0, 0], radius: 1, ml: 1 } }] }, /suction.at must be three/],
      [{ ...SCRIPT, actions: [{ time: 1, press: { source: 0, factor: 2 } }] }, /pressure factor must be in \[0, 1\]/],
      [{ ...SCRIPT, actions: [{ time: 1, clip: 7 }] }, /no bleeding source 7/],
      [{ ...SCRIPT, actions: [{ time: 0, cut: [0, "a", 0] }] }, /actions\[0\].cut must be three finite numbers/],
      [{ ...SCRIPT, modelSha256: "0".repeat(64) }, /recorded on another model/],
      [{ ...SCRIPT, options: { c1: -1 } }, /c1/],
    ];
    for (const [script, message] of bad) {
      const r = simulate(script);
      expect(r.status).toBe(2);
      expect(r.stdout).toBe("");
      expect(r.stderr.split("\n")[0]).toMatch(/^error: /);
      expect(r.stderr.split("\n")[0]).toMatch(message);
    }
    expect(bad.length).toBe(11);
  }, 120_000);
});

/** Lines of the CLI's stdout as JSON. */
const lines = (stdout: string) =>
  stdout
    .trim()
    .split("\n")
    .map((l) => JSON.parse(l));

/** The liver as the CLI loads it (units guessed), for the calls a test makes in process. */
function withLiver<T>(body: (surface: Surface) => T): T {
  const surface = Surface.fromBytes(readFileSync(LIVER), { units: "auto" });
  try {
    return body(surface);
  } finally {
    surface.free();
  }
}

const CUT: Vec3 = [-0.05, 0.15, 0.12];

/** Where the cut's groove is after `seconds` at 1/20 s steps: a ball a third of the way down. */
function grooveAfter(seconds: number): Vec3 {
  return withLiver((surface) => {
    const b = new Bleeding(surface);
    try {
      b.addSource(CUT, { rate: 6 });
      for (let k = 0; k < seconds * 20; k++) b.step(0.05);
      const balls = b.takeNewBalls(0);
      const i = Math.floor(balls.length / 10 / 3) * 10;
      return [balls[i], balls[i + 1], balls[i + 2]];
    } finally {
      b.free();
    }
  });
}

describe("bloodstream simulate with tools", () => {
  beforeAll(initNode);

  it("replays suction, pressure and a clip in a script, to the totals of the same calls made in process", () => {
    const at = grooveAfter(4);
    const actions = [
      { time: 0, cut: CUT, flow: { rate: 6 } },
      ...Array.from({ length: 20 }, (_, k) => ({ time: 4 + k * 0.05, suction: { at, radius: 0.004, ml: 0.1 } })),
      { time: 6, press: { source: 0, factor: 0.3 } },
      { time: 8, release: 0 },
      { time: 9, clip: 0 },
    ];
    const script = { ...SCRIPT, duration: 12, actions };
    const r = simulate(script);
    expect(r.stderr).toBe("");
    expect(r.status).toBe(0);
    const out = lines(r.stdout);
    const { ledger } = out.at(-1);
    const kinds = out.slice(0, -1).map((e: { kind: string }) => e.kind);
    for (const kind of ["suction", "pressure", "release", "clip", "reform"]) expect(kinds).toContain(kind);
    expect(ledger.suctioned).toBeGreaterThan(0.01);
    const rest =
      ledger.onTissue +
      ledger.inFlight +
      ledger.onFloor +
      ledger.lost +
      ledger.suctioned +
      ledger.blotted +
      ledger.removed;
    expect(Math.abs(ledger.bled - rest)).toBeLessThan(1e-9 * ledger.bled);
    // The same calls by hand, at the same steps: the same blood, to the bit.
    const live = withLiver((surface) => {
      const b = new Bleeding(surface);
      try {
        b.addSource(CUT, { rate: 6 });
        for (let k = 1; k <= 240; k++) {
          b.step(0.05);
          if (k >= 80 && k < 100) b.suction(at, 0.004, 0.1);
          if (k === 120) b.press(0, 0.3);
          if (k === 160) b.release(0);
          if (k === 180) b.clip(0);
        }
        return b.ledger();
      } finally {
        b.free();
      }
    });
    expect(ledger).toEqual(JSON.parse(JSON.stringify(live))); // as the CLI prints it (-0 is 0)
  }, 60_000);

  it("replays a downloaded exercise log to the totals it recorded, and fails on a log whose totals differ", () => {
    const at = grooveAfter(3);
    const log = new ExerciseLog();
    const totals: Totals = { lostMl: 0, suctionedMl: 0, gauzeMl: 0, suctionSeconds: 0, actions: {} };
    const modelSha256 = createHash("sha256").update(readFileSync(LIVER)).digest("hex");
    withLiver((surface) => {
      const b = new Bleeding(surface);
      try {
        log.add({ tool: "start", version: 1, model: "Liver.stl", modelSha256, units: "auto" });
        log.add({ tool: "layer", layer: 0, options: {} });
        const source = b.addSource(CUT, { rate: 6 });
        log.add({ tool: "cut", layer: 0, source, position: CUT, flow: { rate: 6 }, type: "venous", lengthMm: 10 });
        totals.actions.cut = 1;
        for (let k = 0; k < 200; k++) {
          const dt = 1 / 60 + (k % 7) * 1e-3; // a browser's uneven frames
          if (k >= 180 && k < 190) {
            const maxMl = 2 * dt;
            const removedMl = b.suction(at, 0.004, maxMl).total;
            log.add({ tool: "suction", layer: 0, position: at, radius: 0.004, maxMl, removedMl });
            totals.suctionedMl += removedMl;
            totals.suctionSeconds += dt;
          }
          if (k === 195) {
            b.clip(source);
            log.add({ tool: "clip", layer: 0, source, position: CUT });
            totals.actions.clip = 1;
          }
          b.step(dt);
          log.step(dt);
        }
        totals.lostMl = b.ledger().bled;
        log.add({ tool: "end", totals, ledger: b.ledger() });
      } finally {
        b.free();
      }
    });
    expect(totals.suctionedMl).toBeGreaterThan(0);
    const path = join(mkdtempSync(join(tmpdir(), "bloodstream-log-")), "exercise.jsonl");
    writeFileSync(path, log.text());
    const run = (file: string) =>
      spawnSync(process.execPath, [BIN, "simulate", LIVER, "--script", file], { encoding: "utf8" });
    const r = run(path);
    expect(r.stderr).toBe("");
    expect(r.status).toBe(0);
    const [replayed] = lines(r.stdout);
    expect(replayed.matches).toBe(true);
    expect(replayed.totals.lostMl).toBe(totals.lostMl);
    expect(replayed.totals.suctionedMl).toBe(totals.suctionedMl);
    expect(replayed.ledger.suctioned).toBeCloseTo(totals.suctionedMl, 12);
    // A log whose recorded loss is not what its calls give is refused (exit 1).
    const tampered = log.text().replace(`"lostMl":${totals.lostMl}`, `"lostMl":${totals.lostMl + 0.5}`);
    expect(tampered).not.toBe(log.text());
    writeFileSync(path, tampered);
    const bad = run(path);
    expect(bad.status).toBe(1);
    expect(bad.stderr).toMatch(/^error: the replay differs from the log: lostMl/);
    // And one made on another model.
    writeFileSync(path, log.text().replace(modelSha256, "0".repeat(64)));
    expect(run(path).stderr).toMatch(/recorded on another model/);
  }, 60_000);
});
