import { describe, expect, it } from "vitest";
import { MeshBasicMaterial, Vector3 } from "three";
import { MarchingCubes } from "three/examples/jsm/objects/MarchingCubes.js";
import { TileGrid, type Tile } from "../../web/src/render/TileGrid.js";
import { GROOVE_SUPPORT, ISOLATION, fieldAt, grooveWeight, type FieldBall } from "../../web/src/render/field.js";

const r = 0.002;
const cellSize = r / 3.5;

function grooveBall(x: number, y: number, z: number, spacing = r / 4): FieldBall {
  return { x, y, z, radius: GROOVE_SUPPORT * r, weight: grooveWeight(spacing, r) };
}

/** World position of a tile's local sample (i, j, k). */
function samplePosition(grid: TileGrid, tile: Tile, i: number, j: number, k: number): [number, number, number] {
  return [
    (tile.first[0] + i) * grid.cellSize,
    (tile.first[1] + j) * grid.cellSize,
    (tile.first[2] + k) * grid.cellSize,
  ];
}

/** A droplet running down a bent track for `frames` frames, laying balls; the grid's loop as BleedingView runs it. */
function simulate(grid: TileGrid, frames: number, speedPerFrame: number) {
  const spacing = r / 4;
  // Bends left and right but keeps going down: the front never comes back to a tile it left.
  const track = (s: number): [number, number, number] => [0.02 * Math.sin(s * 12), -s, 0.006 * Math.cos(s * 9)];
  let laid = 0;
  const frozenAt = new Map<Tile, { frame: number; count: number }>();
  const perFrame: number[] = [];
  let violations = 0;
  for (let frame = 0; frame < frames; frame++) {
    const moving = frame < frames - 5;
    const front = Math.min(frame, frames - 5) * speedPerFrame;
    while (laid + spacing <= front) {
      laid += spacing;
      grid.addBall(grooveBall(...track(laid)));
    }
    const p = track(front);
    const dynamic: FieldBall[] = moving ? [{ x: p[0], y: p[1], z: p[2], radius: 3.5 * r, weight: 3 }] : [];
    const todo = grid.plan(dynamic);
    perFrame.push(todo.length);
    for (const tile of todo) {
      if (frozenAt.has(tile)) violations++;
      if (grid.markPolygonized(tile)) frozenAt.set(tile, { frame, count: tile.polygonizations });
    }
  }
  return { frozenAt, perFrame, violations };
}

