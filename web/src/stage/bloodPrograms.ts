// The blood's shader programs, compiled before the first cut needs them: otherwise the first
// frame with blood waits while the driver compiles them (a long frame on a GPU, seconds under
// software WebGL). A program is shared by every material of its kind, so one living material
// of each kind keeps it compiled (disposing the last material of a kind would release it).
import { BufferAttribute, BufferGeometry, Group, Mesh, type Camera, type Scene, type WebGLRenderer } from "three";
import { createBloodMaterial, createWoundMaterial } from "../render/materials.js";

export class BloodPrograms {
  private readonly materials = [createBloodMaterial(), createWoundMaterial()];
  private readonly warmed = new WeakSet<WebGLRenderer>();

  /** Compiles them on `renderer` for `scene`'s lights and environment (once a renderer; it does not wait for them). */
  warm(renderer: WebGLRenderer, scene: Scene, camera: Camera): void {
    if (this.warmed.has(renderer)) return;
    this.warmed.add(renderer);
    // One triangle with the attributes the groove has (a program depends on them too).
    const geometry = new BufferGeometry();
    geometry.setAttribute("position", new BufferAttribute(new Float32Array([0, 0, 0, 1e-3, 0, 0, 0, 1e-3, 0]), 3));
    geometry.setAttribute("normal", new BufferAttribute(new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1]), 3));
    geometry.setAttribute("color", new BufferAttribute(new Float32Array(9), 3));
    const probe = new Group();
    for (const material of this.materials) probe.add(new Mesh(geometry, material));
    renderer
      .compileAsync(probe, camera, scene)
      .catch(() => undefined) // a lost context: the first frame with blood compiles them as before
      .finally(() => geometry.dispose());
  }

  dispose(): void {
    for (const material of this.materials) material.dispose();
  }
}
