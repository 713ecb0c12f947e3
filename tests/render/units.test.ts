// Model units: a model over 5 units across is in millimetres, and the bleeding's lengths follow.
import { beforeAll, describe, expect, it } from "vitest";
import { initNode, type Vec3 } from "../../web/src/core/node.js";
import { bleedingOptionsIn, unitsPerMeter } from "../../web/src/render/units.js";

const box = (size: Vec3) => ({ min: [0, 0, 0] as Vec3, max: size });

describe("unitsPerMeter", () => {
  it("reads an organ-sized model as meters", () => {
    expect(unitsPerMeter(box([0.18, 0.12, 0.1]))).toBe(1);
    expect(unitsPerMeter({ min: [-2, -2, -1], max: [1, 1, 1] })).toBe(1); // diagonal √22 ≈ 4.7
  });

  it("reads a model more than 5 units across as millimetres", () => {
    expect(unitsPerMeter(box([180, 120, 100]))).toBe(1000); // the openhelp Liver.stl
    expect(unitsPerMeter(box([3, 3, 3]))).toBe(1000); // diagonal 5.2: no organ is 5 m across
  });
});

describe("bleedingOptionsIn", () => {
  beforeAll(initNode); // the defaults come from the core
  it("leaves options for a model in meters as they are", () => {
    const options = { ballRadius: 0.003, c2: 0.5 };
    expect(bleedingOptionsIn(1, options)).toBe(options);
  });

  it("scales lengths and speeds (and the core's defaults for them) for a model in millimetres", () => {
    const given = bleedingOptionsIn(1000, {
      c1: 0.05,
      c2: 0.8,
      drag: 8,
      ballRadius: 0.002,
      ballSpacing: 0.0005,
      dropletRadius: 0.003,
      gravity: [0, -1, 0],
    });
    expect(given).toEqual({
      c1: 50,
      c2: 0.8,
      drag: 8,
      ballRadius: 2,
      ballSpacing: 0.5,
      dropletRadius: 3,
      gravity: [0, -1, 0],
    });
    const defaults = bleedingOptionsIn(1000, {});
    expect(defaults.c1).toBeCloseTo(40, 12);
    expect(defaults.ballRadius).toBeCloseTo(2, 12);
    expect(JSON.parse(JSON.stringify(defaults))).toEqual({ c1: defaults.c1, ballRadius: defaults.ballRadius });
  });
});
