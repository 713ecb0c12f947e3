// What the tools leave on the tissue: a clip's two steel jaws across a wound, cautery's
// charred disc. In the model's frame (meters), beside the blood; cleared with the exercise.
import { BoxGeometry, CircleGeometry, Group, Mesh, MeshStandardMaterial, Quaternion, Vector3 } from "three";
import type { Vec3 } from "../core/types.js";

const Z = new Vector3(0, 0, 1);

export class ToolMarks extends Group {
  private readonly jaw = new BoxGeometry(1, 1, 1);
  private readonly disc = new CircleGeometry(1, 28);
  private readonly steel = new MeshStandardMaterial({ color: 0xc8ccd2, metalness: 0.9, roughness: 0.3 });
  private readonly char = new MeshStandardMaterial({
    color: 0x1c0f0a,
    roughness: 0.95,
    polygonOffset: true,
    polygonOffsetFactor: -4,
  });

  constructor() {
    super();
    this.name = "tool marks";
  }

  /** A clip at `at` (normal `normal`), `size` meters long; `key` names it for `remove`. */
  clip(key: string, at: Vec3, normal: Vec3, size: number): void {
    const clip = new Group();
    for (const side of [-1, 1]) {
      const jaw = new Mesh(this.jaw, this.steel);
      jaw.scale.set(size, size * 0.12, size * 0.12);
      jaw.position.set(0, side * size * 0.09, size * 0.08);
      clip.add(jaw);
    }
    this.place(key, clip, at, normal);
  }

  /** A burn mark of radius `radius` at `at`; `key` names it for `remove`. */
  burn(key: string, at: Vec3, normal: Vec3, radius: number): void {
    const mark = new Mesh(this.disc, this.char);
    mark.scale.setScalar(radius);
    mark.position.z = radius * 0.02;
    mark.renderOrder = 2;
    const holder = new Group();
    holder.add(mark);
    this.place(key, holder, at, normal);
  }

  /** Takes the marks named `key` away (their cut was removed). */
  removeMarks(key: string): void {
    for (const m of this.children.filter((c) => c.name === key)) m.removeFromParent();
  }

  /** Removes every mark. */
  removeAll(): void {
    this.clear();
  }

  dispose(): void {
    this.clear();
    this.jaw.dispose();
    this.disc.dispose();
    this.steel.dispose();
    this.char.dispose();
  }

  private place(key: string, object: Group, at: Vec3, normal: Vec3): void {
    object.name = key;
    object.position.set(...at);
    object.quaternion.copy(new Quaternion().setFromUnitVectors(Z, new Vector3(...normal).normalize()));
    this.add(object);
  }
}
