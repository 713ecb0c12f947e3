// What the core's figures share: the bench sphere, the native bench's output, and the
// three.js stack a user would build instead (GLTFLoader + mergeVertices + MeshBVH).
import { spawnSync } from "node:child_process";
import { existsSync, readFileSync } from "node:fs";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import * as THREE from "three";
import { GLTFLoader } from "three/examples/jsm/loaders/GLTFLoader.js";
import { mergeVertices } from "three/examples/jsm/utils/BufferGeometryUtils.js";
import { MeshBVH } from "three-mesh-bvh";

export const BENCH_DIR = fileURLToPath(new URL("../output/bench", import.meta.url));
export const SPHERE_PATH = join(BENCH_DIR, "sphere-1m.glb");

function need(path: string): string {
  if (!existsSync(path)) throw new Error(`${path} is missing: run \`npm run bench\` (it writes it first)`);
  return path;
}

/** The native bench's figures (web/scripts/bench.mjs runs it before these). */
export interface NativeFigures {
  triangles: number;
  parseMs: number;
  buildMs: number;
  nativeMs: number;
  traces: number;
  crossings: number;
  nativeCrossingsPerSec: number;
}

const NATIVE_BENCH = fileURLToPath(new URL("../../wasm-core/target/release/examples/bench", import.meta.url));

/**
 * One more run of the native bench binary on the bench organ, in a fresh process, for a
 * figure to alternate with its WASM or three.js counterpart: `--load-only` (one cold load),
 * `--walk-only` (load once, time the walk of `traces` starts) or `--queries-only` (load once,
 * time the closest points and ray casts). Its JSON line.
 */
export function nativeRun<T>(mode: "--load-only" | "--walk-only" | "--queries-only", traces = 2000): T {
  const run = spawnSync(NATIVE_BENCH, [SPHERE_PATH, String(traces), mode], { encoding: "utf8" });
  if (run.status !== 0) throw new Error(`native bench ${mode} failed: ${run.stderr}`);
  return JSON.parse(run.stdout) as T;
}

export const native = (): NativeFigures => JSON.parse(readFileSync(need(join(BENCH_DIR, "native.json")), "utf8"));

/** A little-endian f64 file the native bench wrote. */
export function f64File(name: string): Float64Array {
  const bytes = readFileSync(need(join(BENCH_DIR, name)));
  return new Float64Array(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
}

export const sphereBytes = (): Buffer => readFileSync(need(SPHERE_PATH));

/** GLTFLoader.parse + mergeVertices (normal and uv dropped) + MeshBVH: a three.js user's surface. */
export async function threeStack(bytes: Buffer): Promise<{ geometry: THREE.BufferGeometry; bvh: MeshBVH }> {
  const buffer = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength) as ArrayBuffer;
  const gltf = await new GLTFLoader().parseAsync(buffer, "");
  let found: THREE.BufferGeometry | undefined;
  gltf.scene.traverse((o) => {
    if (o instanceof THREE.Mesh) found ??= o.geometry as THREE.BufferGeometry;
  });
  if (!found) throw new Error("the bench sphere has no mesh");
  found.deleteAttribute("normal");
  found.deleteAttribute("uv");
  const geometry = mergeVertices(found);
  return { geometry, bvh: new MeshBVH(geometry) };
}
