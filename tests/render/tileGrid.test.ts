import { describe, expect, it } from "vitest";
import { TileGrid, type Tile } from "../../web/src/render/TileGrid.js";
import {
  GROOVE_SUPPORT,
  ISOLATION,
  accumulateBall,
  fieldAt,
  fieldBlock,
  grooveWeight,
  type FieldBall,
} from "../../web/src/render/field.js";
import { MeshBuffers, polygonize } from "../../web/src/render/polygonize.js";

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

/** A track down a bent line, laid `perFrame` balls a frame; every pending tile polygonized each frame (no front holds any). */
function simulate(grid: TileGrid, frames: number, perFrame: number) {
  const spacing = r / 4;
  // Bends left and right but keeps going down: the track never comes back to a tile it left.
  const track = (s: number): [number, number, number] => [0.02 * Math.sin(s * 12), -s, 0.006 * Math.cos(s * 9)];
  let laid = 0;
  const polygonized: number[] = [];
  for (let frame = 0; frame < frames; frame++) {
    for (let i = 0; i < perFrame; i++) grid.addBall(grooveBall(...track((laid += spacing))));
    const todo = [...grid.pending];
    polygonized.push(todo.length);
    for (const tile of todo) grid.markPolygonized(tile);
  }
  return { polygonized };
}

