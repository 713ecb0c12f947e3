// The bench's large organ: an indexed lat-long sphere (three.js SphereGeometry's layout,
// 708 × 709 segments = 1,002,528 triangles) with a UV seam and pole rows of duplicate
// vertices, POSITION + NORMAL + TEXCOORD_0 and u32 indices, as a GLB. Generated, never
// committed: deterministic, so every run loads the same bytes.
//
//   node web/scripts/bench-sphere.mjs [out.glb]
import { mkdirSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

export const SPHERE_SEGMENTS = { width: 708, height: 709 };
/** Meters: an organ-sized ball. */
const RADIUS = 0.1;

/** Vertices and triangles laid out as three.js SphereGeometry lays them out. */
export function sphereArrays({ width, height } = SPHERE_SEGMENTS, radius = RADIUS) {
  const rows = height + 1;
  const columns = width + 1;
  const positions = new Float32Array(rows * columns * 3);
  const normals = new Float32Array(rows * columns * 3);
  const uvs = new Float32Array(rows * columns * 2);
  for (let iy = 0; iy < rows; iy++) {
    const v = iy / height;
    for (let ix = 0; ix < columns; ix++) {
      const u = ix / width;
      const i = iy * columns + ix;
      const nx = -Math.cos(u * 2 * Math.PI) * Math.sin(v * Math.PI);
      const ny = Math.cos(v * Math.PI);
      const nz = Math.sin(u * 2 * Math.PI) * Math.sin(v * Math.PI);
      positions.set([radius * nx, radius * ny, radius * nz], i * 3);
      normals.set([nx, ny, nz], i * 3);
      uvs.set([u, 1 - v], i * 2);
    }
  }
  const indices = new Uint32Array(2 * width * (height - 1) * 3);
  let k = 0;
  for (let iy = 0; iy < height; iy++) {
    for (let ix = 0; ix < width; ix++) {
      const a = iy * columns + ix + 1;
      const b = iy * columns + ix;
      const c = (iy + 1) * columns + ix;
      const d = (iy + 1) * columns + ix + 1;
      if (iy !== 0) indices.set([a, b, d], (k += 3) - 3);
      if (iy !== height - 1) indices.set([b, c, d], (k += 3) - 3);
    }
  }
  return { positions, normals, uvs, indices };
}

/** The arrays as a GLB (one mesh, one node). */
export function sphereGlb(segments = SPHERE_SEGMENTS) {
  const { positions, normals, uvs, indices } = sphereArrays(segments);
  const parts = [positions, normals, uvs, indices].map((a) => Buffer.from(a.buffer, a.byteOffset, a.byteLength));
  const views = [];
  let offset = 0;
  for (const part of parts) {
    views.push({ buffer: 0, byteOffset: offset, byteLength: part.length });
    offset += part.length;
  }
  const count = positions.length / 3;
  const json = {
    asset: { version: "2.0", generator: "bloodstream bench-sphere" },
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0, NORMAL: 1, TEXCOORD_0: 2 }, indices: 3, mode: 4 }] }],
    buffers: [{ byteLength: offset }],
    bufferViews: views,
    accessors: [
      { bufferView: 0, componentType: 5126, count, type: "VEC3", min: [-0.1, -0.1, -0.1], max: [0.1, 0.1, 0.1] },
      { bufferView: 1, componentType: 5126, count, type: "VEC3" },
      { bufferView: 2, componentType: 5126, count, type: "VEC2" },
      { bufferView: 3, componentType: 5125, count: indices.length, type: "SCALAR" },
    ],
  };
  const text = Buffer.from(JSON.stringify(json));
  const jsonChunk = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const bin = Buffer.concat(parts);
  const header = Buffer.alloc(12);
  const total = 12 + 8 + jsonChunk.length + 8 + bin.length;
  header.write("glTF", 0);
  header.writeUInt32LE(2, 4);
  header.writeUInt32LE(total, 8);
  const chunk = (length, type) => {
    const head = Buffer.alloc(8);
    head.writeUInt32LE(length, 0);
    head.write(type, 4);
    return head;
  };
  return Buffer.concat([header, chunk(jsonChunk.length, "JSON"), jsonChunk, chunk(bin.length, "BIN\0"), bin]);
}

if (process.argv[1] === fileURLToPath(import.meta.url)) {
  const out =
    process.argv[2] ??
    join(dirname(fileURLToPath(import.meta.url)), "..", "..", "tests", "output", "bench", "sphere-1m.glb");
  mkdirSync(dirname(out), { recursive: true });
  writeFileSync(out, sphereGlb());
  console.log(`${out}: ${SPHERE_SEGMENTS.width * (SPHERE_SEGMENTS.height - 1) * 2} triangles`);
}
