// A host app that uses all three entry points: the element (registered by importing it),
// the three.js add-on on the host's own mesh (loaded with three's GLTFLoader, made
// non-indexed, placed under a turned and scaled group), and the core (memory).
import { initCore, wasmMemoryBytes } from "bloodstream";
import { BLEEDING_EVENTS, BleedingView } from "bloodstream/three";
import { sharedRenderer, type BloodstreamOrgan } from "bloodstream/element";
import {
  Box3,
  DirectionalLight,
  Group,
  HemisphereLight,
  Mesh,
  PerspectiveCamera,
  Raycaster,
  Scene,
  Timer,
  Vector2,
  Vector3,
  WebGLRenderer,
} from "three";
import { GLTFLoader } from "three/addons/loaders/GLTFLoader.js";

interface HostEvent {
  from: string;
  type: string;
  detail: unknown;
}

/** What the test reads. */
const host = {
  events: [] as HostEvent[],
  sceneReady: false,
  sceneError: null as string | null,
  view: null as BleedingView | null,
  memory: () => ({ wasm: wasmMemoryBytes(), shared: sharedRenderer.memory }),
  organ: (id: string) => document.getElementById(id) as BloodstreamOrgan,
  /** A client point on the add-on's mesh (its middle), for a click. */
  sceneTarget: null as { x: number; y: number } | null,
};
Object.assign(window, { host });

for (const organ of document.querySelectorAll("bloodstream-organ")) {
  for (const type of ["load", ...BLEEDING_EVENTS]) {
    organ.addEventListener(type, (e) => host.events.push({ from: organ.id, type, detail: (e as CustomEvent).detail }));
  }
}

async function addonScene(): Promise<void> {
  const canvas = document.getElementById("scene") as HTMLCanvasElement;
  const renderer = new WebGLRenderer({ canvas, antialias: true });
  renderer.setSize(canvas.clientWidth, canvas.clientHeight, false);
  const scene = new Scene();
  scene.add(new HemisphereLight(0xffffff, 0x442222, 1.2), new DirectionalLight(0xffffff, 1.5));
  const camera = new PerspectiveCamera(35, canvas.clientWidth / canvas.clientHeight, 0.01, 10);

  await initCore(); // the add-on needs the core loaded; the elements share this one instance
  const gltf = await new GLTFLoader().loadAsync("../../models/organ.glb");
  let mesh: Mesh | null = null;
  gltf.scene.traverse((o) => (mesh ??= (o as Mesh).isMesh ? (o as Mesh) : null));
  if (!mesh) throw new Error("no mesh in organ.glb");
  const organ: Mesh = mesh;
  organ.geometry = organ.geometry.toNonIndexed(); // anyone's mesh: indexed or not
  const turned = new Group();
  turned.rotation.set(0.3, 0.8, 0);
  turned.scale.setScalar(1.5);
  turned.add(gltf.scene);
  scene.add(turned);
  turned.updateMatrixWorld(true);

  const view = new BleedingView(organ);
  host.view = view;
  for (const type of BLEEDING_EVENTS)
    view.addEventListener(type, (e) => host.events.push({ from: "scene", type, detail: e.detail }));

  const box = new Box3().setFromObject(organ);
  const centre = box.getCenter(new Vector3());
  camera.position.copy(centre).add(new Vector3(0, 0.4, 0.45));
  camera.lookAt(centre);
  camera.updateMatrixWorld();

  // The test clicks where the organ's top shows (tissue facing up, so blood runs over it).
  const raycaster = new Raycaster();
  raycaster.set(new Vector3(centre.x, box.max.y + 1, centre.z), new Vector3(0, -1, 0));
  // Picked as a host would on a large mesh: through the view's surface BVH (the same hit as
  // `raycaster.intersectObject(organ)`, without testing every triangle).
  const top = view.pick(raycaster.ray)?.world ?? centre;
  canvas.addEventListener("click", (e) => {
    const rect = canvas.getBoundingClientRect();
    const ndc = new Vector2(
      ((e.clientX - rect.left) / rect.width) * 2 - 1,
      -((e.clientY - rect.top) / rect.height) * 2 + 1,
    );
    raycaster.setFromCamera(ndc, camera);
    const hit = view.pick(raycaster.ray);
    if (hit) view.cut(hit.world, { rate: 8 }); // a venous cut: a film wide enough to see from this far
  });
  const onScreen = top.clone().project(camera);
  const rect = canvas.getBoundingClientRect();
  host.sceneTarget = {
    x: rect.left + ((onScreen.x + 1) / 2) * rect.width,
    y: rect.top + ((1 - onScreen.y) / 2) * rect.height,
  };

  const timer = new Timer();
  renderer.setAnimationLoop((t) => {
    timer.update(t);
    view.update(timer.getDelta());
    renderer.render(scene, camera);
  });
  host.sceneReady = true;
}

addonScene().catch((e: unknown) => (host.sceneError = String(e)));