/** A tile's triangles from the sparse polygonizer, world positions. */
function tileVertices(grid: TileGrid, tile: Tile): number[][] {
  const out = new MeshBuffers();
  const last = grid.size - 3;
  polygonize(grid.fieldOf(tile), { iso: ISOLATION, cellSize: grid.cellSize, cells: [1, last, 1, last, 1, last] }, out);
  return Array.from({ length: out.count }, (_, v) => [...out.positions.subarray(3 * v, 3 * v + 3)]);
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
    const fa = grid.fieldOf(a).field;
    const fb = grid.fieldOf(b).field;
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
    const exact = fieldAt(balls, p);
    expect(fa[((n / 2) * n + n / 2) * n + n - 2]).toBeCloseTo(exact, 4);
  });

  it("polygonizes seamlessly: vertices on the shared plane agree between tiles", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const border = grid.tileSize;
    const mid = 0.5 * grid.tileSize;
    // A groove crossing the x border at an angle.
    for (let k = 0; k < 60; k++) {
      const s = (k * r) / 4;
      grid.addBall(grooveBall(border - 7 * r + s, mid + 0.4 * s, mid + 0.2 * s));
    }
    const planes: string[][] = [];
    for (const key of ["0,0,0", "1,0,0"]) {
      const vertices = tileVertices(grid, grid.tiles.get(key)!);
      expect(vertices.length).toBeGreaterThan(0);
      planes.push(
        vertices.filter((v) => Math.abs(v[0] - border) < 1e-7).map((v) => `${v[1].toFixed(7)},${v[2].toFixed(7)}`),
      );
    }
    const a = new Set(planes[0]);
    const b = new Set(planes[1]);
    expect(a.size).toBeGreaterThan(8);
    expect([...a].sort()).toEqual([...b].sort());
  });

  it("polygonizes like three's MarchingCubes would: a closed tube whose normals point out of it", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const mid = 0.5 * grid.tileSize;
    for (let k = 0; k < 40; k++) grid.addBall(grooveBall(mid - 5 * r + (k * r) / 4, mid, mid));
    const out = new MeshBuffers();
    const last = grid.size - 3;
    const tile = grid.tiles.get("0,0,0")!;
    const triangles = polygonize(
      grid.fieldOf(tile),
      { iso: ISOLATION, cellSize, cells: [1, last, 1, last, 1, last] },
      out,
    );
    expect(triangles).toBeGreaterThan(200);
    let checked = 0;
    for (let v = 0; v < out.count; v++) {
      const [x, y, z] = out.positions.subarray(3 * v, 3 * v + 3);
      if (x < mid - 3 * r || x > mid + 3 * r) continue; // the middle, away from the capped ends
      // On the tube of radius r round the line (y, z) = (mid, mid), normal pointing away from it.
      expect(Math.hypot(y - mid, z - mid) / r).toBeCloseTo(1, 1);
      const [nx, ny, nz] = out.normals.subarray(3 * v, 3 * v + 3);
      expect((ny * (y - mid) + nz * (z - mid)) / Math.hypot(y - mid, z - mid)).toBeGreaterThan(0.95);
      expect(Math.abs(nx)).toBeLessThan(0.2);
      checked++;
    }
    expect(checked).toBeGreaterThan(100);
    // Winding as three's: counter-clockwise seen from outside (the face normal agrees with the vertex normals).
    for (let t = 0; t < out.count; t += 3) {
      const p = [0, 1, 2].map((k) => out.positions.subarray(3 * (t + k), 3 * (t + k) + 3));
      const e1 = [0, 1, 2].map((k) => p[1][k] - p[0][k]);
      const e2 = [0, 1, 2].map((k) => p[2][k] - p[0][k]);
      const face = [e1[1] * e2[2] - e1[2] * e2[1], e1[2] * e2[0] - e1[0] * e2[2], e1[0] * e2[1] - e1[1] * e2[0]];
      const n = out.normals.subarray(3 * t, 3 * t + 3);
      if (Math.hypot(...face) > 1e-14) expect(face[0] * n[0] + face[1] * n[1] + face[2] * n[2]).toBeGreaterThan(0);
    }
  });

  it("draws the same triangles indexed (vertices written once, arrays grown mid-pass) as three's one vertex per corner", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const mid = 0.5 * grid.tileSize;
    // Three wavy grooves across the whole tile: more vertices than MeshBuffers starts with (1024).
    for (const dz of [-0.0035, 0, 0.0035]) {
      for (let k = 0; k < 60; k++) grid.addBall(grooveBall(k * (r / 4), mid + 0.003 * Math.sin(k / 7), mid + dz));
    }
    const tile = grid.tiles.get("0,0,0")!;
    const last = grid.size - 3;
    const cells = [1, last, 1, last, 1, last] as const;
    const flat = new MeshBuffers();
    const indexed = new MeshBuffers();
    const a = polygonize(grid.fieldOf(tile), { iso: ISOLATION, cellSize, cells }, flat);
    const b = polygonize(grid.fieldOf(tile), { iso: ISOLATION, cellSize, cells, indexed: true }, indexed);
    expect(indexed.count).toBeGreaterThan(1024);
    expect(b).toBe(a);
    expect(indexed.indexCount).toBe(flat.count);
    let checked = 0;
    for (let n = 0; n < flat.count; n++) {
      const v = indexed.indices[n];
      for (const key of ["positions", "normals", "colors"] as const) {
        expect(Array.from(indexed[key].subarray(3 * v, 3 * v + 3))).toEqual(
          Array.from(flat[key].subarray(3 * n, 3 * n + 3)),
        );
      }
      checked++;
    }
    expect(checked).toBeGreaterThan(3000);
  });

  it("freezes tiles behind the track and never polygonizes them again", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    simulate(grid, 600, 2);
    const stats = grid.stats();
    expect(stats.frozen).toBe(stats.tiles);
    expect(stats.tiles).toBeGreaterThan(30);
    const counts = new Map([...grid.tiles.values()].map((t) => [t, t.polygonizations]));
    expect([...grid.pending]).toEqual([]);
    for (const [tile, count] of counts) expect(tile.polygonizations).toBe(count);
  });

  it("does a frame's work where balls land only: the cost does not grow with the groove's length", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const { polygonized } = simulate(grid, 1200, 2);
    const mean = (a: number[]) => a.reduce((x, y) => x + y, 0) / a.length;
    expect(mean(polygonized.slice(950, 1150))).toBeLessThan(1.5 * mean(polygonized.slice(50, 250)));
    expect(Math.max(...polygonized)).toBeLessThanOrEqual(8);
  });

  it("opens a frozen tile again only when balls come into it or go out of it, and only that tile", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const ball = grooveBall(0.005, 0.005, 0.005);
    const far = grooveBall(0.005 + 3 * grid.tileSize, 0.005, 0.005);
    grid.addBall(ball);
    grid.addBall(far);
    for (const t of [...grid.pending]) {
      grid.fieldOf(t);
      grid.markPolygonized(t);
    }
    expect([...grid.pending]).toEqual([]);
    const tile = grid.tiles.get("0,0,0")!;
    const other = grid.tiles.get("3,0,0")!;
    expect(tile.frozen).toBe(true);
    grid.coolIdle(-1);
    expect(tile.block).toBeNull(); // frozen tiles keep only their ball list
    const second = grooveBall(0.0052, 0.005, 0.005);
    grid.addBall(second);
    expect(tile.frozen).toBe(false);
    expect([...grid.pending]).toEqual([tile]);
    grid.markPolygonized(tile);
    // Taking a ball out: only the tile that held it, its field rebuilt from the balls left.
    const changed = grid.removeBalls(grid.tiles.values(), (b) => b === second);
    expect(changed).toEqual([tile]);
    expect([...grid.pending]).toEqual([tile]);
    expect(other.frozen).toBe(true);
    expect(tile.balls).toEqual([ball]);
    const only = fieldBlock([grid.size, grid.size, grid.size], [...tile.first]);
    accumulateBall(only, cellSize, ball);
    expect(grid.fieldOf(tile).field).toEqual(only.field);
    expect(only.field.some((v) => v > 0)).toBe(true);
  });
});
