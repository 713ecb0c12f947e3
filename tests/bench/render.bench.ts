// Render costs, the paper's key claim: the groove is static, so one frame costs the same
// however long the groove behind the front is. One frame = BleedingView.update(1/60): step
// the (real, WASM) bleeding, put the new balls into tiles, polygonize with three's
// MarchingCubes only the tiles the front is in or has just left (no WebGL: polygonizing is
// CPU work). Against it, a naive frame that also re-polygonizes every other tile the
// groove touches, as a renderer without frozen tiles must (its fields kept, so it pays only
// for marching cubes: a generous baseline).
import { bench, describe } from "vitest";
import { MarchingCubes } from "three/examples/jsm/objects/MarchingCubes.js";
import { Bleeding, initNode, Surface, type Vec3 } from "../../web/src/core/node.js";
import { BleedingView } from "../../web/src/render/BleedingView.js";
import type { Tile } from "../../web/src/render/TileGrid.js";
import { heightField } from "../meshes.js";

await initNode();

/** A 1 m × 1 m plane at 45° (falling toward +z): the front runs straight down it at c1·e^(−c2/2) ≈ 2.7 cm/s. */
const plane = heightField(40, 0.5, (_x, z) => -z);
const surface = Surface.fromArrays(plane.positions, plane.indices);
const TOP: Vec3 = [0, 0.48, -0.48];
const FRAME = 1 / 60;
/** Timed frames per run: the groove grows by about 2.7 cm while it is measured. */
const FRAMES = 60;

interface Groove {
  bleeding: Bleeding;
  view: BleedingView;
}

/** A fresh bleeding whose front has run `length` meters down the plane, still moving. */
function groove(length: number): Groove {
  const bleeding = new Bleeding(surface);
  const view = new BleedingView(bleeding, { surface });
  view.addSource(TOP);
  while (bleeding.droplet(0).travelled < length) view.update(1 / 20);
  view.update(FRAME); // settle: the tiles the front left in the last big step freeze
  if (bleeding.droplet(0).stop !== null) throw new Error(`the front stopped: ${bleeding.droplet(0).stop}`);
  return { bleeding, view };
}

function free({ bleeding, view }: Groove): void {
  view.dispose();
  bleeding.free();
}

function describeGroove(length: number): string {
  const g = groove(length);
  const s = g.view.stats();
  free(g);
  return `${length * 100} cm groove: ${s.tiles} tiles, ${s.frozenTiles} frozen`;
}

const SHORT = 0.01;
const LONG = 0.5;
const short = describeGroove(SHORT);
const long = describeGroove(LONG);

/** Timed frames only; each run (warm-up, then measurement) starts from a fresh groove. */
function frameBench(length: number, frame: (g: Groove) => void) {
  let current: Groove | null = null;
  return {
    fn: () => frame(current!),
    options: {
      time: 0,
      iterations: FRAMES,
      warmupTime: 0,
      warmupIterations: 5,
      setup: () => {
        if (current) free(current);
        current = groove(length);
      },
      teardown: () => {
        if (current) free(current);
        current = null;
      },
    },
  };
}

const incremental = (g: Groove) => g.view.update(FRAME);

/** One block for the naive pass; MarchingCubes.update() redoes the whole block. */
let scratch: MarchingCubes | null = null;
function naive(g: Groove): void {
  const grid = g.view.grid;
  const done = new Map<Tile, number>();
  for (const tile of grid.tiles.values()) done.set(tile, tile.polygonizations);
  g.view.update(FRAME);
  scratch ??= new MarchingCubes(grid.size, g.view.material, false, false, 12 * grid.size * grid.size);
  for (const tile of grid.tiles.values()) {
    if (tile.polygonizations !== done.get(tile)) continue; // the view just did this one
    grid.fillField(tile, scratch.field);
    scratch.normal_cache.fill(0);
    scratch.update();
  }
}

describe("one frame of BleedingView (1/60 s, one moving front, r = 2 mm)", () => {
  const a = frameBench(SHORT, incremental);
  const b = frameBench(LONG, incremental);
  const c = frameBench(LONG, naive);
  bench(`(a) ${short}, frozen tiles kept`, a.fn, a.options);
  bench(`(b) ${long}, frozen tiles kept`, b.fn, b.options);
  bench(`(c) ${long}, naive: every tile re-polygonized`, c.fn, c.options);
});
