// Writes the small committed seed corpus, seeds/<target>/*, in each target's
// input layout (see the comments at the top of fuzz_targets/*.rs). Every seed is
// generated here, none is copied from a model collection. Deterministic:
//   node wasm-core/fuzz/make-seeds.mjs
import { mkdirSync, writeFileSync } from "node:fs";
import { dirname, join } from "node:path";
import { fileURLToPath } from "node:url";

const root = join(dirname(fileURLToPath(import.meta.url)), "seeds");
const put = (target, name, bytes) => {
  mkdirSync(join(root, target), { recursive: true });
  writeFileSync(join(root, target, name), bytes);
};
const cat = (...parts) => Buffer.concat(parts.map((p) => (typeof p === "string" ? Buffer.from(p) : Buffer.from(p))));
const u8 = (...v) => Buffer.from(v);
const u16 = (v) => {
  const b = Buffer.alloc(2);
  b.writeUInt16LE(v);
  return b;
};
const u32 = (v) => {
  const b = Buffer.alloc(4);
  b.writeUInt32LE(v);
  return b;
};
const f32s = (vs) => {
  const b = Buffer.alloc(4 * vs.length);
  vs.forEach((v, i) => b.writeFloatLE(v, 4 * i));
  return b;
};
const u16s = (vs) => Buffer.concat(vs.map(u16));

// One triangle and a quad (two triangles): positions then u16 indices.
const POS = [0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0];
const IDX = [0, 1, 2, 0, 2, 3];
const BIN = cat(f32s(POS), u16s(IDX)); // 48 + 12 bytes

/** A glTF document over one buffer (`buffer` is that buffer's JSON entry). */
const doc = (buffer, extra = {}) => ({
  asset: { version: "2.0" },
  scene: 0,
  scenes: [{ nodes: [0, 1] }],
  nodes: [
    { mesh: 0 },
    { mesh: 0, translation: [0, 0, 1], rotation: [0, 0.7071068, 0, 0.7071068], scale: [2, 2, 2], children: [2] },
    { mesh: 0, matrix: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 5, 0, 0, 1] },
  ],
  meshes: [
    {
      primitives: [
        { attributes: { POSITION: 0 }, indices: 1 },
        { attributes: { POSITION: 0 }, mode: 5 },
        { attributes: { POSITION: 0 }, mode: 1 },
      ],
    },
  ],
  buffers: [buffer],
  bufferViews: [
    { buffer: 0, byteOffset: 0, byteLength: 48 },
    { buffer: 0, byteOffset: 48, byteLength: 12 },
  ],
  accessors: [
    { bufferView: 0, componentType: 5126, count: 4, type: "VEC3", min: [0, 0, 0], max: [1, 1, 0] },
    { bufferView: 1, componentType: 5123, count: 6, type: "SCALAR" },
  ],
  ...extra,
});
const json = (d) => Buffer.from(JSON.stringify(d));
const sparse = {
  accessors: [
    {
      bufferView: 0,
      componentType: 5126,
      count: 4,
      type: "VEC3",
      sparse: { count: 1, indices: { bufferView: 1, componentType: 5123 }, values: { bufferView: 0 } },
    },
    { bufferView: 1, componentType: 5123, count: 6, type: "SCALAR" },
  ],
};

// ---- load_glb: mode byte, then (mode 3) 8 tweak bytes, then u16 split, JSON, BIN ----
const glbJson = json(doc({ byteLength: BIN.length }));
put("load_glb", "mode2-quad", cat(u8(2), u16(glbJson.length), glbJson, BIN));
put("load_glb", "mode3-quad", cat(u8(3), Buffer.alloc(8), u16(glbJson.length), glbJson, BIN));
const glbSparse = json(doc({ byteLength: BIN.length }, sparse));
put("load_glb", "mode2-sparse", cat(u8(2), u16(glbSparse.length), glbSparse, BIN));
{
  // mode 0: a complete GLB as raw bytes.
  const pad = (b, fill) => Buffer.concat([b, Buffer.alloc((4 - (b.length % 4)) % 4, fill)]);
  const j = pad(glbJson, 0x20),
    b = pad(BIN, 0);
  const body = cat(u32(j.length), "JSON", j, u32(b.length), "BIN\0", b);
  put("load_glb", "mode0-raw", cat(u8(0), "glTF", u32(2), u32(12 + body.length), body));
}

