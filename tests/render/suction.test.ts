// Suction through the real core, drawn: the view takes what the core's suction removed out of
// its tiles (takeRemovedBalls), polygonizes again only the frozen tiles that held those
// balls, and leaves every other frozen tile as it was.
import { afterEach, beforeAll, describe, expect, it } from "vitest";
import { Bleeding, initNode, Surface } from "../../web/src/core/node.js";
import { BleedingView } from "../../web/src/render/BleedingView.js";
import type { Tile } from "../../web/src/render/TileGrid.js";
import { slope } from "../meshes.js";

let surface: Surface;
beforeAll(async () => {
  await initNode();
  const { positions, indices } = slope();
  surface = Surface.fromArrays(positions, indices);
});
let view: BleedingView | null = null;
let bleeding: Bleeding | null = null;

afterEach(() => {
  view?.dispose();
  bleeding?.free();
  view = null;
  bleeding = null;
});

const originsOf = (tile: Tile) => new Set(tile.balls.map((b) => String(b.origin?.join())));

describe("suction drawn", () => {
  it("redraws only the frozen tiles that held the balls the core's suction took", () => {
    bleeding = new Bleeding(surface, { rate: 6, clotHalfLife: 0 });
    // No frame budget: a loaded machine must not leave balls queued for tiles counted as done.
    view = new BleedingView(bleeding, { surface, frameBudget: 1e6 });
    const id = view.addSource([0, 1, -0.09]);
    for (let i = 0; i < 180; i++) view.update(1 / 60);
    // Clipped, the wound lays nothing more and its sucked groove stays clear (no re-forming).
    bleeding.clip(id);
    for (let i = 0; i < 30; i++) view.update(1 / 60);

    expect(view.backlog().queued).toBe(0);
    const frozen = [...view.grid.tiles.values()].filter((t) => t.frozen);
    expect(frozen.length).toBeGreaterThan(4);
    // The tip over a ball in the middle of the frozen groove.
    const middle = frozen[Math.floor(frozen.length / 2)].balls[0];
    expect(middle.origin).toBeDefined();
    const counts = new Map(frozen.map((t) => [t, t.polygonizations]));
    const before = new Map(frozen.map((t) => [t, originsOf(t)]));
    const allOrigins = () => new Set([...view!.grid.tiles.values()].flatMap((t) => [...originsOf(t)]));
    const drawnBefore = allOrigins();

    const taken = bleeding.suction([...middle.origin!] as [number, number, number], 0.003, 10);
    expect(taken.balls).toBeGreaterThan(3);
    for (let i = 0; i < 100 && (i === 0 || view.busy); i++) view.update(1 / 60);

    // Exactly the balls the core took are gone from the drawing (the front may lay new ones meanwhile).
    const drawnAfter = allOrigins();
    expect([...drawnBefore].filter((o) => !drawnAfter.has(o)).length).toBe(taken.balls);
    let holding = 0;
    for (const tile of frozen) {
      const lost = [...before.get(tile)!].some((o) => !originsOf(tile).has(o));
      if (lost) {
        holding++;
        expect(tile.polygonizations).toBe(counts.get(tile)! + 1);
      } else expect(tile.polygonizations).toBe(counts.get(tile));
      expect(tile.frozen).toBe(true);
    }
    expect(holding).toBeGreaterThan(0);
    expect(holding).toBeLessThan(frozen.length);
  });
});
