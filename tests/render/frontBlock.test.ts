// A front's block against the tiles it is drawn over: where it stops, its surface must meet
// theirs edge for edge (no crack round the moving droplet), and it must draw the groove
// balls the tiles have not drawn yet.
import { describe, expect, it } from "vitest";
import { Mesh, MeshBasicMaterial } from "three";
import { FrontBlock } from "../../web/src/render/FrontBlock.js";
import { TileGrid } from "../../web/src/render/TileGrid.js";
import { TileMeshes } from "../../web/src/render/TileMeshes.js";
import { GROOVE_SUPPORT, blobWeight, grooveWeight, type FieldBall } from "../../web/src/render/field.js";

const r = 0.002;
const cellSize = r / 3.5;
const material = new MeshBasicMaterial();

function grooveBall(x: number, y: number, z: number): FieldBall {
  return { x, y, z, radius: GROOVE_SUPPORT * r, weight: grooveWeight(r / 4, r), born: x, depth: 1 };
}

function droplet(x: number, y: number, z: number): FieldBall {
  const iso = 1.6 * r;
  return { x, y, z, radius: 1.4 * iso, weight: blobWeight(iso, 1.4 * iso), axis: [1, 0, 0], stretch: 1.5 };
}

const key = (p: ArrayLike<number>, i: number) =>
  `${p[3 * i].toFixed(9)},${p[3 * i + 1].toFixed(9)},${p[3 * i + 2].toFixed(9)}`;

/** The vertex of each drawn triangle corner, in order (a front's mesh is indexed). */
function corners(mesh: Mesh): number[] {
  const g = mesh.geometry;
  const n = g.drawRange.count;
  return g.index ? Array.from(g.index.array.subarray(0, n)) : Array.from({ length: n }, (_, i) => i);
}

/** The front mesh's open edges (used by one triangle only), as vertex keys. */
function openEdgeVertices(mesh: Mesh): string[] {
  const p = mesh.geometry.getAttribute("position").array;
  const v = corners(mesh);
  const edges = new Map<string, number>();
  for (let t = 0; t < v.length; t += 3) {
    for (let e = 0; e < 3; e++) {
      const [a, b] = [key(p, v[t + e]), key(p, v[t + ((e + 1) % 3)])].sort();
      if (a === b) continue; // degenerate (a vertex on a cell corner)
      edges.set(`${a}|${b}`, (edges.get(`${a}|${b}`) ?? 0) + 1);
    }
  }
  return [...edges].filter(([, c]) => c === 1).flatMap(([e]) => e.split("|"));
}

function tileVertexKeys(tiles: TileMeshes): Set<string> {
  const keys = new Set<string>();
  tiles.traverse((o) => {
    if (!(o instanceof Mesh)) return;
    const p = o.geometry.getAttribute("position");
    for (let i = 0; i < p.count; i++) keys.add(key(p.array, i));
  });
  return keys;
}

