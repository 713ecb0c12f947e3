// Surface parts (what the surface worker sends the page): a surface adopted from another's
// parts is the same surface (same arrays, same answers to queries and walks); corrupted
// parts are refused with an "invalid" error naming what is wrong, never adopted.
import { beforeAll, describe, expect, it } from "vitest";
import { initNode, Surface, trace, type SurfaceParts } from "../../web/src/core/node.js";
import { isBloodstreamError } from "../../web/src/core/errors.js";
import { bowl, onBowl } from "../meshes.js";

beforeAll(initNode);

const built = () => {
  const { positions, indices } = bowl();
  return Surface.fromArrays(positions, indices);
};

function copy(parts: SurfaceParts): SurfaceParts {
  return { floats: parts.floats.slice(), ints: parts.ints.slice(), info: structuredClone(parts.info) };
}

/** Where the triangles start in `ints` (after the 7-value header). */
const TRIANGLES = 7;

describe("surface parts", () => {
  it("round trip: the adopted surface has the same parts, mesh, closest points and tracks", () => {
    const surface = built();
    const parts = surface.toParts();
    const adopted = Surface.fromParts(copy(parts));
    const again = adopted.toParts();
    expect(again.floats).toEqual(parts.floats);
    expect(again.ints).toEqual(parts.ints);
    expect(adopted.info()).toEqual(surface.info());
    expect(adopted.mesh()).toEqual(surface.mesh());
    const points = new Float64Array([0.03, 0.2, -0.01, -0.06, 0.1, 0.04]);
    expect(adopted.closestPoints(points)).toEqual(surface.closestPoints(points));
    const start = onBowl(0.05, 0.03);
    const track = trace(adopted, start);
    expect(track.points.length).toBeGreaterThan(3);
    expect(track).toEqual(trace(surface, start));
    surface.free();
    adopted.free();
  });

  it("adoption in steps stops at the next yield once its load is aborted, and adopts the same surface when not", async () => {
    const surface = built();
    const parts = surface.toParts();
    const controller = new AbortController();
    let heard = 0;
    // A budget of 0 yields after every step.
    const aborted = Surface.fromPartsInSteps(copy(parts), {
      onFraction: () => {
        heard++;
        controller.abort();
      },
      signal: controller.signal,
      taskBudgetMs: 0,
    });
    await expect(aborted).rejects.toMatchObject({ name: "AbortError" });
    expect(heard).toBe(1);
    const adopted = await Surface.fromPartsInSteps(copy(parts));
    expect(adopted.toParts().ints).toEqual(parts.ints);
    surface.free();
    adopted.free();
  });

  it("parts too large for memory are a limit error, not a trap, and the core goes on", async () => {
    const surface = built();
    const parts = surface.toParts();
    surface.free();
    const huge = { ...parts, floats: { length: 2 ** 30 } as unknown as Float64Array };
    await expect(Surface.fromPartsInSteps(huge)).rejects.toMatchObject({ kind: "limit", message: /do not fit/ });
    const again = Surface.fromParts(copy(parts));
    expect(again.info().triangles).toBe(parts.info.triangles);
    again.free();
  });

  it("refuses corrupted parts with an invalid error naming the part", () => {
    const surface = built();
    const parts = surface.toParts();
    surface.free();
    const corruptions: [string, (p: SurfaceParts) => void, RegExp][] = [
      ["a triangle corner out of range", (p) => (p.ints[TRIANGLES] = 1e9), /triangles value 0 is out of range/],
      ["a wrong magic number", (p) => (p.ints[0] = 7), /wrong magic number/],
      ["a non-finite position", (p) => (p.floats[1] = NaN), /positions value 1 is not finite/],
      [
        "a truncated integer array",
        (p) => (p.ints = p.ints.subarray(0, p.ints.length - 1)),
        /ends inside the BVH order/,
      ],
      ["a float too many", (p) => (p.floats = Float64Array.from([...p.floats, 0])), /floats, expected/],
      ["info counts that differ", (p) => (p.info.triangles += 1), /info's counts differ/],
    ];
    let refused = 0;
    for (const [what, corrupt, message] of corruptions) {
      const bad = copy(parts);
      corrupt(bad);
      let error: unknown;
      try {
        Surface.fromParts(bad).free();
      } catch (e) {
        error = e;
      }
      expect(isBloodstreamError(error), what).toBe(true);
      expect((error as Error & { kind: string }).kind, what).toBe("invalid");
      expect((error as Error).message, what).toMatch(message);
      refused++;
    }
    expect(refused).toBe(corruptions.length);
  });
});
