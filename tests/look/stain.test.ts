// The stain painter: tissue under and beside the blood darkens, tissue away from it does
// not, a stain never fades by more blood, and the painter finds vertices through its grid
// exactly as a brute-force search would.
import { describe, expect, it } from "vitest";
import { PlaneGeometry } from "three";
import { STAIN_MARGIN, TissueStain } from "../../web/src/render/stain.js";
import { GROOVE_SUPPORT, type FieldBall } from "../../web/src/render/field.js";
import { STAIN_ATTRIBUTE } from "../../web/src/render/tissueMaterial.js";

/** A 10 cm square in the xz plane, 1 mm between vertices. */
function sheet(): PlaneGeometry {
  const g = new PlaneGeometry(0.1, 0.1, 100, 100);
  g.rotateX(-Math.PI / 2);
  return g;
}

const r = 0.002;
const ball = (x: number, z: number): FieldBall => ({ x, y: 0, z, radius: GROOVE_SUPPORT * r, weight: 1 });

describe("TissueStain", () => {
  it("indexed in steps (as a loading organ is) stains exactly as indexed at once", () => {
    const big = new PlaneGeometry(0.4, 0.4, 400, 400); // 160,801 vertices: more than one run
    big.rotateX(-Math.PI / 2);
    const atOnce = new TissueStain(big.clone());
    const inSteps = new TissueStain(big, undefined, false);
    let yields = 0;
    for (const _ of inSteps.indexSteps()) yields++;
    expect(yields).toBeGreaterThan(2);
    const spots = [ball(0, 0), ball(0.1, -0.05), ball(-0.19, 0.19)];
    atOnce.paintBalls(spots);
    inSteps.paintBalls(spots);
    const painted = (s: TissueStain) => Array.from(s.attribute.array as Float32Array);
    expect(painted(inSteps).filter((x) => x > 0).length).toBeGreaterThan(30); // ~20 vertices under each
    expect(painted(inSteps)).toEqual(painted(atOnce));
  });

  it("stains the tissue around a groove ball and nothing far from it", () => {
    const g = sheet();
    const stain = new TissueStain(g);
    stain.paintBalls([ball(0, 0)]);
    const s = g.getAttribute(STAIN_ATTRIBUTE);
    const p = g.getAttribute("position");
    let stained = 0;
    let checked = 0;
    for (let v = 0; v < p.count; v++) {
      const d = Math.hypot(p.getX(v), p.getZ(v));
      checked++;
      if (d < r) expect(s.getX(v), `under the ball (${d} m)`).toBeGreaterThan(0.5);
      if (d > 3 * r) expect(s.getX(v), `far from it (${d} m)`).toBe(0);
      if (s.getX(v) > 0) stained++;
    }
    expect(checked).toBe(101 * 101);
    // A disc a little wider than the film (its half-width is r): a wet margin around it.
    expect(stained).toBeGreaterThan(Math.PI * (r / 0.001) ** 2);
    expect(stained).toBeLessThan(Math.PI * ((3 * r) / 0.001) ** 2);
  });

  it("finds the same vertices as a brute-force search, across grid cells", () => {
    const g = sheet();
    const stain = new TissueStain(g, 0.003);
    const balls = [ball(0.01, -0.02), ball(0.0115, -0.0185), ball(-0.049, 0.049)];
    stain.paintBalls(balls);
    const s = g.getAttribute(STAIN_ATTRIBUTE);
    const p = g.getAttribute("position");
    const reach = (STAIN_MARGIN * GROOVE_SUPPORT * r) / GROOVE_SUPPORT;
    let inside = 0;
    for (let v = 0; v < p.count; v++) {
      const near = balls.some((b) => Math.hypot(p.getX(v) - b.x, p.getZ(v) - b.z) < reach * 0.999);
      if (near) inside++;
      expect(s.getX(v) > 0, `vertex ${v}`).toBe(near);
    }
    expect(inside).toBeGreaterThan(30);
  });

  it("keeps the darkest stain: more blood never lightens it; a splash is a ragged blot", () => {
    const g = sheet();
    const stain = new TissueStain(g);
    stain.paintBalls([ball(0, 0)]);
    const s = g.getAttribute(STAIN_ATTRIBUTE);
    const before = Array.from(s.array as Float32Array);
    stain.paintBalls([ball(0.001, 0)]);
    stain.paintSplash([0.03, 0, 0.03], 0.05);
    const after = Array.from(s.array as Float32Array);
    expect(after.every((a, i) => a >= before[i])).toBe(true);
    const p = g.getAttribute("position");
    // The splash's reach varies with direction (a ragged edge), so some ring is half stained.
    const ring: number[] = [];
    for (let v = 0; v < p.count; v++) {
      const d = Math.hypot(p.getX(v) - 0.03, p.getZ(v) - 0.03);
      if (d > 0.006 && d < 0.0075) ring.push(s.getX(v) > 0 ? 1 : 0);
    }
    expect(ring.length).toBeGreaterThan(20);
    const share = ring.reduce((a, b) => a + b, 0) / ring.length;
    expect(share).toBeGreaterThan(0.1);
    expect(share).toBeLessThan(0.9);
    stain.clear();
    expect((s.array as Float32Array).every((x) => x === 0)).toBe(true);
  });
});
