// The tiles of a TileGrid on screen: one plain static mesh per tile, made by the sparse
// polygonizer from the tile's field when the grid has it pending, and left alone after
// (frozen), so a long groove costs nothing per frame. Indexed: each edge vertex once. Balls coming into a frozen tile (a
// later cut, a pool) or taken out of it (suction) make it pending again.
import { BufferAttribute, BufferGeometry, Group, Mesh, Sphere, Vector3, type Material } from "three";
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
    const cells = [1, last, 1, last, 1, last] as const;
    polygonize(block, { iso: ISOLATION, cellSize: grid.cellSize, cells, indexed: true }, this.buffers);
    grid.markPolygonized(tile);
    this.replace(tile, this.buffers);
  }

  /** Vertex and index bytes held by the tiles' meshes. */
  get bytes(): number {
    let bytes = 0;
    for (const mesh of this.meshes.values()) {
      bytes += mesh.geometry.getAttribute("position").count * BYTES_PER_VERTEX;
      bytes += (mesh.geometry.index?.count ?? 0) * 4;
    }
    return bytes;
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
    if (b.indexCount === 0) return;
    const n = b.count * 3;
    const geometry = new BufferGeometry();
    geometry.setAttribute("position", new BufferAttribute(b.positions.slice(0, n), 3));
    geometry.setAttribute("normal", new BufferAttribute(b.normals.slice(0, n), 3));
    geometry.setAttribute("color", new BufferAttribute(b.colors.slice(0, n), 3));
    geometry.setIndex(new BufferAttribute(b.indices.slice(0, b.indexCount), 1));
    geometry.boundingSphere = tileSphere(this.grid, tile);
    const mesh = new Mesh(geometry, this.bloodMaterial);
    mesh.name = "frozen tile";
    mesh.matrixAutoUpdate = false;
    this.meshes.set(tile, mesh);
    this.add(mesh);
  }
}

/** The sphere round the box a tile draws: its mesh lies inside (no pass over the vertices). */
function tileSphere(grid: TileGrid, tile: Tile): Sphere {
  const { min, max } = grid.drawBox(tile);
  const center = new Vector3((min[0] + max[0]) / 2, (min[1] + max[1]) / 2, (min[2] + max[2]) / 2);
  return new Sphere(center, Math.hypot(max[0] - min[0], max[1] - min[1], max[2] - min[2]) / 2);
}
