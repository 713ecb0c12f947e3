// A walkable Surface from anyone's three.js Mesh: any BufferGeometry (indexed or not,
// interleaved or quantized positions, a draw range), in the mesh's own frame so that blood
// laid on it moves and turns with the mesh. The mesh's world scale is baked in, so blood
// sizes are real sizes in the scene; `units` says what one scene unit is.
import type { BufferGeometry, Mesh } from "three";
import { bloodstreamError } from "../core/errors.js";
import { Surface, type SurfaceLimits } from "../core/surface.js";
import { wasmMemoryBytes } from "../core/wasm.js";

/** The mesh's world scale as one number: the cube root of its world matrix's volume scale (0 when flattened). */
export function worldScale(mesh: Mesh): number {
  mesh.updateWorldMatrix(true, false);
  return Math.cbrt(Math.abs(mesh.matrixWorld.determinant()));
}

/**
 * The mesh's triangles as a Surface in meters: mesh-local positions times the world scale,
 * in scene `units` (default "m"). Free it with `surface.free()`.
 */
export function surfaceFromMesh(mesh: Mesh, options: SurfaceLimits = {}): Surface {
  if (!mesh || (mesh as { isMesh?: boolean }).isMesh !== true) {
    throw bloodstreamError("argument", `surfaceFromMesh needs a THREE.Mesh, got ${describe(mesh)}`);
  }
  if (wasmMemoryBytes() === 0) throw bloodstreamError("argument", "the core is not loaded: await initCore() first");
  const scale = worldScale(mesh);
  if (!(scale > 0 && Number.isFinite(scale))) {
    throw bloodstreamError("invalid", `the mesh's world scale is ${scale}: it has no area to bleed on`);
  }
  const { positions, indices } = triangles(mesh.geometry, scale);
  return Surface.fromArrays(positions, indices, { ...options, units: options.units ?? "m" });
}

/** Positions (scaled) and triangle indices of the geometry's draw range. */
function triangles(geometry: BufferGeometry, scale: number): { positions: Float32Array; indices: Uint32Array } {
  const position = geometry.getAttribute("position");
  if (!position || position.itemSize < 3) {
    throw bloodstreamError("invalid", "the mesh's geometry has no 3D position attribute");
  }
  const positions = new Float32Array(position.count * 3);
  for (let i = 0; i < position.count; i++) {
    positions[3 * i] = position.getX(i) * scale;
    positions[3 * i + 1] = position.getY(i) * scale;
    positions[3 * i + 2] = position.getZ(i) * scale;
  }
  const index = geometry.getIndex();
  const total = index ? index.count : position.count;
  const start = Math.max(0, geometry.drawRange.start);
  const end = Math.min(total, start + geometry.drawRange.count);
  const count = Math.max(0, Math.floor((end - start) / 3) * 3);
  const indices = new Uint32Array(count);
  for (let k = 0; k < count; k++) indices[k] = index ? index.getX(start + k) : start + k;
  return { positions, indices };
}

function describe(value: unknown): string {
  if (value === null || typeof value !== "object") return String(value);
  return (value as { type?: string }).type ?? value.constructor?.name ?? "an object";
}
