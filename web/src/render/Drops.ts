// Drops that drip off a mesh boundary: small spheres that fall under gravity, stretch
// along their fall and shrink away once they have fallen below the organ.
import { Group, Mesh, SphereGeometry, Vector3, type Material } from "three";
import type { Vec3 } from "../core/types.js";

/** Gravity, m/s². */
const G = 9.81;
/** More drops than this in the air at once are not drawn. */
const MAX_DROPS = 64;
const UP = new Vector3(0, 1, 0);

export interface DropsOptions {
  /** Radius of a drop, meters. */
  radius: number;
  /** Drops fade out after falling this far, meters. */
  fall: number;
}

interface Drop {
  mesh: Mesh;
  velocity: Vector3;
  fallen: number;
}

export class Drops extends Group {
  private readonly options: DropsOptions;
  private readonly bloodMaterial: Material;
  private readonly dropGeometry = new SphereGeometry(1, 14, 10);
  private readonly falling: Drop[] = [];

  constructor(material: Material, options: DropsOptions) {
    super();
    this.name = "drops";
    this.bloodMaterial = material;
    this.options = options;
  }

  /** Drops in the air. */
  get count(): number {
    return this.falling.length;
  }

  /** Lets `count` drops go at `at`. */
  spawn(at: Vec3, count: number): void {
    for (let i = 0; i < count && this.falling.length < MAX_DROPS; i++) {
      const mesh = new Mesh(this.dropGeometry, this.bloodMaterial);
      mesh.name = "drop";
      mesh.position.set(...at);
      mesh.scale.setScalar(this.options.radius);
      this.add(mesh);
      this.falling.push({ mesh, velocity: new Vector3(), fallen: 0 });
    }
  }

  /** Moves every drop `dt` seconds along unit `down`; removes those that have faded out. */
  update(dt: number, down: Vector3): void {
    const { radius: r, fall } = this.options;
    for (let i = this.falling.length - 1; i >= 0; i--) {
      const drop = this.falling[i];
      drop.velocity.addScaledVector(down, G * dt);
      const move = drop.velocity.length() * dt;
      drop.mesh.position.addScaledVector(drop.velocity, dt);
      drop.fallen += move;
      // Stretched along its fall, shrinking away once it has fallen `fall` (below the organ).
      const fade = Math.max(0, 1 - Math.max(0, drop.fallen - fall) / (0.5 * fall));
      const stretch = 1 + Math.min(1.2, drop.velocity.length() * 0.6);
      if (drop.velocity.lengthSq() > 0) drop.mesh.quaternion.setFromUnitVectors(UP, drop.velocity.clone().normalize());
      drop.mesh.scale.set(r * fade, r * fade * stretch, r * fade);
      if (fade <= 0) {
        drop.mesh.removeFromParent();
        this.falling.splice(i, 1);
      }
    }
  }

  removeAll(): void {
    for (const drop of this.falling) drop.mesh.removeFromParent();
    this.falling.length = 0;
  }

  dispose(): void {
    this.removeAll();
    this.dropGeometry.dispose();
  }
}
