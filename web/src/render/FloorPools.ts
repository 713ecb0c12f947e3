// Blood gathered on the floor (the drape): drops that miss the organ land there (the core's
// "floor" events) and, on a fluid-resistant drape, gather into puddles instead of running
// off. Each landing joins the puddle it falls in (or starts one); a puddle is a flat lens of
// the volume it holds, its depth a puddle's on a surface blood barely wets (about 1.5 mm,
// set by gravity against surface tension), so its area grows with its volume. Drawn with
// the blood material: its vertex data says when it began (it ages) and how deep it is.
import { BufferAttribute, Group, Mesh, SphereGeometry, Vector3, type Material } from "three";

/** A puddle's depth, meters: blood's capillary length is about 2 mm. */
const PUDDLE_DEPTH = 0.0015;
/** A landing this close to a puddle's edge joins it, meters. */
const JOIN_REACH = 0.006;
/** More puddles than this are not started (old ones keep growing). */
const MAX_PUDDLES = 32;

interface Puddle {
  mesh: Mesh<SphereGeometry, Material>;
  /** mL. */
  volume: number;
  radius: number;
}

export class FloorPools extends Group {
  private readonly material: Material;
  private readonly puddles: Puddle[] = [];

  /** Puddles drawn with `material` (a blood material: it reads their vertex data). */
  constructor(material: Material) {
    super();
    this.name = "floor pools";
    this.material = material;
  }

  /** mL on the floor in all puddles. */
  get volume(): number {
    return this.puddles.reduce((v, p) => v + p.volume, 0);
  }

  get count(): number {
    return this.puddles.length;
  }

  /** A drop of `volume` mL landed at `at` (this group's frame, on its y = 0 plane) at bleeding time `time` s. */
  land(at: Vector3, volume: number, time: number): void {
    const near = this.puddles.find(
      (p) => Math.hypot(p.mesh.position.x - at.x, p.mesh.position.z - at.z) < p.radius + JOIN_REACH,
    );
    const puddle = near ?? this.start(at, time);
    if (!puddle) return;
    // The centre moves toward the new blood, weighted by volume.
    const v = Math.max(0, volume);
    const w = v / Math.max(1e-12, puddle.volume + v);
    puddle.mesh.position.x += (at.x - puddle.mesh.position.x) * w;
    puddle.mesh.position.z += (at.z - puddle.mesh.position.z) * w;
    puddle.volume += v;
    // A lens of depth d and radius R holds about (π/2)·R²·d: R from the volume (mL → m³).
    puddle.radius = Math.sqrt((2 * puddle.volume * 1e-6) / (Math.PI * PUDDLE_DEPTH));
    puddle.mesh.scale.set(puddle.radius, PUDDLE_DEPTH, puddle.radius);
  }

  /** Removes every puddle. */
  clearAll(): void {
    for (const p of this.puddles) {
      p.mesh.removeFromParent();
      p.mesh.geometry.dispose();
    }
    this.puddles.length = 0;
  }

  dispose(): void {
    this.clearAll();
  }

  private start(at: Vector3, time: number): Puddle | null {
    if (this.puddles.length >= MAX_PUDDLES) return null;
    const mesh = new Mesh(puddleGeometry(time), this.material);
    mesh.name = "floor pool";
    mesh.position.set(at.x, 0, at.z);
    mesh.scale.setScalar(1e-6);
    const puddle = { mesh, volume: 0, radius: 0 };
    this.puddles.push(puddle);
    this.add(mesh);
    return puddle;
  }
}

/** The upper half of a unit sphere (squashed into a lens by its scale), with the blood data of a puddle begun at `born`. */
function puddleGeometry(born: number): SphereGeometry {
  const geometry = new SphereGeometry(1, 32, 6, 0, Math.PI * 2, 0, Math.PI / 2);
  const count = geometry.getAttribute("position").count;
  const data = new Float32Array(count * 3);
  for (let i = 0; i < count; i++) data.set([born, PUDDLE_DEPTH * 1000, 1], 3 * i);
  geometry.setAttribute("color", new BufferAttribute(data, 3));
  return geometry;
}
