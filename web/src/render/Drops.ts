// Drops in flight, as the core reports them (Bleeding.fallingDrops(): position,
// velocity, volume): drops of their volume, stretched along their speed (a falling drop
// is seen smeared along its path over a frame's exposure, and air drag draws it out),
// drawn with the blood material as fresh liquid (the `color` data: always fresh, the
// front droplet's gloss).
import { BufferAttribute, Group, Mesh, SphereGeometry, Vector3, type Material } from "three";
import { ALWAYS_FRESH } from "./materials.js";
import type { FallingDrop } from "../core/stream.js";

/** More drops than this in the air at once are not drawn. */
const MAX_DROPS = 64;
const UP = new Vector3(0, 1, 0);
/** Stretch per m/s of speed, and the most (a streak, not a thread). */
const STRETCH_PER_SPEED = 1.4;
const MAX_STRETCH = 3.5;

export class Drops extends Group {
  private readonly bloodMaterial: Material;
  private readonly dropGeometry = freshDropGeometry();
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
      // A sphere of its volume (mL → m³), stretched along its fall, keeping its volume.
      const r = Math.cbrt((3 * drop.volume * 1e-6) / (4 * Math.PI));
      const speed = Math.hypot(...drop.velocity);
      const stretch = Math.min(MAX_STRETCH, 1 + STRETCH_PER_SPEED * speed);
      const across = r / Math.sqrt(stretch);
      mesh.position.set(...drop.position);
      if (speed > 0) mesh.quaternion.setFromUnitVectors(UP, this.direction.set(...drop.velocity).normalize());
      mesh.scale.set(across, r * stretch, across);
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

/** A unit sphere carrying the blood data of a fresh drop (born: always fresh; depth: thick; b = 0: droplet). */
function freshDropGeometry(): SphereGeometry {
  const geometry = new SphereGeometry(1, 16, 12);
  const count = geometry.getAttribute("position").count;
  const data = new Float32Array(count * 3);
  for (let i = 0; i < count; i++) data.set([ALWAYS_FRESH, 3, 0], 3 * i);
  geometry.setAttribute("color", new BufferAttribute(data, 3));
  return geometry;
}
