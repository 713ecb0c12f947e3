import { BufferAttribute, BufferGeometry } from "three";
import type { MeshArrays } from "../core/surface.js";

/**
 * The drawn organ from the walked one: the welded positions, smooth normals and indices
 * the WASM core walks on (`surface.mesh()`), so a click lands exactly where blood starts.
 */
export function geometryFromMesh(mesh: MeshArrays): BufferGeometry {
  const geometry = new BufferGeometry();
  geometry.setAttribute("position", new BufferAttribute(mesh.positions, 3));
  geometry.setAttribute("normal", new BufferAttribute(mesh.normals, 3));
  geometry.setIndex(new BufferAttribute(mesh.indices, 1));
  geometry.computeBoundingBox();
  geometry.computeBoundingSphere();
  return geometry;
}
