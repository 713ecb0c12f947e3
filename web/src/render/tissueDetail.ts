// The tissue's fine surface detail, made at run time (no image files): a tileable texture
// whose red channel is height (a liver's hexagonal lobules, about 1–2 mm, under a faint
// capsule wrinkle) and whose green channel is roughness (the capsule is wetter in the
// furrows between lobules). The tissue material samples it triplanar (the organ has no UVs).
import {
  DataTexture,
  LinearFilter,
  LinearMipmapLinearFilter,
  RGBAFormat,
  RepeatWrapping,
  UnsignedByteType,
} from "three";

/** Texels per side of the tile (a power of two, so it mipmaps). */
const SIZE = 256;
/** Lobule cells per side of the tile. */
const CELLS = 10;
/** Wrinkle noise lattice per side. */
const WRINKLES = 16;

/** A fixed hash of integer lattice points to [0, 1): the same texture on every run. */
function hash(x: number, y: number, seed: number): number {
  let h = Math.imul(x, 374761393) ^ Math.imul(y, 668265263) ^ Math.imul(seed, 2147483647);
  h = Math.imul(h ^ (h >>> 13), 1274126177);
  return ((h ^ (h >>> 16)) >>> 0) / 4294967296;
}

/** Distance to the nearest and second-nearest jittered cell centre (cells wrap at `cells`), in cell units. */
function cellular(u: number, v: number, cells: number): [number, number] {
  const x = u * cells;
  const y = v * cells;
  const cx = Math.floor(x);
  const cy = Math.floor(y);
  let d1 = Infinity;
  let d2 = Infinity;
  for (let j = -1; j <= 1; j++) {
    for (let i = -1; i <= 1; i++) {
      const gx = cx + i;
      const gy = cy + j;
      const wx = ((gx % cells) + cells) % cells;
      const wy = ((gy % cells) + cells) % cells;
      const px = gx + 0.15 + 0.7 * hash(wx, wy, 1);
      const py = gy + 0.15 + 0.7 * hash(wx, wy, 2);
      const d = Math.hypot(px - x, py - y);
      if (d < d1) [d1, d2] = [d, d1];
      else if (d < d2) d2 = d;
    }
  }
  return [d1, d2];
}

/** Smooth value noise on a lattice that wraps at `n`. */
function valueNoise(u: number, v: number, n: number, seed: number): number {
  const x = u * n;
  const y = v * n;
  const x0 = Math.floor(x);
  const y0 = Math.floor(y);
  const fx = x - x0;
  const fy = y - y0;
  const s = (t: number) => t * t * (3 - 2 * t);
  const at = (i: number, j: number) => hash((((x0 + i) % n) + n) % n, (((y0 + j) % n) + n) % n, seed);
  const a = at(0, 0) + (at(1, 0) - at(0, 0)) * s(fx);
  const b = at(0, 1) + (at(1, 1) - at(0, 1)) * s(fx);
  return a + (b - a) * s(fy);
}

/** The texels, made once per page (every organ on it shares them; each gets its own texture). */
let texels: Uint8Array | null = null;

/** The detail texture: R height, G roughness (0–255), tiling seamlessly. */
export function createTissueDetailTexture(): DataTexture {
  texels ??= makeTexels();
  const texture = new DataTexture(texels, SIZE, SIZE, RGBAFormat, UnsignedByteType);
  texture.wrapS = texture.wrapT = RepeatWrapping;
  texture.magFilter = LinearFilter;
  texture.minFilter = LinearMipmapLinearFilter;
  texture.generateMipmaps = true;
  texture.name = "tissue detail";
  texture.needsUpdate = true;
  return texture;
}

function makeTexels(): Uint8Array {
  const data = new Uint8Array(SIZE * SIZE * 4);
  for (let y = 0; y < SIZE; y++) {
    for (let x = 0; x < SIZE; x++) {
      const u = x / SIZE;
      const v = y / SIZE;
      const [d1, d2] = cellular(u, v, CELLS);
      // Lobules: domes with shallow furrows where two cells meet.
      const furrow = Math.min(1, (d2 - d1) * 3.5);
      const wrinkle = valueNoise(u, v, WRINKLES, 3) * 0.6 + valueNoise(u, v, WRINKLES * 2, 4) * 0.4;
      const height = 0.7 * Math.sqrt(furrow) + 0.3 * wrinkle;
      const roughness = 0.35 + 0.45 * furrow + 0.2 * (wrinkle - 0.5);
      const i = (y * SIZE + x) * 4;
      data[i] = Math.round(255 * Math.min(1, Math.max(0, height)));
      data[i + 1] = Math.round(255 * Math.min(1, Math.max(0, roughness)));
      data[i + 2] = 0;
      data[i + 3] = 255;
    }
  }
  return data;
}
