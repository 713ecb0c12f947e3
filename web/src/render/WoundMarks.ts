// The wounds: a dark slit drawn just above the tissue where each cut is. `clear()` (Object3D's)
// removes them all.
import { CircleGeometry, Group, Mesh, Vector3 } from "three";
import type { Vec3 } from "../core/types.js";
import { createWoundMaterial } from "./materials.js";

export class WoundMarks extends Group {
  /** Groove ball radius r: a slit is 3.4·r long, 1.1·r wide. */
  private readonly ballRadius: number;
  private readonly woundGeometry = new CircleGeometry(1, 24);
  private readonly woundMaterial = createWoundMaterial();
  private readonly byWound = new Map<number, Mesh>();

  constructor(ballRadius: number) {
    super();
    this.name = "wounds";
    this.ballRadius = ballRadius;
  }

  /** Marks a cut at surface point `at` (normal `normal`), with unit `down` the gravity. */
  mark(at: Vec3, normal: Vec3, down: Vector3, wound?: number): void {
    const n = new Vector3(...normal).normalize();
    // A slit across the slope: along n × down, so the blood runs out of its lower lip.
    const along = new Vector3().crossVectors(n, down);
    if (along.lengthSq() < 1e-8) along.set(1, 0, 0).cross(n);
    along.normalize();
    const across = new Vector3().crossVectors(n, along);
    const r = this.ballRadius;
    const mark = new Mesh(this.woundGeometry, this.woundMaterial);
    mark.name = "wound";
    mark.matrixAutoUpdate = false;
    mark.matrix.makeBasis(along.multiplyScalar(1.7 * r), across.multiplyScalar(0.55 * r), n.clone().multiplyScalar(1));
    mark.matrix.setPosition(new Vector3(...at).addScaledVector(n, 0.05 * r));
    mark.renderOrder = 1;
    if (wound !== undefined) this.byWound.set(wound, mark);
    this.add(mark);
  }

  /** Takes the mark of a removed (undone) wound away. */
  unmark(wound: number): void {
    const mark = this.byWound.get(wound);
    if (!mark) return;
    this.remove(mark);
    this.byWound.delete(wound);
  }

  override clear(): this {
    this.byWound.clear();
    return super.clear();
  }

  dispose(): void {
    this.clear();
    this.woundGeometry.dispose();
    this.woundMaterial.dispose();
  }
}
