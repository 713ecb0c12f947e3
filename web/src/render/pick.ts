// Picking: where a world ray first meets a surface drawn in some object's frame, through
// the surface's BVH (WASM), so a million-triangle organ answers a pointer move at once.
import { Vector3, type Object3D, type Ray } from "three";
import type { Surface } from "../core/surface.js";

/** A surface point a ray picked: in the world and in the surface's frame, with the world normal there. */
export interface Picked {
  world: Vector3;
  local: Vector3;
  normal: Vector3;
}

/**
 * Where the world ray `ray` first meets `surface`, drawn in the frame of `frame` (the
 * object whose local space is the surface's): cast in that frame through the surface's BVH
 * (WASM), not against drawn triangles one by one. The normal is the smooth one.
 */
export function pickSurface(surface: Surface, frame: Object3D, ray: Ray): Picked | null {
  frame.updateWorldMatrix(true, false);
  const origin = frame.worldToLocal(ray.origin.clone());
  const along = frame.worldToLocal(ray.origin.clone().add(ray.direction)).sub(origin);
  const hit = surface.rayCast(origin.toArray(), along.toArray());
  if (!hit) return null;
  const local = new Vector3(...hit.position);
  const normal = new Vector3(...hit.normal).transformDirection(frame.matrixWorld);
  return { world: frame.localToWorld(local.clone()), local, normal };
}
