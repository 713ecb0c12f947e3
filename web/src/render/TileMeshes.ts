// The tiles of a TileGrid on screen: one plain static mesh per tile, made by the sparse
// polygonizer from the tile's field when the grid has it pending, and left alone after
// (frozen), so a long groove costs nothing per frame. Balls coming into a frozen tile (a
// later cut, a pool) or taken out of it (suction) make it pending again.
import { BufferAttribute, BufferGeometry, Group, Mesh, type Material } from "three";
import { ISOLATION } from "./field.js";
import { MeshBuffers, polygonize } from "./polygonize.js";
import type { Tile, TileGrid } from "./TileGrid.js";

/** Bytes of one vertex in a groove mesh: position, normal and color, three floats each. */
export const BYTES_PER_VERTEX = 36;

export class TileMeshes extends Group {
  private readonly grid: TileGrid;
  private readonly bloodMaterial: Material;
  private readonly meshes = new Map<Tile, Mesh>();
  private readonly buffers = new MeshBuffers();

  constructor(grid: TileGrid, material: Material) {
    super();
    this.name = "tiles";
    this.grid = grid;
    this.bloodMaterial = material;
  }

  /** Polygonizes `tile` from the grid's field (its previous mesh is replaced). */
  draw(tile: Tile): void {
    const grid = this.grid;
    const block = grid.fieldOf(tile);
    const last = grid.size - 3;
    this.buffers.reset();
    polygonize(block, { iso: ISOLATION, cellSize: grid.cellSize, cells: [1, last, 1, last, 1, last] }, this.buffers);
    grid.markPolygonized(tile);
    this.replace(tile, this.buffers);
  }

  /** Vertex bytes held by the tiles' meshes. */
  get bytes(): number {
    let vertices = 0;
    for (const mesh of this.meshes.values()) vertices += mesh.geometry.getAttribute("position").count;
    return vertices * BYTES_PER_VERTEX;
  }

  /** Removes every tile's mesh. */
  removeAll(): void {
    for (const mesh of this.meshes.values()) {
      mesh.geometry.dispose();
      mesh.removeFromParent();
    }
    this.meshes.clear();
  }

  dispose(): void {
    this.removeAll();
  }

  private replace(tile: Tile, b: MeshBuffers): void {
    const old = this.meshes.get(tile);
    if (old) {
      old.geometry.dispose();
      old.removeFromParent();
      this.meshes.delete(tile);
    }
    if (b.count === 0) return;
    const n = b.count * 3;
    const geometry = new BufferGeometry();
    geometry.setAttribute("position", new BufferAttribute(b.positions.slice(0, n), 3));
    geometry.setAttribute("normal", new BufferAttribute(b.normals.slice(0, n), 3));
    geometry.setAttribute("color", new BufferAttribute(b.colors.slice(0, n), 3));
    geometry.computeBoundingSphere();
    const mesh = new Mesh(geometry, this.bloodMaterial);
    mesh.name = "frozen tile";
    mesh.matrixAutoUpdate = false;
    this.meshes.set(tile, mesh);
    this.add(mesh);
  }
}
