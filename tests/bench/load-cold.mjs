// One cold load in this (fresh) node process, printed as JSON: `ours` is initCore (compile and
// instantiate the module) + Surface.fromBytes (WASM, the built package in dist/), `three` is what a three.js user builds instead:
// GLTFLoader.parse + mergeVertices (normal and uv dropped) + three-mesh-bvh's MeshBVH.
//
//   node tests/bench/load-cold.mjs ours|three MODEL.glb
import { readFileSync } from "node:fs";
import { performance } from "node:perf_hooks";

const [which, path] = process.argv.slice(2);
const bytes = readFileSync(path);

async function ours() {
  const { initCore, Surface, wasmMemoryBytes } = await import("../../dist/core/node.js");
  const t0 = performance.now();
  await initCore();
  const t1 = performance.now();
  const surface = Surface.fromBytes(bytes);
  const t2 = performance.now();
  const { triangles } = surface.info();
  // Cold means the module too: compiling and instantiating it counts (initMs shows how much).
  // WASM memory never shrinks: its size after the load is the load's peak.
  return { triangles, initMs: t1 - t0, loadMs: t2 - t0, peakBytes: wasmMemoryBytes() };
}

async function three() {
  const { GLTFLoader } = await import("three/examples/jsm/loaders/GLTFLoader.js");
  const { mergeVertices } = await import("three/examples/jsm/utils/BufferGeometryUtils.js");
  const { MeshBVH } = await import("three-mesh-bvh");
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength);
  const before = process.memoryUsage();
  const t0 = performance.now();
  const gltf = await new GLTFLoader().parseAsync(buffer, "");
  let geometry;
  gltf.scene.traverse((o) => (geometry ??= o.isMesh ? o.geometry : undefined));
  geometry.deleteAttribute("normal");
  geometry.deleteAttribute("uv");
  const welded = mergeVertices(geometry);
  const bvh = new MeshBVH(welded);
  const t1 = performance.now();
  const after = process.memoryUsage();
  const triangles = welded.index.count / 3;
  const heap = after.heapUsed + after.arrayBuffers - before.heapUsed - before.arrayBuffers;
  return { triangles, loadMs: t1 - t0, retainedBytes: heap, bvhRoots: bvh.geometry ? 1 : 0 };
}

const result = which === "ours" ? await ours() : await three();
process.stdout.write(`${JSON.stringify(result)}\n`);
