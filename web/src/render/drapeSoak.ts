// Blood soaked into the drape's cotton, painted into a texture over the middle of the drape
// (where drops land): a landed drop leaves a round-ish drip stain with a slightly uneven
// crown and a few satellite droplets; a puddle wicks into an irregular soaked patch that
// grows with the blood the puddle has given up. Areas follow from volumes: cotton holds
// SOAK_CAPACITY mL per cm² (a drape's absorbent layers), so a stain's area is its volume
// over that. R = soaked (0–1, soft edge), G = the darker rim blood leaves where it stops
// wicking (the "coffee ring" of a drying stain).
import { DataTexture, LinearFilter, RGFormat, UnsignedByteType } from "three";

/** mL of blood a cm² of drape holds when soaked through. */
export const SOAK_CAPACITY = 0.1;
/** Texels per side of the soak texture. */
const SIZE = 1024;

/** A fixed hash of an integer pair to [0, 1). */
function hash(a: number, b: number): number {
  let h = Math.imul(a | 0, 374761393) ^ Math.imul(b | 0, 668265263);
  h = Math.imul(h ^ (h >>> 13), 1274126177);
  return ((h ^ (h >>> 16)) >>> 0) / 4294967296;
}

/** Radius in m of the cotton `volume` mL soaks through. */
export function soakedRadius(volume: number): number {
  return Math.sqrt((Math.max(0, volume) / SOAK_CAPACITY / Math.PI) * 1e-4);
}

/**
 * An outline that wanders around a circle: a few low harmonics (cotton wicks unevenly)
 * and, with `crown`, finer ones (the rim a drop's impact throws up), with random phases
 * from `seed`. Returns the radius factor at angle θ (mean 1).
 */
export function outline(seed: number, crown: number): (theta: number) => number {
  const terms: [number, number, number][] = [];
  for (let k = 2; k <= 5; k++) terms.push([k, (0.13 / k) * (0.5 + hash(seed, k)), 6.283 * hash(seed, 10 + k)]);
  for (let k = 9; k <= 17; k += 2) terms.push([k, crown * (0.5 + hash(seed, k)), 6.283 * hash(seed, 30 + k)]);
  return (theta) => terms.reduce((f, [k, a, phase]) => f + a * Math.sin(k * theta + phase), 1);
}

export class DrapeSoak {
  readonly texture: DataTexture;
  /** Half the side of the square the texture covers, in the drape's frame (m). */
  readonly half: number;
  private readonly data: Uint8Array;

  constructor(half: number) {
    this.half = half;
    this.data = new Uint8Array(SIZE * SIZE * 2);
    this.texture = new DataTexture(this.data, SIZE, SIZE, RGFormat, UnsignedByteType);
    this.texture.magFilter = this.texture.minFilter = LinearFilter;
    this.texture.generateMipmaps = false;
    this.texture.name = "drape soak";
    this.texture.needsUpdate = true;
  }

  /**
   * A drop of `volume` mL landed at (x, z) (drape frame; `scale` m of world per unit of
   * it): its stain, with a few satellites thrown out by the impact.
   */
  drip(x: number, z: number, volume: number, scale: number): void {
    const radius = soakedRadius(volume) / scale;
    const seed = Math.floor(x * 1e5) ^ Math.floor(z * 1e5 * 3);
    this.blot(x, z, radius, outline(seed, 0.015), 0.8);
    const satellites = Math.floor(2 + 5 * hash(seed, 1));
    for (let i = 0; i < satellites; i++) {
      const angle = 6.283 * hash(seed, 100 + i);
      const distance = radius * (1.5 + 1.2 * hash(seed, 200 + i));
      const r = radius * (0.06 + 0.14 * hash(seed, 300 + i));
      this.blot(x + distance * Math.cos(angle), z + distance * Math.sin(angle), r, () => 1, 0.6);
    }
  }

  /** A puddle's soaked patch: `volume` mL wicked into the cotton around (x, z), its outline from `seed`. */
  soak(x: number, z: number, volume: number, scale: number, seed: number): void {
    this.blot(x, z, soakedRadius(volume) / scale, outline(seed, 0.008), 1, true);
  }

  /** Clean cotton again. */
  clear(): void {
    this.data.fill(0);
    this.texture.needsUpdate = true;
  }

  dispose(): void {
    this.texture.dispose();
  }

  /**
   * Soaks the texels inside `radius`·shape(θ) of (x, z), a soft edge and a darker rim of
   * strength `rim`; `spread`: the same patch grown, its rim moves out (no ring left inside).
   */
  private blot(
    x: number,
    z: number,
    radius: number,
    shape: (theta: number) => number,
    rim: number,
    spread = false,
  ): void {
    const texel = (2 * this.half) / SIZE;
    const reach = radius * 1.35 + 2 * texel;
    const i0 = Math.max(0, Math.floor((x - reach + this.half) / texel));
    const i1 = Math.min(SIZE - 1, Math.ceil((x + reach + this.half) / texel));
    const j0 = Math.max(0, Math.floor((z - reach + this.half) / texel));
    const j1 = Math.min(SIZE - 1, Math.ceil((z + reach + this.half) / texel));
    if (i0 > i1 || j0 > j1) return;
    // The edge: sharp where the blood stopped wicking (a texel and a half, or 3 % of a small stain).
    const edge = Math.max(1.5 * texel, 0.03 * radius);
    for (let j = j0; j <= j1; j++) {
      const dz = (j + 0.5) * texel - this.half - z;
      for (let i = i0; i <= i1; i++) {
        const dx = (i + 0.5) * texel - this.half - x;
        const d = Math.hypot(dx, dz);
        if (d > reach) continue;
        const boundary = radius * shape(Math.atan2(dz, dx));
        const inside = Math.min(1, Math.max(0, (boundary - d) / edge + 0.5));
        if (inside <= 0) continue;
        const k = 2 * (j * SIZE + i);
        const soaked = Math.round(255 * inside);
        if (soaked > this.data[k]) this.data[k] = soaked;
        // The rim: strongest just inside the edge, fading over a quarter of the radius.
        const ring = Math.round(255 * rim * inside * Math.exp(-Math.max(0, boundary - d) / (0.12 * boundary + texel)));
        if (ring > this.data[k + 1] || (spread && inside >= 1)) this.data[k + 1] = ring;
      }
    }
    this.texture.needsUpdate = true;
  }
}
