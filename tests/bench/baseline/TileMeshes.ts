// Baseline for the frame bench (issue 9): the tile strategy as it was before the sparse
// rewrite, kept verbatim (imports adjusted) so the bench can run both side by side.
// The tiles of a TileGrid on screen. A tile being drawn is a three.js MarchingCubes block
// polygonized from the grid's field; once the grid says it is frozen, its triangles are
// copied into a plain static mesh and the block goes back to a small pool for reuse, so
// a long groove costs nothing per frame. A later cut reaching a frozen tile opens it again.
import { BufferAttribute, BufferGeometry, Group, Mesh, type Material, type Object3D } from "three";
import { MarchingCubes } from "three/examples/jsm/objects/MarchingCubes.js";
import { ISOLATION } from "./field.js";
import type { Tile, TileGrid } from "./TileGrid.js";

/** What draws one tile: its live block while it changes, or its static mesh once frozen. */
interface TileRender {
  cubes: MarchingCubes | null;
  frozen: Mesh | null;
}

export class TileMeshes extends Group {
  /** Triangles one block holds: enough for a tile crossed by a few grooves and a pool sheet (top and bottom). */
  readonly maxPolyCount: number;
  private readonly grid: TileGrid;
  private readonly bloodMaterial: Material;
  private readonly renders = new Map<string, TileRender>();
  private readonly freeCubes: MarchingCubes[] = [];
  private overflowWarned = false;

  constructor(grid: TileGrid, material: Material) {
    super();
    this.name = "tiles";
    this.grid = grid;
    this.bloodMaterial = material;
    this.maxPolyCount = 12 * grid.size * grid.size;
  }

  /** Polygonizes `tile` from the grid's field; freezes it if the grid says it is done. */
  draw(tile: Tile): void {
    const render = this.renderOf(tile);
    if (render.frozen) this.unfreeze(render);
    if (!render.cubes) {
      render.cubes = this.acquireCubes();
      this.place(render.cubes, tile);
      this.add(render.cubes);
    }
    const cubes = render.cubes;
    this.grid.fillField(tile, cubes.field);
    cubes.normal_cache.fill(0);
    cubes.update();
    this.warnOnOverflow(cubes, tile);
    if (this.grid.markPolygonized(tile)) this.freeze(render, cubes);
  }

  /** Removes every tile (the blocks are kept for reuse). */
  removeAll(): void {
    for (const render of this.renders.values()) this.release(render);
    this.renders.clear();
  }

  dispose(): void {
    this.removeAll();
    for (const cubes of this.freeCubes) cubes.geometry.dispose();
    this.freeCubes.length = 0;
  }

  private renderOf(tile: Tile): TileRender {
    let render = this.renders.get(tile.key);
    if (!render) {
      render = { cubes: null, frozen: null };
      this.renders.set(tile.key, render);
    }
    return render;
  }

  private acquireCubes(): MarchingCubes {
    const cubes =
      this.freeCubes.pop() ?? new MarchingCubes(this.grid.size, this.bloodMaterial, false, false, this.maxPolyCount);
    cubes.isolation = ISOLATION;
    cubes.name = "tile";
    // The block spans local [-1, 1]³; the default bounding sphere (radius 1) would cull its corners.
    cubes.geometry.boundingSphere!.radius = Math.sqrt(3);
    return cubes;
  }

  /** Local sample i of the block lies at global cell first + i: centre and half-size in cells. */
  private place(object: Object3D, tile: Tile): void {
    const c = this.grid.cellSize;
    const half = this.grid.size / 2;
    object.position.set((tile.first[0] + half) * c, (tile.first[1] + half) * c, (tile.first[2] + half) * c);
    object.scale.setScalar(half * c);
  }

  private warnOnOverflow(cubes: MarchingCubes, tile: Tile): void {
    if (cubes.count / 3 <= this.maxPolyCount || this.overflowWarned) return;
    this.overflowWarned = true;
    console.warn(`BleedingView: tile ${tile.key} needs more than ${this.maxPolyCount} triangles; some are dropped`);
  }

  /** Keeps the block's triangles in a plain static mesh and gives the block back. */
  private freeze(render: TileRender, cubes: MarchingCubes): void {
    render.frozen = this.staticCopy(cubes);
    if (render.frozen) this.add(render.frozen);
    cubes.removeFromParent();
    this.freeCubes.push(cubes);
    render.cubes = null;
  }

  private unfreeze(render: TileRender): void {
    render.frozen!.geometry.dispose();
    render.frozen!.removeFromParent();
    render.frozen = null;
  }

  private staticCopy(cubes: MarchingCubes): Mesh | null {
    const vertices = Math.min(cubes.count, this.maxPolyCount * 3);
    if (vertices === 0) return null;
    const geometry = new BufferGeometry();
    geometry.setAttribute("position", new BufferAttribute(cubes.positionArray.slice(0, vertices * 3), 3));
    geometry.setAttribute("normal", new BufferAttribute(cubes.normalArray.slice(0, vertices * 3), 3));
    geometry.computeBoundingSphere();
    const mesh = new Mesh(geometry, this.bloodMaterial);
    mesh.name = "frozen tile";
    mesh.position.copy(cubes.position);
    mesh.scale.copy(cubes.scale);
    mesh.matrixAutoUpdate = false;
    mesh.updateMatrix();
    return mesh;
  }

  private release(render: TileRender): void {
    if (render.frozen) this.unfreeze(render);
    if (render.cubes) {
      render.cubes.removeFromParent();
      this.freeCubes.push(render.cubes);
    }
  }
}
