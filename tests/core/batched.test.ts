// The typed-array APIs (traceMany, closestPoints, rayCasts) give exactly what the
// one-at-a-time calls give: the same tracks, points and hits, no JSON in between.
import { beforeAll, describe, expect, it } from "vitest";
import { initNode, Surface, trace, traceMany, tracksOf } from "../../web/src/core/node.js";
import { bowl, onBowl } from "../meshes.js";

beforeAll(initNode);

const starts = [onBowl(0.06, 0.03), onBowl(-0.05, 0.02), onBowl(0.01, -0.07), [0.2, 0.5, -0.1]] as const;

describe("batched surface and walk calls", () => {
  it("traceMany decodes to the tracks trace returns, start by start", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    const tracks = tracksOf(traceMany(surface, new Float64Array(starts.flat()), { c1: 0.05 }));
    expect(tracks).toHaveLength(starts.length);
    tracks.forEach((track, i) => expect(track).toEqual(trace(surface, [...starts[i]], { c1: 0.05 })));
    expect(tracks.some((t) => t.points.length > 3)).toBe(true);
    surface.free();
  });

  it("traceMany refuses a start array that is not xyz triples, and a non-finite start", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    expect(() => traceMany(surface, new Float64Array(4))).toThrow(/multiple of 3/);
    expect(() => traceMany(surface, new Float64Array([0, NaN, 0]))).toThrow(/start 0 must be finite/);
    surface.free();
  });

  it("closestPoints matches closestPoint; rayCasts hits the bowl from above and misses beside it", () => {
    const { positions, indices } = bowl();
    const surface = Surface.fromArrays(positions, indices);
    const flat = surface.closestPoints(new Float64Array(starts.flat()));
    starts.forEach((p, i) => {
      const one = surface.closestPoint([...p]);
      expect(Array.from(flat.subarray(6 * i, 6 * i + 6))).toEqual([...one.position, ...one.normal]);
    });
    const [x, , z] = onBowl(0.03, 0.02);
    const hits = surface.rayCasts(new Float64Array([x, 1, z, 0, -1, 0, 5, 1, 5, 0, -1, 0]));
    expect(hits[1]).toBeCloseTo(x, 12);
    expect(hits[3]).toBeCloseTo(z, 12);
    expect(hits[2]).toBeCloseTo(4 * (x * x + z * z), 3);
    expect(hits[0]).toBeCloseTo(1 - hits[2], 12);
    expect(Array.from(hits.subarray(4)).every(Number.isNaN)).toBe(true);
    surface.free();
  });
});
