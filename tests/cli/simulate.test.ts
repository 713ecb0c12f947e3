// `bloodstream simulate FILE --script S.json`: a recorded bleed replayed headless.
import { describe, expect, it } from "vitest";
import { spawnSync } from "node:child_process";
import { createHash } from "node:crypto";
import { mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { corpusPath } from "../corpus.js";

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
      [{ ...SCRIPT, actions: [{ time: 0 }] }, /actions\[0\] needs exactly one of cut and gravity/],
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
    expect(bad.length).toBe(7);
  });
});
