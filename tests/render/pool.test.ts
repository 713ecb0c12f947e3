import { describe, expect, it } from "vitest";
import { PoolPattern, tangentFrame } from "../../web/src/render/pool.js";

const options = { spacing: 0.0012, maxBalls: 4000 };

describe("PoolPattern", () => {
  it("covers the disc of the core's wetted area, every ball inside it", () => {
    const pool = new PoolPattern(options);
    const area = Math.PI * 0.01 ** 2;
    const balls = pool.growTo(area);
    // One ball per spacing² of area, give or take the rim.
    expect(balls.length).toBeGreaterThan(0.9 * (area / options.spacing ** 2));
    expect(balls.length).toBeLessThan(1.1 * (area / options.spacing ** 2) + 10);
    for (const [u, v] of balls) expect(Math.hypot(u, v)).toBeLessThanOrEqual(0.01 + 1e-12);
  });

  it("only adds balls as the area grows: earlier balls never move, none for a shrinking area", () => {
    const whole = new PoolPattern(options).growTo(5e-4);
    const grown = new PoolPattern(options);
    const steps = [1e-5, 1e-4, 5e-5, 3e-4, 5e-4].flatMap((a) => grown.growTo(a));
    expect(steps).toEqual(whole);
    expect(grown.growTo(1e-4)).toEqual([]);
  });

  it("stops at its ball budget", () => {
    const pool = new PoolPattern({ spacing: 0.001, maxBalls: 50 });
    expect(pool.growTo(1).length).toBe(50);
    expect(pool.done).toBe(true);
    expect(pool.growTo(2)).toEqual([]);
  });

  it("spans the plane perpendicular to the normal", () => {
    for (const n of [
      [0, 0, 1],
      [1, 0, 0],
      [0.6, 0.8, 0],
    ]) {
      const [t1, t2] = tangentFrame(n);
      const dot = (a: number[], b: number[]) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
      expect(Math.abs(dot(t1, n))).toBeLessThan(1e-12);
      expect(Math.abs(dot(t2, n))).toBeLessThan(1e-12);
      expect(Math.abs(dot(t1, t2))).toBeLessThan(1e-12);
      expect(dot(t1, t1)).toBeCloseTo(1, 12);
    }
  });
});