describe("TileGrid", () => {
  it("sizes tiles in cells and shares one plane of samples between neighbours", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    expect(grid.stride).toBe(21);
    const a = grid.tilesFor(grooveBall(0.5 * grid.tileSize, 0.5 * grid.tileSize, 0.5 * grid.tileSize))[0];
    expect(a.index).toEqual([0, 0, 0]);
    const box = grid.drawBox(a);
    expect(box.min[0]).toBeCloseTo(0, 12);
    expect(box.max[0]).toBeCloseTo(grid.tileSize, 12);
  });

  it("puts a ball near a tile border into both tiles", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const border = grid.tileSize; // the plane x = tileSize is shared by tiles 0 and 1
    const mid = 0.5 * grid.tileSize;
    const ball = grooveBall(border - 0.3 * r, mid, mid);
    const tiles = grid.addBall(ball);
    const keys = tiles.map((t) => t.key).sort();
    expect(keys).toEqual(["0,0,0", "1,0,0"]);
    for (const t of tiles) expect(t.balls).toContain(ball);
    // A ball far inside one tile stays out of the others.
    expect(grid.addBall(grooveBall(mid, mid, mid)).map((t) => t.key)).toEqual(["0,0,0"]);
    // Its influence reaches 2r: a ball 2.5r from the border but inside tile 1's sample margin still counts.
    const far = grid.addBall(grooveBall(border + 2.5 * r, mid, mid)).map((t) => t.key);
    expect(far).toContain("1,0,0");
  });

  it("samples the same field at a shared border point from both tiles (and the true field)", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const border = grid.tileSize;
    const mid = 0.5 * grid.tileSize;
    const balls: FieldBall[] = [];
    for (let k = 0; k < 40; k++) balls.push(grooveBall(border - 4 * r + (k * r) / 4, mid + 0.2 * r * Math.sin(k), mid));
    for (const b of balls) grid.addBall(b);
    const a = grid.tiles.get("0,0,0")!;
    const b = grid.tiles.get("1,0,0")!;
    const dynamic: FieldBall = { x: border + 0.2 * r, y: mid, z: mid, radius: 4 * r, weight: 2 };
    grid.plan([dynamic]);
    const fa = new Float32Array(grid.size ** 3);
    const fb = new Float32Array(grid.size ** 3);
    grid.fillField(a, fa);
    grid.fillField(b, fb);
    const n = grid.size;
    let compared = 0;
    // Tile a's samples i = n-3 … n-1 are tile b's samples 0 … 2 (the overlap).
    for (let di = 0; di < 3; di++) {
      for (let j = 0; j < n; j++) {
        for (let k = 0; k < n; k++) {
          const va = fa[(k * n + j) * n + (n - 3 + di)];
          const vb = fb[(k * n + j) * n + di];
          expect(vb).toBe(va);
          expect(samplePosition(grid, a, n - 3 + di, j, k)).toEqual(samplePosition(grid, b, di, j, k));
          if (va > 0) compared++;
        }
      }
    }
    expect(compared).toBeGreaterThan(100);
    const p = samplePosition(grid, a, n - 2, n / 2, n / 2);
    const exact = fieldAt([...balls, dynamic], p);
    expect(fa[((n / 2) * n + n / 2) * n + n - 2]).toBeCloseTo(exact, 4);
  });

  it("polygonizes seamlessly: MarchingCubes vertices on the shared plane agree between tiles", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const border = grid.tileSize;
    const mid = 0.5 * grid.tileSize;
    // A groove crossing the x border at an angle.
    for (let k = 0; k < 60; k++) {
      const s = (k * r) / 4;
      grid.addBall(grooveBall(border - 7 * r + s, mid + 0.4 * s, mid + 0.2 * s));
    }
    const planes: Vector3[][] = [];
    for (const key of ["0,0,0", "1,0,0"]) {
      const tile = grid.tiles.get(key)!;
      const cubes = new MarchingCubes(grid.size, new MeshBasicMaterial(), false, false, 20000);
      cubes.isolation = ISOLATION;
      grid.fillField(tile, cubes.field);
      cubes.update();
      const half = grid.size / 2;
      const onPlane: Vector3[] = [];
      for (let v = 0; v < cubes.count; v++) {
        const local = new Vector3().fromArray(cubes.positionArray, v * 3);
        const world = local
          .multiplyScalar(half * cellSize)
          .add(new Vector3(...tile.first).addScalar(half).multiplyScalar(cellSize));
        if (Math.abs(world.x - border) < 1e-7) onPlane.push(world);
      }
      planes.push(onPlane);
      expect(cubes.count).toBeGreaterThan(0);
    }
    const key = (v: Vector3) => `${v.y.toFixed(7)},${v.z.toFixed(7)}`;
    const a = new Set(planes[0].map(key));
    const b = new Set(planes[1].map(key));
    expect(a.size).toBeGreaterThan(8);
    expect([...a].sort()).toEqual([...b].sort());
  });

  it("freezes tiles behind the front and never polygonizes them again", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const { frozenAt, violations } = simulate(grid, 600, 0.0006);
    expect(violations).toBe(0);
    for (const [tile, at] of frozenAt) expect(tile.polygonizations).toBe(at.count);
    // Every tile with blood ends frozen, and each was polygonized a bounded number of times.
    const stats = grid.stats();
    expect(stats.frozen).toBe(stats.tiles);
    expect(stats.tiles).toBeGreaterThan(30);
  });

  it("does a frame's work near the front only: the cost does not grow with the groove's length", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const { perFrame } = simulate(grid, 1200, 0.0006);
    const mean = (a: number[]) => a.reduce((x, y) => x + y, 0) / a.length;
    const early = perFrame.slice(50, 250);
    const late = perFrame.slice(950, 1150);
    // The groove is 3.5× longer late than early, the work per frame is the same.
    expect(mean(late)).toBeLessThan(1.5 * mean(early));
    // At most the 3×3×3 tiles around the front.
    expect(Math.max(...perFrame)).toBeLessThanOrEqual(27);
    // Total work is linear in the track's length, not quadratic.
    const half = new TileGrid({ cellSize, tileCells: 24 });
    simulate(half, 600, 0.0006);
    expect(grid.stats().total / half.stats().total).toBeLessThan(2.3);
  });

  it("opens a frozen tile again only when a later source lays balls in it", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const ball = grooveBall(0.005, 0.005, 0.005);
    grid.addBall(ball);
    for (const t of grid.plan([])) grid.markPolygonized(t);
    expect(grid.plan([])).toEqual([]);
    const tile = grid.tiles.get("0,0,0")!;
    expect(tile.frozen).toBe(true);
    expect(tile.staticField).toBeNull(); // frozen tiles keep only their ball list
    grid.addBall(grooveBall(0.0052, 0.005, 0.005));
    expect(tile.frozen).toBe(false);
    expect(grid.plan([])).toContain(tile);
  });
});
