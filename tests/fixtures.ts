// Small handmade glTF files, each broken in one way, for the bad-input tests.

interface Fixture {
  positions?: number[];
  indices?: number[];
  /** Claimed POSITION count (defaults to the real one). */
  positionCount?: number;
  extensionsRequired?: string[];
}

const TRIANGLE = [0, 0, 0, 1, 0, 0, 0, 1, 0];

/** A one-buffer .gltf with positions (f32) and u16 indices in a data: URI. */
export function gltfJson({ positions = TRIANGLE, indices = [0, 1, 2], positionCount, extensionsRequired }: Fixture) {
  const floats = new Float32Array(positions);
  const shorts = new Uint16Array(indices.length + (indices.length % 2)); // pad to 4 bytes
  shorts.set(indices);
  const bytes = new Uint8Array(floats.byteLength + shorts.byteLength);
  bytes.set(new Uint8Array(floats.buffer), 0);
  bytes.set(new Uint8Array(shorts.buffer), floats.byteLength);
  const json = {
    asset: { version: "2.0" },
    ...(extensionsRequired ? { extensionsUsed: extensionsRequired, extensionsRequired } : {}),
    scene: 0,
    scenes: [{ nodes: [0] }],
    nodes: [{ mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    buffers: [{ byteLength: bytes.length, uri: `data:application/octet-stream;base64,${base64(bytes)}` }],
    bufferViews: [
      { buffer: 0, byteOffset: 0, byteLength: floats.byteLength },
      { buffer: 0, byteOffset: floats.byteLength, byteLength: indices.length * 2 },
    ],
    accessors: [
      { bufferView: 0, componentType: 5126, count: positionCount ?? positions.length / 3, type: "VEC3" },
      { bufferView: 1, componentType: 5123, count: indices.length, type: "SCALAR" },
    ],
  };
  return new TextEncoder().encode(JSON.stringify(json));
}

function base64(bytes: Uint8Array): string {
  return Buffer.from(bytes).toString("base64");
}

/** Every class of bad glTF input, with the message it must produce. */
export const BAD_GLTF: [string, Uint8Array, RegExp][] = [
  ["an index out of range", gltfJson({ indices: [0, 1, 9] }), /index 9 out of range/],
  ["a NaN position", gltfJson({ positions: [0, 0, 0, NaN, 0, 0, 0, 1, 0] }), /not finite/],
  ["an accessor past its buffer", gltfJson({ positionCount: 50 }), /past the end/],
  [
    "a Draco requirement",
    gltfJson({ extensionsRequired: ["KHR_draco_mesh_compression"] }),
    /KHR_draco_mesh_compression/,
  ],
  ["JSON that is not glTF", new TextEncoder().encode('{"hello": 1}'), /glTF|asset/i],
  ["truncated JSON", gltfJson({}).subarray(0, 40), /JSON|glTF/i],
];

/** A GLB built in the test: `doc` with `bin` as its binary chunk. */
export function glb(doc: object, bin: Uint8Array): Uint8Array {
  const pad = (bytes: Uint8Array, fill: number) => {
    const out = new Uint8Array(Math.ceil(bytes.length / 4) * 4).fill(fill);
    out.set(bytes);
    return out;
  };
  const json = pad(
    new TextEncoder().encode(
      JSON.stringify({ asset: { version: "2.0" }, buffers: [{ byteLength: bin.length }], ...doc }),
    ),
    0x20,
  );
  const body = pad(bin, 0);
  const out = new Uint8Array(12 + 8 + json.length + 8 + body.length);
  const view = new DataView(out.buffer);
  out.set(new TextEncoder().encode("glTF"), 0);
  view.setUint32(4, 2, true);
  view.setUint32(8, out.length, true);
  view.setUint32(12, json.length, true);
  out.set(new TextEncoder().encode("JSON"), 16);
  out.set(json, 20);
  view.setUint32(20 + json.length, body.length, true);
  out.set(new TextEncoder().encode("BIN\0"), 24 + json.length);
  out.set(body, 28 + json.length);
  return out;
}

/** A .gltf (JSON text) whose one buffer is the external file `uri`: one triangle and its u32 indices. */
export function externalGltfText(uri: string, byteLength = 48): string {
  return JSON.stringify({
    asset: { version: "2.0" },
    buffers: [{ uri, byteLength }],
    bufferViews: [
      { buffer: 0, byteOffset: 0, byteLength: 36 },
      { buffer: 0, byteOffset: 36, byteLength: 12 },
    ],
    accessors: [
      { bufferView: 0, componentType: 5126, count: 3, type: "VEC3" },
      { bufferView: 1, componentType: 5125, count: 3, type: "SCALAR" },
    ],
    meshes: [{ primitives: [{ attributes: { POSITION: 0 }, indices: 1 }] }],
    nodes: [{ mesh: 0 }],
    scenes: [{ nodes: [0] }],
  });
}

/** The buffer `externalGltfText` describes (48 bytes), and `extra` zero bytes after it. */
export function triangleBuffer(extra = 0): Uint8Array {
  const bytes = new Uint8Array(48 + extra);
  new Float32Array(bytes.buffer, 0, 9).set([0, 0, 0, 0.1, 0, 0, 0, 0, 0.1]);
  new Uint32Array(bytes.buffer, 36, 3).set([0, 1, 2]);
  return bytes;
}
