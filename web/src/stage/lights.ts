// The organ stage's looks: a renderer, lights for wet tissue and a camera framed on the
// model. Two looks: "studio" (the demo: tone mapping, room reflections, key, fill and rim
// lights) and "simple" (the element: a hemisphere and a key light, cheap enough for many
// on one page).
import {
  Color,
  DirectionalLight,
  HemisphereLight,
  NeutralToneMapping,
  PMREMGenerator,
  SRGBColorSpace,
  WebGLRenderer,
  type PerspectiveCamera,
  type Scene,
} from "three";
import type { OrbitControls } from "three/examples/jsm/controls/OrbitControls.js";
import { RoomEnvironment } from "three/examples/jsm/environments/RoomEnvironment.js";

export type Look = "studio" | "simple";

/** The page background behind the organ. */
export const BACKGROUND = 0x16191d;

/** An antialiased sRGB renderer (on `canvas` when given); throws when WebGL is not available. */
export function createRenderer(look: Look, canvas?: HTMLCanvasElement | OffscreenCanvas): WebGLRenderer {
  const renderer = new WebGLRenderer({ antialias: true, canvas });
  renderer.setPixelRatio(Math.min(window.devicePixelRatio, 2));
  renderer.outputColorSpace = SRGBColorSpace;
  if (look === "studio") {
    renderer.toneMapping = NeutralToneMapping;
    renderer.toneMappingExposure = 1.0;
  }
  return renderer;
}

/** Sets the background and the lights of `scene` for the look. */
export function lightScene(scene: Scene, look: Look): void {
  scene.background = new Color(BACKGROUND);
  const key = new DirectionalLight(0xffffff, 2.0);
  key.position.set(-0.5, 1, 0.8);
  if (look === "simple") {
    scene.add(new HemisphereLight(0xfff4ee, 0x3a1c18, 0.8), key);
    return;
  }
  const fill = new DirectionalLight(0xffe2d6, 0.7);
  fill.position.set(0.9, 0.2, 0.5);
  const rim = new DirectionalLight(0xffd0c0, 1.0);
  rim.position.set(0.2, 0.6, -1);
  scene.add(new HemisphereLight(0xfff4ee, 0x3a1c18, 0.6), key, fill, rim);
}

/** The studio look's soft room reflections on the wet surfaces. */
export function addReflections(scene: Scene, renderer: WebGLRenderer): void {
  const pmrem = new PMREMGenerator(renderer);
  scene.environment = pmrem.fromScene(new RoomEnvironment(), 0.04).texture;
  scene.environmentIntensity = 0.45;
  pmrem.dispose();
}

/** Looks at the origin from above and in front, far enough to see a model of this bounding radius whole. */
export function frameCamera(camera: PerspectiveCamera, controls: OrbitControls | null, radius: number): void {
  const fov = (camera.fov * Math.PI) / 180;
  const distance = (radius / Math.sin(fov / 2)) * 0.9;
  camera.near = distance / 100;
  camera.far = distance * 10;
  camera.position.set(0, distance * 0.42, distance * 0.91);
  camera.updateProjectionMatrix();
  if (!controls) return;
  controls.target.set(0, 0, 0);
  controls.minDistance = radius * 0.3;
  controls.maxDistance = distance * 4;
  controls.update();
}
