// The tool's tip on the tissue: a ring as wide as what the tool reaches (the suction tip,
// the gauze, the reach of a clip), lying on the surface under the pointer, drawn over the
// blood so it is never hidden.
import { DoubleSide, Mesh, MeshBasicMaterial, Quaternion, RingGeometry, Vector3 } from "three";

const Z = new Vector3(0, 0, 1);

export class ToolCursor extends Mesh<RingGeometry, MeshBasicMaterial> {
  constructor() {
    super(
      new RingGeometry(0.82, 1, 48),
      new MeshBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.85, depthTest: false, side: DoubleSide }),
    );
    this.name = "tool cursor";
    this.renderOrder = 10;
    this.visible = false;
  }

  /** Shows the ring at world point `at`, facing along world normal `normal`, `radius` meters wide. */
  show(at: Vector3, normal: Vector3, radius: number, color: number, active: boolean): void {
    this.position.copy(at).addScaledVector(normal, radius * 0.05);
    this.quaternion.copy(new Quaternion().setFromUnitVectors(Z, normal.clone().normalize()));
    this.scale.setScalar(radius);
    this.material.color.setHex(color);
    this.material.opacity = active ? 1 : 0.7;
    this.visible = true;
  }

  hide(): void {
    this.visible = false;
  }

  dispose(): void {
    this.geometry.dispose();
    this.material.dispose();
  }
}
