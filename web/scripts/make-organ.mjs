// Writes public/organ.glb: the demo's default organ, a liver-like body in meters.
//
//   node web/scripts/make-organ.mjs [out.glb]
//
// Plain node, no dependencies, deterministic (no randomness): the same bytes every run.
// The shape is an icosphere (subdivision 6: 81,920 triangles) mapped through a smooth
// function of the direction: a wedge (a thick right lobe thinning to the left), a domed
// top and a flatter underside, a fissure between the lobes, a few bulges and shallow
// oblique folds on the front so that a descending bleed bends. About 21 × 12 × 15 cm.
// The glTF is written by hand: POSITION, NORMAL, u32 indices, one node with a translation.
import { writeFileSync, mkdirSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const ROOT = join(dirname(fileURLToPath(import.meta.url)), "..", "..");
const OUT = process.argv[2] ?? join(ROOT, "public", "organ.glb");
const SUBDIVISIONS = 6;

/** Icosphere: unit vertices and CCW (outward) triangles. */
function icosphere(levels) {
  const t = (1 + Math.sqrt(5)) / 2;
  const verts = [
    [-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0],
    [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
    [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1],
  ].map(normalize); // prettier-ignore
  let faces = [
    [0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
    [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
    [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
    [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1],
  ]; // prettier-ignore
  for (let level = 0; level < levels; level++) {
    const cache = new Map();
    const mid = (a, b) => {
      const key = a < b ? a * 1e6 + b : b * 1e6 + a;
      let m = cache.get(key);
      if (m === undefined) {
        const p = verts[a], q = verts[b]; // prettier-ignore
        m = verts.push(normalize([p[0] + q[0], p[1] + q[1], p[2] + q[2]])) - 1;
        cache.set(key, m);
      }
      return m;
    };
    const next = [];
    for (const [a, b, c] of faces) {
      const ab = mid(a, b), bc = mid(b, c), ca = mid(c, a); // prettier-ignore
      next.push([a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]);
    }
    faces = next;
  }
  return { verts, faces };
}

function normalize(v) {
  const l = Math.hypot(v[0], v[1], v[2]);
  return [v[0] / l, v[1] / l, v[2] / l];
}

const gauss = (x, w) => Math.exp(-(x * x) / (w * w));
const smoothstep = (a, b, x) => {
  const t = Math.min(1, Math.max(0, (x - a) / (b - a)));
  return t * t * (3 - 2 * t);
};

/** Angular distance-ish between unit vectors (0 when equal, 2 when opposite). */
const away = (d, c) => 1 - (d[0] * c[0] + d[1] * c[1] + d[2] * c[2]) / Math.hypot(c[0], c[1], c[2]);

/** A smooth bump of height `h` (fraction of the radius) around direction `c`, angular width `w`. */
const bump = (d, c, h, w) => h * Math.exp(-away(d, c) / (w * w));

/** The organ: a unit direction to a point in meters (model space, +Y up, +Z toward the viewer). */
function organPoint(d) {
  const [dx, dy, dz] = d;
  // Radial modulation first (in direction space): lobes, a fissure, bumps and folds.
  let radial = 1;
  radial += bump(d, [-0.55, 0.35, 0.75], 0.08, 0.45); // right lobe, front
  radial += bump(d, [0.45, 0.2, 0.8], 0.05, 0.35); // left lobe, front
  radial += bump(d, [-0.2, -0.7, -0.6], 0.08, 0.4); // caudate lobe, under and behind
  // Smaller swellings on the front and top: a bleed meets them and bends around them.
  radial += bump(d, [-0.12, 0.05, 1], 0.05, 0.16);
  radial += bump(d, [0.2, 0.32, 0.92], 0.045, 0.15);
  radial += bump(d, [-0.35, -0.1, 0.93], 0.04, 0.14);
  radial += bump(d, [0.05, 0.62, 0.78], 0.035, 0.14);
  radial -= 0.07 * gauss(dx - 0.18, 0.07) * smoothstep(-0.5, 0.2, dy); // fissure between the lobes
  // Shallow oblique folds on the front and top (valleys running diagonally).
  const front = smoothstep(-0.1, 0.5, dz);
  radial += 0.03 * front * Math.sin(11 * (0.75 * dx + 0.66 * dy) + 0.7);
  radial += 0.016 * front * Math.sin(19 * (-0.55 * dx + 0.83 * dy) + 1.9);
  radial += 0.012 * Math.sin(9 * dz + 5 * dx) * smoothstep(0.2, 0.8, dy);

  // Then the body: a wedge that thins toward +x, a domed top sloping to a thinner front
  // border, and a flatter underside.
  const u = (dx + 1) / 2; // 0 at the right lobe (viewer's left), 1 at the left lobe tip
  const thickness = 1 - 0.5 * Math.pow(u, 1.6);
  // The liver's wedge: thick at the back, thinning to a sharp front (inferior) border,
  // so the top slopes down toward the viewer and bleeds bend on it.
  const wedge = 1 - 0.55 * smoothstep(-0.5, 1, dz);
  const vertical = dy * (0.8 + 0.2 * Math.tanh(3 * dy)) * thickness * wedge;
  const x = 0.105 * dx * radial;
  let y = 0.09 * vertical * radial;
  const z = 0.08 * dz * radial * (1 - 0.3 * Math.pow(u, 2));
  // The top falls toward the front; the lobes droop a little at both ends; the underside is slightly concave.
  y -= 0.012 * dz * smoothstep(-0.2, 0.6, dy);
  y -= 0.018 * dx * dx;
  y += 0.01 * gauss(dx + 0.1, 0.45) * smoothstep(0, -0.6, dy);
  return [x, y, z];
}

function build() {
  const { verts, faces } = icosphere(SUBDIVISIONS);
  const n = verts.length;
  const positions = new Float32Array(n * 3);
  verts.forEach((d, i) => positions.set(organPoint(d), i * 3));
  const indices = new Uint32Array(faces.length * 3);
  faces.forEach((f, i) => indices.set(f, i * 3));

  // Area-weighted smooth normals; the signed volume checks the winding is outward.
  const normals = new Float64Array(n * 3);
  let volume = 0;
  for (let i = 0; i < indices.length; i += 3) {
    const a = indices[i] * 3, b = indices[i + 1] * 3, c = indices[i + 2] * 3; // prettier-ignore
    const ux = positions[b] - positions[a], uy = positions[b + 1] - positions[a + 1], uz = positions[b + 2] - positions[a + 2]; // prettier-ignore
    const vx = positions[c] - positions[a], vy = positions[c + 1] - positions[a + 1], vz = positions[c + 2] - positions[a + 2]; // prettier-ignore
    const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx; // prettier-ignore
    for (const v of [a, b, c]) {
      normals[v] += nx;
      normals[v + 1] += ny;
      normals[v + 2] += nz;
    }
    volume += (positions[a] * nx + positions[a + 1] * ny + positions[a + 2] * nz) / 6;
  }
  if (!(volume > 0)) throw new Error(`organ winding is inward (volume ${volume})`);
  const normals32 = new Float32Array(n * 3);
  for (let v = 0; v < n * 3; v += 3) {
    const l = Math.hypot(normals[v], normals[v + 1], normals[v + 2]) || 1;
    normals32[v] = normals[v] / l;
    normals32[v + 1] = normals[v + 1] / l;
    normals32[v + 2] = normals[v + 2] / l;
  }
  return { positions, normals: normals32, indices, volume };
}

function bounds(positions) {
  const min = [Infinity, Infinity, Infinity];
  const max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < positions.length; i += 3) {
    for (let k = 0; k < 3; k++) {
      min[k] = Math.min(min[k], positions[i + k]);
      max[k] = Math.max(max[k], positions[i + k]);
    }
  }
  return { min, max };
}

/** A binary glTF 2.0 file: one mesh, one node (lifted 12 cm, as if on a table). */
function glb({ positions, normals, indices }) {
  const views = [positions, normals, indices].map((a) => new Uint8Array(a.buffer, a.byteOffset, a.byteLength));
  const offsets = [];
  let length = 0;
  for (const v of views) {
    offsets.push(length);
    length += Math.ceil(v.byteLength / 4) * 4;
  }
  const bin = new Uint8Array(length);
  views.forEach((v, i) => bin.set(v, offsets[i]));
  const { min, max } = bounds(positions);
  const round = (a) => a.map((x) => Math.fround(x));
  const json = {
    asset: { version: "2.0", generator: "bloodstream web/scripts/make-organ.mjs" },
    scene: 0,
    scenes: [{ name: "organ", nodes: [0] }],
    nodes: [{ name: "liver", mesh: 0, translation: [0, 0.12, 0] }],
    meshes: [{ name: "liver", primitives: [{ attributes: { POSITION: 0, NORMAL: 1 }, indices: 2, material: 0 }] }],
    materials: [
      {
        name: "tissue",
        pbrMetallicRoughness: { baseColorFactor: [0.78, 0.36, 0.34, 1], metallicFactor: 0, roughnessFactor: 0.45 },
      },
    ],
    buffers: [{ byteLength: bin.byteLength }],
    bufferViews: [
      { buffer: 0, byteOffset: offsets[0], byteLength: positions.byteLength, target: 34962 },
      { buffer: 0, byteOffset: offsets[1], byteLength: normals.byteLength, target: 34962 },
      { buffer: 0, byteOffset: offsets[2], byteLength: indices.byteLength, target: 34963 },
    ],
    accessors: [
      {
        bufferView: 0,
        componentType: 5126,
        count: positions.length / 3,
        type: "VEC3",
        min: round(min),
        max: round(max),
      },
      { bufferView: 1, componentType: 5126, count: normals.length / 3, type: "VEC3" },
      { bufferView: 2, componentType: 5125, count: indices.length, type: "SCALAR" },
    ],
  };
  let jsonBytes = new TextEncoder().encode(JSON.stringify(json));
  const jsonPadded = new Uint8Array(Math.ceil(jsonBytes.byteLength / 4) * 4).fill(0x20);
  jsonPadded.set(jsonBytes);
  jsonBytes = jsonPadded;

  const total = 12 + 8 + jsonBytes.byteLength + 8 + bin.byteLength;
  const out = new Uint8Array(total);
  const view = new DataView(out.buffer);
  view.setUint32(0, 0x46546c67, true); // "glTF"
  view.setUint32(4, 2, true);
  view.setUint32(8, total, true);
  view.setUint32(12, jsonBytes.byteLength, true);
  view.setUint32(16, 0x4e4f534a, true); // "JSON"
  out.set(jsonBytes, 20);
  const binAt = 20 + jsonBytes.byteLength;
  view.setUint32(binAt, bin.byteLength, true);
  view.setUint32(binAt + 4, 0x004e4942, true); // "BIN\0"
  out.set(bin, binAt + 8);
  return out;
}

const organ = build();
const bytes = glb(organ);
mkdirSync(dirname(OUT), { recursive: true });
writeFileSync(OUT, bytes);
const { min, max } = bounds(organ.positions);
const size = max.map((m, k) => (m - min[k]).toFixed(3)).join(" × ");
console.log(
  `${OUT}: ${organ.indices.length / 3} triangles, ${organ.positions.length / 3} vertices, ${size} m, ` +
    `${(organ.volume * 1e6).toFixed(0)} cm³, ${(bytes.byteLength / 1e6).toFixed(2)} MB`,
);