describe("FrontBlock", () => {
  it("meets the frozen tiles edge for edge round a droplet on the groove, and draws the groove the tiles have not", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const tiles = new TileMeshes(grid, material);
    const y = 0.3 * grid.tileSize;
    const z = 0.55 * grid.tileSize;
    // 6 cm of groove along x, drawn and frozen in the tiles.
    for (let k = 0; k < 120; k++) grid.addBall(grooveBall(0.002 + (k * r) / 4, y, z));
    for (const tile of [...grid.pending]) tiles.draw(tile);
    // 1 cm more the tiles have not drawn (undrawn), and the droplet at its end, across a tile border.
    const block = new FrontBlock(material);
    for (let k = 120; k < 140; k++) {
      const ball = grooveBall(0.002 + (k * r) / 4, y, z);
      block.undrawn.push({ ball, tiles: grid.addBall(ball) });
    }
    block.droplet = droplet(0.002 + (140 * r) / 4, y, z);
    grid.startFrame();
    block.draw(grid, [block.droplet]);
    expect(block.triangles).toBeGreaterThan(300);
    const open = openEdgeVertices(block.mesh);
    const drawn = tileVertexKeys(tiles);
    expect(open.length).toBeGreaterThan(20);
    let met = 0;
    for (const v of open) if (drawn.has(v)) met++;
    expect(met).toBe(open.length);
    // The undrawn stretch (x 6.2 … 7.2 cm) is in the block's mesh, not in the tiles'.
    const stretch = (x: number) => x > 0.0645 && x < 0.0675;
    const p = block.mesh.geometry.getAttribute("position");
    let undrawn = 0;
    for (const i of corners(block.mesh)) if (stretch(p.getX(i))) undrawn++;
    expect(undrawn).toBeGreaterThan(30);
    expect([...drawn].filter((v) => stretch(Number(v.split(",")[0])))).toEqual([]);
    // The droplet's vertices say so in b (0), the groove's in the block say 1.
    const c = block.mesh.geometry.getAttribute("color");
    let bead = 0;
    for (const i of corners(block.mesh)) if (c.getZ(i) < 0.01) bead++;
    expect(bead).toBeGreaterThan(50);
    block.dispose();
    tiles.dispose();
  });

  it("hands its balls over: once the tiles are redone it has nothing left and stops drawing", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    const tiles = new TileMeshes(grid, material);
    const block = new FrontBlock(material);
    for (let k = 0; k < 40; k++) {
      const ball = grooveBall(0.002 + (k * r) / 4, 0.004, 0.004);
      block.undrawn.push({ ball, tiles: grid.addBall(ball) });
    }
    block.settle();
    expect(block.undrawn).toHaveLength(40);
    for (const tile of [...grid.pending]) tiles.draw(tile);
    block.settle();
    expect(block.idle).toBe(true);
    block.draw(grid, []);
    expect(block.mesh.visible).toBe(false);
    block.dispose();
    tiles.dispose();
  });

  it("leaves out what lies below the tissue, and draws all above it the same", () => {
    const grid = new TileGrid({ cellSize, tileCells: 24 });
    // Tissue tilted in y and z; the droplet sits on it, its centre 0.35 iso radii up.
    const n = [0, 0.6, 0.8] as const;
    const foot = [0.3 * grid.tileSize, 0.4 * grid.tileSize, 0.5 * grid.tileSize];
    const lift = 0.35 * 1.6 * r;
    const height = (p: ArrayLike<number>, i: number) =>
      (p[3 * i] - foot[0]) * n[0] + (p[3 * i + 1] - foot[1]) * n[1] + (p[3 * i + 2] - foot[2]) * n[2];
    const drawWith = (tissue: boolean) => {
      const d = droplet(foot[0], foot[1] + n[1] * lift, foot[2] + n[2] * lift);
      if (tissue) d.tissue = [n[0], n[1], n[2], n[1] * foot[1] + n[2] * foot[2]];
      const block = new FrontBlock(material);
      block.droplet = d;
      grid.startFrame();
      block.draw(grid, [d]);
      const p = block.mesh.geometry.getAttribute("position").array;
      const drawn = corners(block.mesh);
      const heights = drawn.map((i) => height(p, i));
      const above = new Set<string>();
      for (const i of drawn) if (height(p, i) > cellSize) above.add(key(p, i));
      const triangles = block.triangles;
      block.dispose();
      return { heights, above, triangles };
    };
    const all = drawWith(false);
    const clipped = drawWith(true);
    // Without the tissue the droplet's underside is drawn, well below it.
    expect(Math.min(...all.heights)).toBeLessThan(-2.5 * cellSize);
    // With it: nothing deeper than the cells touching half a cell below the tissue…
    expect(Math.min(...clipped.heights)).toBeGreaterThan(-(0.5 + Math.sqrt(3)) * cellSize);
    expect(clipped.triangles).toBeLessThan(0.9 * all.triangles);
    // …the surface still goes down through the tissue line (no gap where it meets the tissue)…
    expect(clipped.heights.filter((h) => h < -0.25 * cellSize).length).toBeGreaterThan(20);
    // …and everything above it is the very same surface.
    expect(clipped.above.size).toBeGreaterThan(200);
    expect([...all.above].filter((v) => !clipped.above.has(v))).toEqual([]);
    expect(clipped.above.size).toBe(all.above.size);
  });
});
