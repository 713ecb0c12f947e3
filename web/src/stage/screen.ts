// Client (CSS px) points and the 3D view: what a click hits, and where a point shows.
import { Vector2, Vector3, type Box3, type Camera, type Object3D, type Ray, type Raycaster } from "three";

export interface ClientPoint {
  x: number;
  y: number;
}

export interface ClientBox {
  left: number;
  top: number;
  right: number;
  bottom: number;
}

/** The camera's ray (world) through a client point of `canvas`, or null while the canvas has no size. */
export function cameraRay(raycaster: Raycaster, camera: Camera, canvas: HTMLElement, client: ClientPoint): Ray | null {
  const rect = canvas.getBoundingClientRect();
  if (rect.width === 0 || rect.height === 0) return null;
  const ndc = new Vector2(
    ((client.x - rect.left) / rect.width) * 2 - 1,
    -((client.y - rect.top) / rect.height) * 2 + 1,
  );
  raycaster.setFromCamera(ndc, camera);
  return raycaster.ray;
}

/** Where a world point shows on `canvas`, client px. */
export function toClient(world: Vector3, camera: Camera, canvas: HTMLElement): ClientPoint {
  const rect = canvas.getBoundingClientRect();
  const ndc = world.clone().project(camera);
  return { x: rect.left + ((ndc.x + 1) / 2) * rect.width, y: rect.top + ((1 - ndc.y) / 2) * rect.height };
}

/** The client box that `box` (in the local space of `object`) covers on `canvas`. */
export function clientBox(box: Box3, object: Object3D, camera: Camera, canvas: HTMLElement): ClientBox {
  const out = { left: Infinity, top: Infinity, right: -Infinity, bottom: -Infinity };
  for (let i = 0; i < 8; i++) {
    const corner = new Vector3(
      i & 1 ? box.max.x : box.min.x,
      i & 2 ? box.max.y : box.min.y,
      i & 4 ? box.max.z : box.min.z,
    );
    const p = toClient(object.localToWorld(corner), camera, canvas);
    out.left = Math.min(out.left, p.x);
    out.right = Math.max(out.right, p.x);
    out.top = Math.min(out.top, p.y);
    out.bottom = Math.max(out.bottom, p.y);
  }
  return out;
}
