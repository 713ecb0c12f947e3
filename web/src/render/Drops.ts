// Drops in flight, as the core reports them (Bleeding.fallingDrops(): position,
// velocity, volume): spheres of their volume, stretched along their speed.
import { Group, Mesh, SphereGeometry, Vector3, type Material } from "three";
import type { FallingDrop } from "../core/stream.js";

/** More drops than this in the air at once are not drawn. */
const MAX_DROPS = 64;
const UP = new Vector3(0, 1, 0);

export class Drops extends Group {
  private readonly bloodMaterial: Material;
  private readonly dropGeometry = new SphereGeometry(1, 14, 10);
  private readonly meshes: Mesh[] = [];
  private readonly direction = new Vector3();

  constructor(material: Material) {
    super();
    this.name = "drops";
    this.bloodMaterial = material;
  }

  /** Drops drawn now. */
  get count(): number {
    return this.meshes.filter((m) => m.visible).length;
  }

  /** Draws these drops (and hides the rest). */
  show(drops: readonly FallingDrop[]): void {
    const shown = Math.min(drops.length, MAX_DROPS);
    while (this.meshes.length < shown) {
      const mesh = new Mesh(this.dropGeometry, this.bloodMaterial);
      mesh.name = "drop";
      this.meshes.push(mesh);
      this.add(mesh);
    }
    this.meshes.forEach((mesh, i) => {
      const drop = drops[i];
      mesh.visible = i < shown && drop !== undefined;
      if (!mesh.visible || !drop) return;
      // A sphere of its volume (mL → m³), stretched along its fall.
      const r = Math.cbrt((3 * drop.volume * 1e-6) / (4 * Math.PI));
      const speed = Math.hypot(...drop.velocity);
      const stretch = 1 + Math.min(1.2, speed * 0.6);
      mesh.position.set(...drop.position);
      if (speed > 0) mesh.quaternion.setFromUnitVectors(UP, this.direction.set(...drop.velocity).normalize());
      mesh.scale.set(r, r * stretch, r);
    });
  }

  removeAll(): void {
    for (const mesh of this.meshes) mesh.removeFromParent();
    this.meshes.length = 0;
  }

  dispose(): void {
    this.removeAll();
    this.dropGeometry.dispose();
  }
}
