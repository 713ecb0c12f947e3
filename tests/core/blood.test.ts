// The behaviour of blood through the JS API: volume in a ledger, events, pools,
// per-ball width, depth, volume and age, per-wound flow.
import { beforeAll, describe, expect, it } from "vitest";
import { BALL_STRIDE, Bleeding, initNode, Surface } from "../../web/src/core/node.js";
import { bowl, onBowl } from "../meshes.js";

beforeAll(initNode);

describe("blood as volume", () => {
  it("pools at the bottom of a bowl with every millilitre accounted for", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    const bleeding = new Bleeding(surface, { rate: 30, clotHalfLife: 0 });
    const id = bleeding.addSource(onBowl(0.06, 0.02));
    const kinds = new Set<string>();
    let steps = 0;
    for (; steps < 600; steps++) {
      bleeding.step(1 / 30);
      const l = bleeding.ledger();
      expect(Math.abs(l.bled - (l.onTissue + l.inFlight + l.onFloor + l.lost))).toBeLessThan(
        1e-9 * Math.max(1, l.bled),
      );
      for (const e of bleeding.takeEvents()) kinds.add(e.kind);
    }
    expect(steps).toBe(600);
    expect([...kinds].sort()).toEqual(["cut", "pool", "stop"]);
    const ledger = bleeding.ledger();
    expect(ledger.bled).toBeCloseTo(10, 6); // 30 mL/min for 20 s, no clotting
    const pool = bleeding.pool(id);
    expect(pool?.volume).toBeCloseTo(ledger.pools, 9);
    expect(pool?.depth).toBeGreaterThan(0);
    expect(bleeding.droplet(id).stop).toBe("minimum");
    bleeding.free();
    surface.free();
  });

  it("lays balls with the thin-film width, a volume and a birth time", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    const slow = new Bleeding(surface, { rate: 1 });
    const fast = new Bleeding(surface, { rate: 16 });
    const widths = [slow, fast].map((b) => {
      const id = b.addSource(onBowl(0.06, 0.02));
      for (let k = 0; k < 30; k++) b.step(1 / 30);
      const balls = b.takeNewBalls(id);
      expect(balls.length % BALL_STRIDE).toBe(0);
      const ball = balls.subarray(10 * BALL_STRIDE, 11 * BALL_STRIDE);
      const [width, depth, microlitres, born] = [ball[6], ball[7], ball[8], ball[9]];
      expect(depth).toBeGreaterThan(0);
      expect(depth).toBeLessThan(width);
      expect(microlitres).toBeGreaterThan(0);
      expect(born).toBeGreaterThan(0);
      expect(born).toBeLessThanOrEqual(b.time);
      b.free();
      return width;
    });
    // w ∝ q^¼ on the same slope: 16× the flow is twice as wide.
    expect(widths[1] / widths[0]).toBeCloseTo(2, 1);
    surface.free();
  });

  it("takes each wound's own flow and refuses a bad one by name", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    const bleeding = new Bleeding(surface, { clotHalfLife: 0 });
    bleeding.addSource(onBowl(0.06, 0.02), { rate: 6 });
    bleeding.step(10);
    expect(bleeding.ledger().bled).toBeCloseTo(1, 9);
    expect(() => bleeding.addSource(onBowl(0.06, 0.02), { pulse: 2 })).toThrow(/pulse must be in \[0, 1\]/);
    expect(() => bleeding.addSource(onBowl(0.06, 0.02), { rate: NaN })).toThrow(/option rate must be finite/);
    expect(bleeding.woundCount).toBe(1);
    bleeding.free();
    surface.free();
  });
});
