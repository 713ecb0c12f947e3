import { describe, expect, it } from "vitest";
import { DripTimer, PoolGrowth, tangentFrame } from "../../web/src/render/pool.js";

const options = { bleedRate: 2e-8, thickness: 0.0024, maxRadius: 0.012, spacing: 0.0012 };

describe("PoolGrowth", () => {
  it("grows with bled volume (time × rate) as a layer of fixed thickness", () => {
    const pool = new PoolGrowth(options);
    pool.advance(1);
    const r1 = pool.radius;
    expect(r1).toBeCloseTo(Math.sqrt(2e-8 / (Math.PI * 0.0024)), 12);
    pool.advance(3);
    expect(pool.radius).toBeCloseTo(2 * r1, 12); // 4× the volume, 2× the radius
  });

  it("stops at its maximum radius and hands out a bounded number of balls, all inside it", () => {
    const pool = new PoolGrowth(options);
    const balls: [number, number][] = [];
    for (let t = 0; t < 2000; t++) balls.push(...pool.advance(0.1));
    expect(pool.radius).toBe(options.maxRadius);
    expect(pool.done).toBe(true);
    expect(balls.length).toBe(pool.maxBalls);
    for (const [u, v] of balls) expect(Math.hypot(u, v)).toBeLessThanOrEqual(options.maxRadius + 1e-12);
    expect(pool.advance(100)).toEqual([]);
    // Balls cover the disc evenly: about area / spacing².
    expect(balls.length).toBeCloseTo((Math.PI * 0.012 ** 2) / 0.0012 ** 2, -1);
  });

  it("grows faster at a higher bleed rate and not at all at zero", () => {
    const slow = new PoolGrowth(options);
    const fast = new PoolGrowth({ ...options, bleedRate: 8e-8 });
    const none = new PoolGrowth({ ...options, bleedRate: 0 });
    slow.advance(2);
    fast.advance(2);
    none.advance(2);
    expect(fast.radius).toBeCloseTo(2 * slow.radius, 12);
    expect(none.radius).toBe(0);
    expect(none.emitted).toBe(0);
  });

  it("only adds balls as it grows: earlier balls never move", () => {
    const a = new PoolGrowth(options);
    const b = new PoolGrowth(options);
    const stepwise = [...a.advance(5), ...a.advance(5)];
    const atOnce = b.advance(10);
    expect(stepwise).toEqual(atOnce);
  });
});

describe("DripTimer", () => {
  it("lets one drop go per drop volume bled", () => {
    const drip = new DripTimer(1e-8, 1e-7, 0.5);
    let drops = 0;
    for (let i = 0; i < 100; i++) drops += drip.advance(0.5); // 50 s → 5e-7 m³ + the half drop hanging
    expect(drops).toBe(5);
  });
});

describe("tangentFrame", () => {
  it("spans the plane perpendicular to the normal", () => {
    for (const n of [
      [0, 1, 0],
      [1, 0, 0],
      [0.6, 0, 0.8],
    ]) {
      const [t1, t2] = tangentFrame(n);
      const dot = (a: number[], b: number[]) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
      expect(dot(t1, n)).toBeCloseTo(0, 12);
      expect(dot(t2, n)).toBeCloseTo(0, 12);
      expect(dot(t1, t2)).toBeCloseTo(0, 12);
      expect(dot(t1, t1)).toBeCloseTo(1, 12);
      expect(dot(t2, t2)).toBeCloseTo(1, 12);
    }
  });
});
