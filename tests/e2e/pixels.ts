// Blood pixels in a screenshot, counted in node (pngjs decodes it).
import { PNG } from "pngjs";

/**
 * Blood is a saturated red on screen: green and blue each under 0.22 of red. The liver's
 * red-brown has green about 0.38 of red in light and shade alike, blood about 0.17.
 */
export const BLOOD = { minRed: 60, maxGreenOfRed: 0.22, maxBlueOfRed: 0.22 } as const;

export interface BloodPixels {
  count: number;
  /** Centroid, CSS px (screenshots are taken at device scale 1). */
  cx: number;
  cy: number;
  /** Lowest (largest y) blood row, ignoring the last 1% of pixels. */
  bottom: number;
  top: number;
  /** Blood pixels within `radius` of each probe point. */
  near: number[];
}

/** A screen box, CSS px (as playwright's `boundingBox()` gives). */
export interface Region {
  x: number;
  y: number;
  width: number;
  height: number;
}

export interface BloodPixelOptions {
  /** Probe radius, CSS px (default 30). */
  radius?: number;
  /** Count only pixels inside this box (default: the whole screenshot). Results stay in screenshot px. */
  region?: Region;
  /**
   * A screenshot of the same view before: pixels that were blood-coloured there already
   * (dark, grazing-angle tissue at the silhouette) are not counted. The camera must not move.
   */
  baseline?: Buffer;
}

/** A screenshot's pixels, RGBA row by row (decoded here: a decode in the page waits on its slow frames). */
export interface Pixels {
  data: Uint8Array;
  width: number;
  height: number;
}

export function decodePng(png: Buffer): Pixels {
  const { data, width, height } = PNG.sync.read(png);
  return { data, width, height };
}

export function bloodPixels(
  png: Buffer,
  probes: { x: number; y: number }[] = [],
  { radius = 30, region, baseline }: BloodPixelOptions = {},
): BloodPixels {
  const { data, width, height } = decodePng(png);
  const before = baseline ? decodePng(baseline).data : null;
  const isBlood = (d: Uint8Array, i: number) =>
    d[i] > BLOOD.minRed && d[i + 1] < BLOOD.maxGreenOfRed * d[i] && d[i + 2] < BLOOD.maxBlueOfRed * d[i];
  let count = 0;
  let sx = 0;
  let sy = 0;
  const rows = new Uint32Array(height);
  const near = probes.map(() => 0);
  const x0 = region ? Math.max(0, Math.ceil(region.x)) : 0;
  const y0 = region ? Math.max(0, Math.ceil(region.y)) : 0;
  const x1 = region ? Math.min(width, Math.floor(region.x + region.width)) : width;
  const y1 = region ? Math.min(height, Math.floor(region.y + region.height)) : height;
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const i = (y * width + x) * 4;
      if (isBlood(data, i) && !(before && isBlood(before, i))) {
        count++;
        sx += x;
        sy += y;
        rows[y]++;
        probes.forEach((p, k) => {
          if ((x - p.x) ** 2 + (y - p.y) ** 2 <= radius * radius) near[k]++;
        });
      }
    }
  }
  const cut = Math.floor(count * 0.01);
  let seen = 0;
  let bottom = -1;
  for (let y = height - 1; y >= 0; y--) {
    seen += rows[y];
    if (seen > cut) {
      bottom = y;
      break;
    }
  }
  seen = 0;
  let top = -1;
  for (let y = 0; y < height; y++) {
    seen += rows[y];
    if (seen > cut) {
      top = y;
      break;
    }
  }
  return { count, cx: count ? sx / count : NaN, cy: count ? sy / count : NaN, bottom, top, near };
}
