// Blood pixels in a screenshot, counted inside the browser (no PNG decoder needed in node).
import type { Page } from "playwright-core";

/** Blood is a dark, saturated red on screen; tissue is a lighter pink-red, the background grey. */
export const BLOOD = { minRed: 90, maxGreen: 40, maxBlue: 40 } as const;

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

export async function bloodPixels(
  page: Page,
  png: Buffer,
  probes: { x: number; y: number }[] = [],
  radius = 30,
): Promise<BloodPixels> {
  return page.evaluate(
    async ({ b64, probes, radius, t }) => {
      const bytes = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
      const bitmap = await createImageBitmap(new Blob([bytes], { type: "image/png" }));
      const canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
      const ctx = canvas.getContext("2d")!;
      ctx.drawImage(bitmap, 0, 0);
      const { data, width, height } = ctx.getImageData(0, 0, bitmap.width, bitmap.height);
      let count = 0;
      let sx = 0;
      let sy = 0;
      const rows = new Uint32Array(height);
      const near = probes.map(() => 0);
      for (let y = 0; y < height; y++) {
        for (let x = 0; x < width; x++) {
          const i = (y * width + x) * 4;
          const r = data[i];
          const g = data[i + 1];
          const b = data[i + 2];
          if (r > t.minRed && g < t.maxGreen && b < t.maxBlue) {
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
    },
    { b64: png.toString("base64"), probes, radius, t: BLOOD },
  );
}
