// Colours in screenshots for the look test, measured in node (pngjs decodes them). A mask
// is a list of pixel indices (y · width + x) of one screenshot size.
import type { Page } from "playwright-core";
import { decodePng } from "./pixels.js";

export type Mask = number[];
export interface Rgb {
  r: number;
  g: number;
  b: number;
}

export interface RegionColors {
  /** Pixels measured. */
  count: number;
  mean: Rgb;
  /** The same pixels in the baseline (when given): what was there before. */
  around: Rgb;
  /** Light, unsaturated pixels among them (a grey or white glassy sheen). */
  greyish: number;
  mask: Mask;
}

export interface RegionOptions {
  /** Only pixels inside this client box (CSS px = screenshot px at device scale 1). */
  box?: { left: number; top: number; right: number; bottom: number };
  /** Only pixels where a click would land on the organ (sampled every 4 px). */
  onlyOrgan?: boolean;
  /** Only pixels that changed from this screenshot (by more than a little). */
  changedFrom?: Buffer;
  /** With `changedFrom`: only the changed region connected to this point (within 40 px of it, growing). */
  near?: { x: number; y: number };
  /** Exactly these pixels. */
  mask?: Mask;
}

/** Mean colour of the pixels of `png` that `options` pick. */
export async function regionColors(
  page: Page,
  png: Buffer,
  baseline: Buffer | null,
  options: RegionOptions,
): Promise<RegionColors> {
  let organ: number[] | null = null;
  if (options.onlyOrgan) {
    organ = await page.evaluate((box) => {
      const out: number[] = [];
      const w = window.innerWidth;
      for (let y = Math.ceil(box.top); y < box.bottom; y += 4) {
        for (let x = Math.ceil(box.left); x < box.right; x += 4)
          if (window.bloodstream!.hits(x, y)) out.push(y * w + x);
      }
      return out;
    }, options.box!);
  }
  const { data, width, height } = decodePng(png);
  const base = baseline ? decodePng(baseline).data : null;
  const changed = options.changedFrom ? decodePng(options.changedFrom).data : null;
  const { box, mask, near } = options;
  let pick: number[] = [];
  if (mask) pick = mask;
  else if (organ) pick = organ;
  else {
    const x0 = box ? Math.max(0, Math.ceil(box.left)) : 0;
    const x1 = box ? Math.min(width, Math.floor(box.right)) : width;
    const y0 = box ? Math.max(0, Math.ceil(box.top)) : 0;
    const y1 = box ? Math.min(height, Math.floor(box.bottom)) : height;
    const differs = (i: number) =>
      !changed ||
      Math.abs(data[4 * i] - changed[4 * i]) +
        Math.abs(data[4 * i + 1] - changed[4 * i + 1]) +
        Math.abs(data[4 * i + 2] - changed[4 * i + 2]) >
        45;
    if (near && changed) {
      // Grow from the pixels changed near the point, through changed pixels (the connected stain of blood).
      const seen = new Uint8Array(width * height);
      const stack: number[] = [];
      for (let y = Math.max(0, near.y - 40); y < Math.min(height, near.y + 40); y++) {
        for (let x = Math.max(0, near.x - 40); x < Math.min(width, near.x + 40); x++) {
          const i = y * width + x;
          if (differs(i)) {
            seen[i] = 1;
            stack.push(i);
          }
        }
      }
      while (stack.length) {
        const i = stack.pop()!;
        pick.push(i);
        const x = i % width;
        const y = (i - x) / width;
        for (const [dx, dy] of [
          [1, 0],
          [-1, 0],
          [0, 1],
          [0, -1],
        ]) {
          const nx = x + dx;
          const ny = y + dy;
          if (nx < x0 || ny < y0 || nx >= x1 || ny >= y1) continue;
          const j = ny * width + nx;
          if (!seen[j] && differs(j)) {
            seen[j] = 1;
            stack.push(j);
          }
        }
      }
    } else {
      for (let y = y0; y < y1; y++) for (let x = x0; x < x1; x++) if (differs(y * width + x)) pick.push(y * width + x);
    }
  }
  const sum = { r: 0, g: 0, b: 0 };
  const was = { r: 0, g: 0, b: 0 };
  let greyish = 0;
  for (const i of pick) {
    const r = data[4 * i];
    const g = data[4 * i + 1];
    const b = data[4 * i + 2];
    sum.r += r;
    sum.g += g;
    sum.b += b;
    if (Math.max(r, g, b) > 110 && Math.max(r, g, b) - Math.min(r, g, b) < 30) greyish++;
    if (base) {
      was.r += base[4 * i];
      was.g += base[4 * i + 1];
      was.b += base[4 * i + 2];
    }
  }
  const n = Math.max(1, pick.length);
  return {
    count: pick.length,
    mean: { r: sum.r / n, g: sum.g / n, b: sum.b / n },
    around: { r: was.r / n, g: was.g / n, b: was.b / n },
    greyish,
    mask: pick,
  };
}

/**
 * The shape of a patch of pixels (a mask of a `width`-px-wide screenshot): its length along
 * its main axis (2nd to 98th percentile), its mean thickness across it (pixels / length),
 * and the main axis' angle from the horizontal, degrees.
 */
export function streak(mask: Mask, width: number): { count: number; length: number; thickness: number; angle: number } {
  const n = mask.length;
  if (n === 0) return { count: 0, length: 0, thickness: 0, angle: 0 };
  let mx = 0;
  let my = 0;
  for (const i of mask) {
    mx += i % width;
    my += Math.floor(i / width);
  }
  mx /= n;
  my /= n;
  let xx = 0;
  let xy = 0;
  let yy = 0;
  for (const i of mask) {
    const dx = (i % width) - mx;
    const dy = Math.floor(i / width) - my;
    xx += dx * dx;
    xy += dx * dy;
    yy += dy * dy;
  }
  const theta = 0.5 * Math.atan2(2 * xy, xx - yy);
  const along = mask.map((i) => ((i % width) - mx) * Math.cos(theta) + (Math.floor(i / width) - my) * Math.sin(theta));
  along.sort((a, b) => a - b);
  const length = along[Math.floor(n * 0.98)] - along[Math.floor(n * 0.02)];
  return { count: n, length, thickness: n / Math.max(1, length), angle: (theta * 180) / Math.PI };
}
