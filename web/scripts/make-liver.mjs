// Writes public/organ.glb, the demo's default organ: the OpenHELP CT liver (Kenngott et al.
// 2015, via sofa_env, MIT; see README "Credits"), cleaned up and in meters.
//
//   node web/scripts/make-liver.mjs [in.stl] [out.glb]
//
// Deterministic: the same bytes every run. Steps, with three's own loader, utilities and
// exporter:
//   1. read the binary STL (CT patient coordinates, mm: +x patient left, +y superior, +z anterior);
//   2. weld the STL's separate triangle corners into one mesh;
//   3. Taubin smoothing (λ|μ), which takes the CT's voxel staircase off without shrinking
//      the organ (plain Laplacian smoothing would);
//   4. lay it as a liver on the table of a supine patient: anterior up, superior away from
//      the camera, so its inferior edge faces the viewer; centre it and scale mm → m;
//   5. export one mesh (POSITION, NORMAL, indices) as .glb.
import { readFileSync, writeFileSync, mkdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";
import { BufferAttribute, BufferGeometry, Mesh, MeshStandardMaterial, Scene } from "three";
import { STLLoader } from "three/examples/jsm/loaders/STLLoader.js";
import { GLTFExporter } from "three/examples/jsm/exporters/GLTFExporter.js";
import { mergeVertices } from "three/examples/jsm/utils/BufferGeometryUtils.js";

const ROOT = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const IN = process.argv[2] ?? join(ROOT, "..", "shared", "corpus", "organs", "openhelp", "Liver.stl");
const OUT = process.argv[3] ?? join(ROOT, "public", "organ.glb");
/** Taubin's pair: a shrinking step λ, then an inflating step μ (|μ| > λ). */
const LAMBDA = 0.5;
const MU = -0.53;
const SMOOTHING_PASSES = 12;
const METERS_PER_MM = 0.001;

/** The STL as an indexed geometry: corners at the same position are one vertex. */
function readWelded(path) {
  const bytes = readFileSync(path);
  const stl = new STLLoader().parse(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength));
  stl.deleteAttribute("normal");
  for (const name of Object.keys(stl.attributes)) if (name !== "position") stl.deleteAttribute(name);
  return mergeVertices(stl, 1e-4);
}

/** Drops triangles with a repeated vertex (welding can make them). */
function dropDegenerate(geometry) {
  const index = geometry.index.array;
  const kept = [];
  for (let t = 0; t < index.length; t += 3) {
    const [a, b, c] = [index[t], index[t + 1], index[t + 2]];
    if (a !== b && b !== c && a !== c) kept.push(a, b, c);
  }
  geometry.setIndex(kept);
  return index.length / 3 - kept.length / 3;
}

/** Each vertex's neighbours (by the triangles' edges). */
function neighbours(geometry) {
  const count = geometry.attributes.position.count;
  const sets = Array.from({ length: count }, () => new Set());
  const index = geometry.index.array;
  for (let t = 0; t < index.length; t += 3) {
    for (let k = 0; k < 3; k++) {
      const a = index[t + k];
      const b = index[t + ((k + 1) % 3)];
      sets[a].add(b);
      sets[b].add(a);
    }
  }
  return sets.map((s) => [...s]);
}

/** One umbrella step: every vertex moves `factor` of the way to its neighbours' mean. */
function umbrella(p, around, factor) {
  const next = new Float64Array(p.length);
  for (let v = 0; v < around.length; v++) {
    const n = around[v];
    let x = 0, y = 0, z = 0; // prettier-ignore
    for (const u of n) {
      x += p[3 * u];
      y += p[3 * u + 1];
      z += p[3 * u + 2];
    }
    const k = n.length || 1;
    next[3 * v] = p[3 * v] + factor * (x / k - p[3 * v]);
    next[3 * v + 1] = p[3 * v + 1] + factor * (y / k - p[3 * v + 1]);
    next[3 * v + 2] = p[3 * v + 2] + factor * (z / k - p[3 * v + 2]);
  }
  return next;
}

function taubin(geometry) {
  const around = neighbours(geometry);
  let p = Float64Array.from(geometry.attributes.position.array);
  for (let pass = 0; pass < SMOOTHING_PASSES; pass++) p = umbrella(umbrella(p, around, LAMBDA), around, MU);
  return p;
}

/** CT (x left, y superior, z anterior; mm) → the table (anterior up, superior away, meters), centred. */
function layOnTable(p) {
  const out = new Float32Array(p.length);
  for (let i = 0; i < p.length; i += 3) {
    out[i] = p[i] * METERS_PER_MM;
    out[i + 1] = p[i + 2] * METERS_PER_MM;
    out[i + 2] = -p[i + 1] * METERS_PER_MM;
  }
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < out.length; i++) {
    min[i % 3] = Math.min(min[i % 3], out[i]);
    max[i % 3] = Math.max(max[i % 3], out[i]);
  }
  const centre = min.map((m, k) => (m + max[k]) / 2);
  for (let i = 0; i < out.length; i++) out[i] = Math.fround(out[i] - centre[i % 3]);
  return { positions: out, size: max.map((m, k) => m - min[k]) };
}

/** Node has no FileReader; GLTFExporter reads its Blobs with one. */
class BlobReader {
  readAsArrayBuffer(blob) {
    blob.arrayBuffer().then((result) => {
      this.result = result;
      this.onloadend?.();
    });
  }
  readAsDataURL(blob) {
    blob.arrayBuffer().then((result) => {
      this.result = `data:${blob.type};base64,${Buffer.from(result).toString("base64")}`;
      this.onloadend?.();
    });
  }
}
globalThis.FileReader ??= BlobReader;

async function main() {
  const welded = readWelded(IN);
  const dropped = dropDegenerate(welded);
  const { positions, size } = layOnTable(taubin(welded));
  const geometry = new BufferGeometry();
  geometry.setAttribute("position", new BufferAttribute(positions, 3));
  geometry.setIndex(new BufferAttribute(Uint32Array.from(welded.index.array), 1));
  geometry.computeVertexNormals();
  const mesh = new Mesh(geometry, new MeshStandardMaterial({ color: 0x6e2a22, roughness: 0.4 }));
  mesh.name = "liver";
  const scene = new Scene();
  scene.add(mesh);
  const glb = await new GLTFExporter().parseAsync(scene, { binary: true });
  mkdirSync(dirname(OUT), { recursive: true });
  writeFileSync(OUT, Buffer.from(glb));
  const triangles = geometry.index.count / 3;
  const cm = size.map((s) => (s * 100).toFixed(1)).join(" × ");
  console.log(`${OUT}: ${triangles} triangles (${dropped} degenerate dropped), ${cm} cm`);
}

await main();
