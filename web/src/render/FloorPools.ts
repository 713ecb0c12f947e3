// Blood gathered on the floor (the drape): drops that miss the organ land there (the core's
// "floor" events, with their volumes). A landing joins the puddle it falls in (or starts
// one). Cotton soaks blood up: a puddle's standing blood wicks into the cloth with a time
// constant (WICK_SECONDS), so a steady drip keeps only a small pool of standing blood
// (about rate × WICK_SECONDS) over a dark soaked patch that grows with all the blood the
// puddle has given up (its area: that volume over the cotton's capacity, drapeSoak.ts).
// Standing + soaked is always the blood that landed. The standing blood is a low lens of
// uneven outline, its depth a puddle's on a surface blood barely wets (about 1.5 mm), drawn
// with the blood material (its vertex data says when it began, so it ages, and how deep).
import { BufferAttribute, Group, Mesh, SphereGeometry, Vector3, type Material } from "three";
import { outline, soakedRadius } from "./drapeSoak.js";

/** A puddle's depth, meters: blood's capillary length is about 2 mm. */
const PUDDLE_DEPTH = 0.0015;
/** Seconds for standing blood on cotton to soak in most of the way (1 − 1/e). */
export const WICK_SECONDS = 6;
/** mL of standing blood below which a puddle's last blood soaks in at once. */
const MIN_STANDING = 1e-3;
/** A landing this close to a puddle's edge joins it, meters. */
const JOIN_REACH = 0.006;
/** More puddles than this are not started (old ones keep growing). */
const MAX_PUDDLES = 32;

/** Where the soaked blood goes (the drape): a puddle centred on `at` (world) has given `volume` mL to the cloth. */
export type SoakInto = (at: Vector3, volume: number, seed: number) => void;

interface Puddle {
  mesh: Mesh<SphereGeometry, Material>;
  /** mL standing on the cloth. */
  standing: number;
  /** mL soaked into it. */
  soaked: number;
  /** Radius of the standing lens, meters. */
  radius: number;
  seed: number;
  /** The soaked patch needs repainting. */
  grown: boolean;
}

export class FloorPools extends Group {
  private readonly material: Material;
  private readonly soakInto: SoakInto;
  private readonly puddles: Puddle[] = [];
  private time: number | null = null;

  /** Puddles drawn with `material` (a blood material: it reads their vertex data), soaking into `soakInto`. */
  constructor(material: Material, soakInto: SoakInto = () => {}) {
    super();
    this.name = "floor pools";
    this.material = material;
    this.soakInto = soakInto;
  }

  /** mL on the floor in all puddles (standing and soaked in). */
  get volume(): number {
    return this.puddles.reduce((v, p) => v + p.standing + p.soaked, 0);
  }

  /** mL standing on the floor, not yet soaked in. */
  get standing(): number {
    return this.puddles.reduce((v, p) => v + p.standing, 0);
  }

  get count(): number {
    return this.puddles.length;
  }

  /** A drop of `volume` mL landed at `at` (this group's frame, on its y = 0 plane) at bleeding time `time` s. */
  land(at: Vector3, volume: number, time: number): void {
    const near = this.puddles.find(
      (p) =>
        Math.hypot(p.mesh.position.x - at.x, p.mesh.position.z - at.z) <
        Math.max(p.radius, soakedRadius(p.soaked + p.standing)) + JOIN_REACH,
    );
    const puddle = near ?? this.start(at, time);
    if (!puddle) return;
    // The centre moves toward the new blood, weighted by volume.
    const v = Math.max(0, volume);
    const w = v / Math.max(1e-12, puddle.standing + puddle.soaked + v);
    puddle.mesh.position.x += (at.x - puddle.mesh.position.x) * w;
    puddle.mesh.position.z += (at.z - puddle.mesh.position.z) * w;
    puddle.standing += v;
    this.shape(puddle);
  }

  /** Lets standing blood soak into the cloth up to bleeding time `time` s (the soaked patches grow); whether any changed. */
  update(time: number): boolean {
    const dt = this.time === null ? 0 : time - this.time;
    this.time = time;
    if (dt <= 0) return false;
    const share = 1 - Math.exp(-dt / WICK_SECONDS);
    let changed = false;
    for (const p of this.puddles) {
      // The last film of standing blood (under a microlitre) soaks in at once: the wicking ends.
      const wicked = p.standing < MIN_STANDING ? p.standing : p.standing * share;
      if (wicked <= 0) continue;
      p.standing -= wicked;
      p.soaked += wicked;
      p.grown = true;
      this.shape(p);
    }
    const world = new Vector3();
    for (const p of this.puddles) {
      if (!p.grown) continue;
      p.grown = false;
      changed = true;
      this.localToWorld(world.copy(p.mesh.position));
      this.soakInto(world, p.soaked + p.standing, p.seed);
    }
    return changed;
  }

  /** Removes every puddle. */
  clearAll(): void {
    for (const p of this.puddles) {
      p.mesh.removeFromParent();
      p.mesh.geometry.dispose();
    }
    this.puddles.length = 0;
    this.time = null;
  }

  dispose(): void {
    this.clearAll();
  }

  /** The standing lens for the puddle's standing volume. */
  private shape(puddle: Puddle): void {
    // A lens of depth d and radius R holds about (π/2)·R²·d: R from the volume (mL → m³).
    puddle.radius = Math.sqrt((2 * puddle.standing * 1e-6) / (Math.PI * PUDDLE_DEPTH));
    const r = Math.max(puddle.radius, 1e-6);
    puddle.mesh.scale.set(r, PUDDLE_DEPTH, r);
  }

  private start(at: Vector3, time: number): Puddle | null {
    if (this.puddles.length >= MAX_PUDDLES) return null;
    const seed = Math.floor(at.x * 1e5) ^ Math.floor(at.z * 3e5);
    const mesh = new Mesh(puddleGeometry(time, seed), this.material);
    mesh.name = "floor pool";
    mesh.position.set(at.x, 0, at.z);
    mesh.scale.setScalar(1e-6);
    const puddle = { mesh, standing: 0, soaked: 0, radius: 0, seed, grown: false };
    this.puddles.push(puddle);
    this.add(mesh);
    return puddle;
  }
}

/**
 * The upper half of a unit sphere (squashed into a lens by its scale) with an uneven
 * outline from `seed`, with the blood data of a puddle begun at `born`.
 */
function puddleGeometry(born: number, seed: number): SphereGeometry {
  const geometry = new SphereGeometry(1, 48, 6, 0, Math.PI * 2, 0, Math.PI / 2);
  const position = geometry.getAttribute("position");
  const edge = outline(seed, 0.02);
  for (let i = 0; i < position.count; i++) {
    const f = edge(Math.atan2(position.getZ(i), position.getX(i)));
    position.setXYZ(i, position.getX(i) * f, position.getY(i), position.getZ(i) * f);
  }
  geometry.computeVertexNormals();
  const count = position.count;
  const data = new Float32Array(count * 3);
  for (let i = 0; i < count; i++) data.set([born, PUDDLE_DEPTH * 1000, 1], 3 * i);
  geometry.setAttribute("color", new BufferAttribute(data, 3));
  return geometry;
}
