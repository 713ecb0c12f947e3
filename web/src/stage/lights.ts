// The organ stage's look, one for the demo and the element alike: an operating light (a
// strong, slightly warm key from above the surgeon's shoulder), a soft fill from the other
// side, a dim bounce from the drape, and the room's reflections on the wet surfaces (three's
// RoomEnvironment through a PMREMGenerator, made at run time for each renderer: no files).
import {
  Color,
  DirectionalLight,
  HemisphereLight,
  NeutralToneMapping,
  PMREMGenerator,
  SRGBColorSpace,
  Vector3,
  WebGLRenderer,
  type PerspectiveCamera,
  type Scene,
  type Texture,
} from "three";
import type { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { RoomEnvironment } from "three/examples/jsm/environments/RoomEnvironment.js";

/** The page background behind the organ: the dim theatre beyond the light. */
export const BACKGROUND = 0x101315;
/** How strongly the room shows in wet surfaces. */
const ENVIRONMENT_INTENSITY = 0.35;

/** An antialiased, tone-mapped sRGB renderer (on `canvas` when given); throws when WebGL is not available. */
export function createRenderer(canvas?: HTMLCanvasElement | OffscreenCanvas): WebGLRenderer {
  const renderer = new WebGLRenderer({ antialias: true, canvas });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
  renderer.outputColorSpace = SRGBColorSpace;
  renderer.toneMapping = NeutralToneMapping;
  renderer.toneMappingExposure = 1.0;
  return renderer;
}

/** Sets the background and the operating light of `scene`. */
export function lightScene(scene: Scene): void {
  scene.background = new Color(BACKGROUND);
  const key = new DirectionalLight(0xfff3e6, 2.4);
  key.name = "operating light";
  key.position.set(-0.35, 1, 0.55);
  const fill = new DirectionalLight(0xe8eeff, 0.55);
  fill.name = "fill";
  fill.position.set(0.9, 0.35, 0.6);
  const bounce = new HemisphereLight(0xfff6ee, 0x24463f, 0.35);
  bounce.name = "bounce";
  scene.add(key, fill, bounce);
  scene.environmentIntensity = ENVIRONMENT_INTENSITY;
}

const environments = new WeakMap<WebGLRenderer, Texture>();

/** The room's reflections, made once per renderer (PMREM textures belong to one WebGL context). */
export function environmentFor(renderer: WebGLRenderer): Texture {
  let texture = environments.get(renderer);
  if (!texture) {
    const pmrem = new PMREMGenerator(renderer);
    const room = new RoomEnvironment();
    texture = pmrem.fromScene(room, 0.04).texture;
    room.dispose();
    pmrem.dispose();
    environments.set(renderer, texture);
  }
  return texture;
}

/** Frees the reflections made for `renderer` (before it is disposed). */
export function releaseEnvironment(renderer: WebGLRenderer): void {
  environments.get(renderer)?.dispose();
  environments.delete(renderer);
}

/** Gives `scene` the room reflections of `renderer`: call before drawing it there. */
export function addReflections(scene: Scene, renderer: WebGLRenderer): void {
  scene.environment = environmentFor(renderer);
}

/**
 * Looks where the blood goes: from in front and above (where a surgeon stands), at a
 * point a little in front of and below the organ's middle, so that the slopes a bleed
 * runs down, its pool and its drips onto the drape are all in view.
 */
export function frameCamera(camera: PerspectiveCamera, controls: OrbitControls | null, radius: number): void {
  const fov = (camera.fov * Math.PI) / 180;
  // Close enough that a capillary ooze's rivulet (about 2 mm) is several pixels wide.
  const distance = (radius / Math.sin(fov / 2)) * 0.72;
  const target = new Vector3(0, 0, 0.1 * radius);
  camera.near = distance / 100;
  camera.far = distance * 10;
  camera.position.set(0.18 * distance, 0.62 * distance, 0.78 * distance).add(target);
  camera.lookAt(target);
  camera.updateProjectionMatrix();
  if (!controls) return;
  controls.target.copy(target);
  controls.minDistance = radius * 0.3;
  controls.maxDistance = distance * 4;
  controls.update();
}
