import { beforeAll, describe, expect, it } from "vitest";
import { initNode, Surface, trace, type Vec3 } from "../../web/src/core/node.js";
import { bowl, onBowl, slope } from "../meshes.js";
import { corpusBytes } from "../corpus.js";

beforeAll(initNode);

const height = (p: Vec3, g: Vec3 = [0, -1, 0]) => -(p[0] * g[0] + p[1] * g[1] + p[2] * g[2]);

describe("trace", () => {
  it("runs down a plane in a straight line at the closed-form speed", () => {
    const { positions, indices } = slope();
    const surface = Surface.fromArrays(positions, indices);
    const result = trace(surface, [0.01, 1, -0.08], { c1: 0.05, c2: 1 });
    expect(result.stop).toBe("boundary");
    const expected = 0.05 * Math.exp(-1 / 1.5);
    for (const v of result.speeds) expect(v).toBeCloseTo(expected, 12);
    for (const p of result.points) expect(p[0]).toBeCloseTo(0.01, 9);
    expect(result.time).toBeCloseTo(result.length / expected, 9);
    surface.free();
  });

  it("ends at the bottom of a bowl, never going uphill", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    const result = trace(surface, onBowl(0.06, 0.03));
    expect(result.stop).toBe("minimum");
    const end = result.points[result.points.length - 1];
    expect(Math.hypot(end[0], end[2])).toBeLessThan(0.012);
    for (let i = 1; i < result.points.length; i++) {
      expect(height(result.points[i])).toBeLessThanOrEqual(height(result.points[i - 1]) + 1e-12);
    }
    surface.free();
  });

  it("follows any gravity vector", () => {
    const { positions, indices } = slope();
    const surface = Surface.fromArrays(positions, indices);
    const g: Vec3 = [1, -1, 0];
    const result = trace(surface, [0, 0, 0], { gravity: g });
    const [first, last] = [result.points[0], result.points[result.points.length - 1]];
    expect(last[0]).toBeGreaterThan(first[0] + 0.05);
    expect(height(last, g)).toBeLessThan(height(first, g));
    surface.free();
  });

  it("stops at max-steps and max-length when asked", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    expect(trace(surface, onBowl(0.08, 0.05), { maxSteps: 3 }).stop).toBe("max-steps");
    const short = trace(surface, onBowl(0.08, 0.05), { maxLength: 0.01 });
    expect(short.stop).toBe("max-length");
    expect(short.length).toBeCloseTo(0.01, 9);
    expect(trace(surface, onBowl(0.08, 0.05), { maxTime: 0.1 }).stop).toBe("max-time");
    surface.free();
  });

  it("refuses bad options with a message and traces the same afterwards", () => {
    const surface = Surface.fromBytes(corpusBytes("khronos/Box/glTF-Binary/Box.glb"));
    // Down the box's +x side from 0.2 m up to its bottom edge.
    const before = trace(surface, [0.6, 0.2, 0.1]);
    expect(before.points.length).toBeGreaterThan(1);
    expect(before.points.at(-1)?.[1]).toBeCloseTo(-0.5, 9);
    expect(() => trace(surface, [0, 1, 0], { gravity: [0, 0, 0] })).toThrow(/gravity/);
    expect(() => trace(surface, [0, 1, 0], { c1: -2 })).toThrow(/c1/);
    expect(() => trace(surface, [NaN, 1, 0])).toThrow(/finite/);
    expect(() => trace(surface, [0, 1, 0], { maxSteps: 1.5 })).toThrow(/options/);
    expect(trace(surface, [0.6, 0.2, 0.1])).toEqual(before);
    surface.free();
  });
});
