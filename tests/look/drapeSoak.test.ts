// Blood on the drape: a drop's drip stain is round-ish (no star points) with its area from
// its volume and a few satellites outside it; a puddle's soaked patch grows with the blood
// it gave up; standing blood soaks in over time and no blood is made or lost doing so.
import { describe, expect, it } from "vitest";
import { MeshBasicMaterial, Vector3 } from "three";
import { DrapeSoak, SOAK_CAPACITY, outline, soakedRadius } from "../../web/src/render/drapeSoak.js";
import { FloorPools, WICK_SECONDS } from "../../web/src/render/FloorPools.js";

const HALF = 0.35;
const SIZE = 1024;
const TEXEL = (2 * HALF) / SIZE;
/** mL: a large drop, so its stain is many texels across (its outline measurable). */
const DROP = 1;

/** Soaked area (texels with R above half), the texels beyond a DROP's stain, and per 10° sector the farthest soaked texel within it. */
function measure(soak: DrapeSoak): { area: number; outside: number; sectorRadii: number[] } {
  const data = soak.texture.image.data as Uint8Array;
  let area = 0;
  let outside = 0;
  const sectorRadii = new Array(36).fill(0);
  for (let j = 0; j < SIZE; j++) {
    for (let i = 0; i < SIZE; i++) {
      if (data[2 * (j * SIZE + i)] < 128) continue;
      const x = (i + 0.5) * TEXEL - HALF;
      const z = (j + 0.5) * TEXEL - HALF;
      const d = Math.hypot(x, z);
      area += TEXEL * TEXEL;
      const sector = Math.floor(((Math.atan2(z, x) + Math.PI) / (2 * Math.PI)) * 36) % 36;
      if (d > 1.3 * soakedRadius(DROP)) outside++;
      else sectorRadii[sector] = Math.max(sectorRadii[sector], d);
    }
  }
  return { area, outside, sectorRadii };
}

describe("DrapeSoak", () => {
  it("leaves a round-ish drip stain of the drop's soaked area, with satellites outside it", () => {
    const soak = new DrapeSoak(HALF);
    soak.drip(0, 0, DROP, 1);
    const m = measure(soak);
    const r = soakedRadius(DROP);
    // The area the drop soaks through (0.05 / capacity cm²), within 15 % (the outline wanders).
    const expected = (DROP / SOAK_CAPACITY) * 1e-4;
    const satellites = m.outside * TEXEL * TEXEL;
    expect(Math.abs(m.area - satellites - expected) / expected).toBeLessThan(0.15);
    // Satellites: a few small blots beyond the stain's edge.
    expect(m.outside).toBeGreaterThan(0);
    expect(satellites).toBeLessThan(0.3 * expected);
    // Round-ish: every direction reaches within 30 % of the radius, and the edge wanders in a
    // few broad lobes, not in points (a star of 6 points crosses its mean radius 12 times).
    expect(m.sectorRadii.every((d) => d > 0)).toBe(true);
    for (const d of m.sectorRadii) {
      expect(d).toBeGreaterThan(0.7 * r);
      expect(d).toBeLessThan(1.3 * r);
    }
    // No points: each 10° sector reaches within 12 % of its neighbours' mean (the old six-pointed
    // blot's points stood 19 % out from theirs).
    const jag = m.sectorRadii.map((d, i, all) => Math.abs(d - (all[(i + 35) % 36] + all[(i + 1) % 36]) / 2) / r);
    expect(Math.max(...jag)).toBeLessThan(0.12);
  });

  it("draws outlines that stay near a circle for any seed", () => {
    let checked = 0;
    for (let seed = 0; seed < 50; seed++) {
      const f = outline(seed, 0.015);
      for (let k = 0; k < 360; k += 5) {
        const v = f((k * Math.PI) / 180);
        expect(v).toBeGreaterThan(0.7);
        expect(v).toBeLessThan(1.3);
        checked++;
      }
    }
    expect(checked).toBe(50 * 72);
  });

  it("grows a puddle's soaked patch with its volume", () => {
    const soak = new DrapeSoak(HALF);
    soak.soak(0, 0, 1, 1, 7);
    const small = measure(soak).area;
    soak.soak(0, 0, 4, 1, 7);
    const large = measure(soak).area;
    expect(Math.abs(small - 1e-4 / SOAK_CAPACITY) / (1e-4 / SOAK_CAPACITY)).toBeLessThan(0.15);
    expect(large / small).toBeGreaterThan(3.4);
    expect(large / small).toBeLessThan(4.6);
  });
});

describe("FloorPools", () => {
  it("soaks standing blood into the cloth over WICK_SECONDS, keeping every mL that landed", () => {
    const soaked: number[] = [];
    const pools = new FloorPools(new MeshBasicMaterial(), (_at, volume) => soaked.push(volume));
    pools.update(0);
    pools.land(new Vector3(0, 0, 0), 2, 0);
    pools.land(new Vector3(0.002, 0, 0), 1, 0);
    expect(pools.count).toBe(1);
    expect(pools.volume).toBeCloseTo(3, 9);
    expect(pools.standing).toBeCloseTo(3, 9);
    expect(pools.update(WICK_SECONDS)).toBe(true);
    // After one time constant, 1/e of it still stands; the rest is in the cloth (told to the drape).
    expect(pools.standing).toBeCloseTo(3 / Math.E, 6);
    expect(pools.volume).toBeCloseTo(3, 9);
    expect(soaked.at(-1)).toBeCloseTo(3, 9);
    // Long after, all of it has soaked in and nothing changes any more.
    pools.update(100 * WICK_SECONDS);
    pools.update(101 * WICK_SECONDS);
    expect(pools.standing).toBe(0);
    expect(pools.update(102 * WICK_SECONDS)).toBe(false);
    expect(pools.volume).toBeCloseTo(3, 9);
  });
});
