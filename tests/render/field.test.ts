import { describe, expect, it } from "vitest";
import {
  GROOVE_SUPPORT,
  ISOLATION,
  blobWeight,
  fieldAt,
  grooveWeight,
  lineField,
  offsetAlongNormal,
  sheetWeight,
  type FieldBall,
} from "../../web/src/render/field.js";

const r = 0.002;

function groove(spacing: number, length: number): FieldBall[] {
  const balls: FieldBall[] = [];
  for (let x = -length / 2; x <= length / 2; x += spacing) {
    balls.push({ x, y: 0, z: 0, radius: GROOVE_SUPPORT * r, weight: grooveWeight(spacing, r) });
  }
  return balls;
}

describe("metaball field", () => {
  it("puts a straight groove's surface at distance r from its track, whatever the spacing", () => {
    for (const spacing of [r / 3, r / 4, r / 8]) {
      const balls = groove(spacing, 20 * r);
      expect(fieldAt(balls, [0, r, 0]) / ISOLATION).toBeCloseTo(1, 1);
      expect(fieldAt(balls, [0, 0, 0.9 * r])).toBeGreaterThan(ISOLATION);
      expect(fieldAt(balls, [0, 0, 1.1 * r])).toBeLessThan(ISOLATION);
    }
  });

  it("makes a smooth tube, not beads: the field at radius r barely changes along the track", () => {
    const spacing = r / 3;
    const balls = groove(spacing, 20 * r);
    const samples = Array.from({ length: 30 }, (_, i) => fieldAt(balls, [(i / 30) * 3 * spacing, 0, r]));
    const min = Math.min(...samples);
    const max = Math.max(...samples);
    expect((max - min) / ISOLATION).toBeLessThan(0.01);
  });

  it("matches the line integral it is calibrated on", () => {
    expect(ISOLATION).toBeCloseTo(lineField(2, 1), 12);
    expect(lineField(2, 2)).toBe(0);
  });

  it("sizes a lone droplet ball to its iso radius", () => {
    const iso = 1.6 * r;
    const support = 1.6 * iso;
    const ball: FieldBall = { x: 0, y: 0, z: 0, radius: support, weight: blobWeight(iso, support) };
    expect(fieldAt([ball], [iso, 0, 0])).toBeCloseTo(ISOLATION, 9);
    expect(fieldAt([ball], [support, 0, 0])).toBe(0);
  });

  it("stretches a droplet along its axis", () => {
    const ball: FieldBall = {
      x: 0,
      y: 0,
      z: 0,
      radius: 3 * r,
      weight: blobWeight(2 * r, 3 * r),
      axis: [1, 0, 0],
      stretch: 2,
    };
    expect(fieldAt([ball], [4 * r, 0, 0])).toBeCloseTo(ISOLATION, 9);
    expect(fieldAt([ball], [0, 2 * r, 0])).toBeCloseTo(ISOLATION, 9);
  });

  it("gives a pool sheet the half-thickness asked for", () => {
    const s = 0.6 * r;
    const support = GROOVE_SUPPORT * r;
    const h = 0.55 * r;
    const w = sheetWeight(s, support, h);
    const balls: FieldBall[] = [];
    for (let i = -20; i <= 20; i++)
      for (let j = -20; j <= 20; j++) balls.push({ x: i * s, y: 0, z: j * s, radius: support, weight: w });
    expect(fieldAt(balls, [0, h, 0]) / ISOLATION).toBeCloseTo(1, 1);
    expect(fieldAt(balls, [0.3 * s, -h, 0.5 * s]) / ISOLATION).toBeCloseTo(1, 1);
  });
});

describe("ball offsets along normals", () => {
  it("lifts the centre along the (normalized) surface normal by the given distance", () => {
    expect(offsetAlongNormal([1, 2, 3], [0, 2, 0], 0.5)).toEqual([1, 2.5, 3]);
    const c = offsetAlongNormal([0, 0, 0], [1, 1, 0], 0.35 * r);
    expect(Math.hypot(...c)).toBeCloseTo(0.35 * r, 12);
    expect(c[0]).toBeCloseTo(c[1], 12);
    expect(c[2]).toBe(0);
  });

  it("keeps a groove on the surface: the tube reaches below the surface and rises above it by r(1 + offset)", () => {
    const offset = 0.35 * r;
    // A groove on the plane y = 0 with normal +y: centres at y = offset.
    const balls = groove(r / 4, 20 * r).map((b) => ({ ...b, y: offset }));
    // Touches the tissue (field above iso just under the surface): not floating.
    expect(fieldAt(balls, [0, -0.01 * r, 0])).toBeGreaterThan(ISOLATION);
    // Its top is r above the centre: r·(1 + 0.35) above the tissue; not sunk.
    expect(fieldAt(balls, [0, offset + 0.95 * r, 0])).toBeGreaterThan(ISOLATION);
    expect(fieldAt(balls, [0, offset + 1.05 * r, 0])).toBeLessThan(ISOLATION);
  });
});

describe("flattened groove", () => {
  it("squashes the tube along the normal: r wide, flatten·r high", () => {
    const flatten = 0.7;
    const balls = groove(r / 4, 20 * r).map((b) => ({
      ...b,
      axis: [0, 1, 0] as [number, number, number],
      stretch: flatten,
    }));
    expect(fieldAt(balls, [0, 0, r]) / ISOLATION).toBeCloseTo(1, 1);
    expect(fieldAt(balls, [0, flatten * r, 0]) / ISOLATION).toBeCloseTo(1, 1);
    expect(fieldAt(balls, [0, 0.8 * r, 0])).toBeLessThan(ISOLATION);
  });
});
