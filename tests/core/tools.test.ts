// The exercise's tools through the JS API: what suction takes comes back from
// takeRemovedBalls exactly as takeAllNewBalls gave it, the ledger counts it, wounds
// report their state and VIBe grade, presets and grades come from the core, and bad
// arguments are BloodstreamErrors of kind "argument".
import { beforeAll, describe, expect, it } from "vitest";
import {
  Bleeding,
  flowPresets,
  initNode,
  isBloodstreamError,
  SOURCE_BALL_STRIDE,
  Surface,
  vibeGrade,
  vibeNames,
  vibeThresholds,
  type Ledger,
} from "../../web/src/core/node.js";
import { slope } from "../meshes.js";

beforeAll(initNode);

const balance = (l: Ledger) =>
  Math.abs(l.bled - (l.onTissue + l.inFlight + l.onFloor + l.lost + l.suctioned + l.blotted + l.removed));

/** A groove 1.5 s long on the slope, every ball taken; the body gets the balls' floats. */
function withGroove(body: (b: Bleeding, id: number, given: Float32Array) => void) {
  const { positions, indices } = slope();
  const surface = Surface.fromArrays(positions, indices);
  const bleeding = new Bleeding(surface, { rate: 6, clotHalfLife: 0 });
  try {
    const id = bleeding.addSource([0, 1, -0.09]);
    const chunks: number[] = [];
    for (let i = 0; i < 90; i++) {
      bleeding.step(1 / 60);
      chunks.push(...bleeding.takeAllNewBalls());
    }
    body(bleeding, id, Float32Array.from(chunks));
  } finally {
    bleeding.free();
    surface.free();
  }
}

describe("tools", () => {
  it("suction gives back exactly the floats of the balls it took, and the ledger counts them", () =>
    withGroove((b, id, given) => {
      const count = given.length / SOURCE_BALL_STRIDE;
      const ball = (i: number) => given.subarray(i * SOURCE_BALL_STRIDE, (i + 1) * SOURCE_BALL_STRIDE);
      const mid = ball(Math.floor(count / 2));
      const centre: [number, number, number] = [mid[1], mid[2], mid[3]];
      const distance = (x: Float32Array) => Math.hypot(x[1] - centre[0], x[2] - centre[1], x[3] - centre[2]);
      // A radius halfway between two balls' distances near 3 mm: the floats' rounding cannot matter.
      const sorted = Array.from({ length: count }, (_, i) => distance(ball(i))).sort((p, q) => p - q);
      const k = sorted.findIndex((d) => d > 0.003);
      const radius = (sorted[k - 1] + sorted[k]) / 2;
      const inside = Array.from({ length: count }, (_, i) => ball(i)).filter((x) => distance(x) <= radius);
      expect(inside.length).toBeGreaterThan(5);
      const removed = b.suction(centre, radius, 10);
      expect(removed.balls).toBe(inside.length);
      const back = b.takeRemovedBalls();
      expect(back.length).toBe(inside.length * SOURCE_BALL_STRIDE);
      expect(Array.from(back)).toEqual(inside.flatMap((x) => Array.from(x)));
      const microlitres = inside.reduce((sum, x) => sum + x[9], 0);
      expect(removed.groove).toBeCloseTo(microlitres / 1000, 6);
      const l = b.ledger();
      expect(l.suctioned).toBeCloseTo(removed.total, 12);
      expect(balance(l)).toBeLessThan(1e-9 * l.bled);
      const events = b.takeEvents();
      expect(events.find((e) => e.kind === "suction")).toMatchObject({
        radius,
        position: centre,
        stream: null,
        source: null,
      });
      expect(events.some((e) => e.kind === "reform")).toBe(true);
      expect(b.sources()[0]).toMatchObject({ id, state: "open", pressed: null, grade: vibeGrade(6), clotted: false });
    }));

  it("pressure, clip and remove change the wound's state; the burn mark is at the cut", () =>
    withGroove((b, id) => {
      const cut = b.sources()[0].position;
      expect(b.sourceAt(cut, 0.001)).toBe(id);
      expect(b.sourceAt([cut[0] + 0.05, cut[1], cut[2]], 0.001)).toBeNull();
      b.press(id, 0.5);
      expect(b.sources()[0]).toMatchObject({ pressed: 0.5, rate: 3 });
      b.release(id);
      b.cauterize(id);
      const burn = b.takeEvents().find((e) => e.kind === "cautery");
      expect(burn?.position).toEqual(cut);
      expect(b.sources()[0]).toMatchObject({ state: "cauterized", rate: 0, grade: 0 });
      const removed = b.removeSource(id);
      expect(b.ledger().removed).toBeCloseTo(removed.total, 12);
      expect(b.takeRemovedBalls().length).toBe(removed.balls * SOURCE_BALL_STRIDE);
      expect(b.ledger().onTissue).toBeCloseTo(0, 12);
      expect(b.sources()[0].state).toBe("removed");
    }));

  it("refuses bad arguments with argument errors that name them", () =>
    withGroove((b, id) => {
      const cases: [() => unknown, RegExp][] = [
        [() => b.suction([0, NaN, 0], 0.01, 1), /suction position/],
        [() => b.suction([0, 0, 0], -1, 1), /suction radius/],
        [() => b.suction([0, 0, 0], 0.01, Infinity), /suction volume/],
        [() => b.blot([0, 0] as never, 0.01, 1), /gauze position/],
        [() => b.blot([0, 0, 0], 0.01, -2), /gauze volume/],
        [() => b.press(id, 2), /pressure factor/],
        [() => b.press(1.5, 0.5), /source id/],
        [() => b.clip(42), /no bleeding source 42/],
        [() => b.removeSource(-1), /source id/],
        [() => b.sourceAt([0, 0, 0], NaN), /radius/],
      ];
      for (const [call, message] of cases) {
        let thrown: unknown;
        try {
          call();
        } catch (e) {
          thrown = e;
        }
        expect(isBloodstreamError(thrown) && thrown.kind, String(message)).toBe("argument");
        expect((thrown as Error).message).toMatch(message);
      }
      expect(cases.length).toBe(10);
      expect(b.sources()[0].state).toBe("open");
    }));

  it("presets and VIBe grades come from the core", () => {
    const presets = flowPresets();
    expect(Object.keys(presets)).toEqual(["capillary", "venous", "arterial-pulsatile"]);
    expect(presets.capillary).toMatchObject({ rate: 2, pulse: 0 });
    expect(presets["arterial-pulsatile"]).toMatchObject({ pulse: 0.9, heartRate: 72, clotHalfLife: 0 });
    expect(Object.values(presets).map((p) => vibeGrade(p.rate))).toEqual([1, 2, 3]);
    expect(vibeThresholds()).toEqual([1, 5, 10, 50]);
    expect([0, 1, 1.5, 5, 6, 10, 11, 50, 80].map(vibeGrade)).toEqual([0, 0, 1, 1, 2, 2, 3, 3, 4]);
    expect(vibeNames()).toHaveLength(5);
  });
});