// ---- load_gltf_json: count, flags, [name, u16 len, bytes]*, JSON ----
put(
  "load_gltf_json",
  "external-a",
  cat(u8(1), u8(0), u8(0), u16(BIN.length), BIN, json(doc({ uri: "a.bin", byteLength: BIN.length }))),
);
put(
  "load_gltf_json",
  "external-space",
  cat(u8(1), u8(4), u8(3), u16(BIN.length), BIN, json(doc({ uri: "my%20box.bin", byteLength: BIN.length }))),
);
put(
  "load_gltf_json",
  "two-buffers",
  cat(
    u8(2),
    u8(2),
    u8(0),
    u16(48),
    f32s(POS),
    u8(2),
    u16(12),
    u16s(IDX),
    json(
      doc(
        { uri: "a.bin", byteLength: 48 },
        {
          buffers: [
            { uri: "a.bin", byteLength: 48 },
            { uri: "sub/c.bin", byteLength: 12 },
          ],
          bufferViews: [
            { buffer: 0, byteLength: 48, byteStride: 12 },
            { buffer: 1, byteLength: 12 },
          ],
        },
      ),
    ),
  ),
);
put(
  "load_gltf_json",
  "data-uri",
  cat(
    u8(0),
    u8(0),
    json(doc({ uri: "data:application/octet-stream;base64," + BIN.toString("base64"), byteLength: BIN.length })),
  ),
);
put(
  "load_gltf_json",
  "sparse",
  cat(u8(1), u8(0), u8(0), u16(BIN.length), BIN, json(doc({ uri: "a.bin", byteLength: BIN.length }, sparse))),
);

// ---- load_stl: mode byte, rest ----
const facet = (v) => cat(f32s(v), u16(0));
put(
  "load_stl",
  "mode0-binary",
  cat(
    u8(0),
    Buffer.alloc(80, 0x20),
    u32(2),
    facet([0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1, 0]),
    facet([0, 0, 1, 0, 0, 0, 1, 1, 0, 0, 1, 0]),
  ),
);
put(
  "load_stl",
  "mode1-solid-header",
  cat(u8(1), "solid made by a CAD tool".padEnd(80, " "), facet([0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0])),
);
put(
  "load_stl",
  "mode2-small",
  cat(u8(2), Buffer.from([0, 0, 16, 0, 0, 0, 16, 0, 0, 0, 16, 0, 0, 0, 16, 0, 0, 0, 16, 16, 0, 0, 16, 0])),
);
const asciiFacet =
  "facet normal 0 0 1\n outer loop\n  vertex 1 0 0\n  vertex 0 1 0\n  vertex 0 0 0\n endloop\nendfacet\n";
put("load_stl", "mode3-ascii", cat(u8(3), asciiFacet, asciiFacet.replace("vertex 1 0 0", "vertex 1e3 -2.5E-1 0")));
put(
  "load_stl",
  "mode0-ascii-crlf",
  cat(
    u8(0),
    ("solid t\n" + asciiFacet + "endsolid t\nsolid u\n" + asciiFacet + "endsolid u\n").replaceAll("\n", "\r\n"),
  ),
);

// ---- load_obj: mode byte, rest ----
put(
  "load_obj",
  "mode0-quad",
  cat(
    u8(0),
    "# quad and a triangle\r\nv 0 0 0\nv 1 0 0\nv  1 1 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\no quad\nf 1/1/1 2/1/1 3/1/1 4/1/1\ng tri\nf  -4//1  -3//1   -1//1 # relative\nl 1 2\nf 1 2\n",
  ),
);
put("load_obj", "mode1-faces", cat(u8(1), "v 0 0 1 1 0 0\nf 1 2 3\nf -1 -2 -3\nf 1/1 2/2 3/3\n"));
put(
  "load_obj",
  "mode2-grammar",
  cat(u8(2), Buffer.from([0, 10, 1, 40, 2, 90, 3, 7, 4, 30, 5, 36, 7, 11, 8, 60, 9, 1, 12, 30, 13, 5, 14, 0])),
);

console.log(`seeds written under ${root}`);
