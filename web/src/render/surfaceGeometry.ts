import { Box3, BufferAttribute, BufferGeometry, Sphere, Vector3 } from "three";
import type { Vec3 } from "../core/types.js";
import type { MeshArrays } from "../core/surface.js";

/**
 * The drawn organ from the walked one: the welded positions, smooth normals and indices
 * the WASM core walks on (`surface.mesh()`), so a click lands exactly where blood starts.
 * With `bbox` (the surface's info.bbox) the bounds come from it instead of two passes over
 * the vertices: the same box (the positions are its float32 values), and the sphere round it.
 */
export function geometryFromMesh(mesh: MeshArrays, bbox?: { min: Vec3; max: Vec3 }): BufferGeometry {
  const geometry = new BufferGeometry();
  geometry.setAttribute("position", new BufferAttribute(mesh.positions, 3));
  geometry.setAttribute("normal", new BufferAttribute(mesh.normals, 3));
  geometry.setIndex(new BufferAttribute(mesh.indices, 1));
  if (bbox && mesh.positions.length > 0) {
    const f = Math.fround; // monotonic: the float32 box of the positions is the box's float32 values
    const box = new Box3(
      new Vector3(f(bbox.min[0]), f(bbox.min[1]), f(bbox.min[2])),
      new Vector3(f(bbox.max[0]), f(bbox.max[1]), f(bbox.max[2])),
    );
    geometry.boundingBox = box;
    geometry.boundingSphere = box.getBoundingSphere(new Sphere());
  } else {
    geometry.computeBoundingBox();
    geometry.computeBoundingSphere();
  }
  return geometry;
}
