// Hostile input through the JS API: each defect of the adversarial pass, with
// the error's kind and message, and the module still working afterwards.
import { beforeAll, describe, expect, it } from "vitest";
import {
  BALL_STRIDE,
  Bleeding,
  externalBuffers,
  initNode,
  isBloodstreamError,
  Surface,
  trace,
  wasmMemoryBytes,
  type BloodstreamError,
} from "../../web/src/core/node.js";
import { corpusBytes } from "../corpus.js";
import { externalGltfText, glb, triangleBuffer } from "../fixtures.js";

const externalGltf = (uri: string) => new TextEncoder().encode(externalGltfText(uri));
import { slope } from "../meshes.js";

beforeAll(initNode);

const BOX = () => corpusBytes("khronos/Box/glTF-Binary/Box.glb");

/** The error `f` throws, checked to be a BloodstreamError of `kind` whose message matches. */
function thrown(f: () => unknown, kind: BloodstreamError["kind"], message: RegExp): BloodstreamError {
  try {
    f();
  } catch (e) {
    expect(isBloodstreamError(e), String(e)).toBe(true);
    const error = e as BloodstreamError;
    expect(error.kind, error.message).toBe(kind);
    expect(error.message).toMatch(message);
    return error;
  }
  throw new Error("expected a throw");
}

/** The module is usable: a fresh surface loads and traces. */
function expectUsable() {
  const surface = Surface.fromBytes(BOX());
  expect(trace(surface, [0.6, 0.2, 0.1]).points.at(-1)?.[1]).toBeCloseTo(-0.5, 9);
  surface.free();
}

describe("external buffers", () => {
  it("are refused before the resolver is asked when they leave the folder", () => {
    const uris = ["../secret.bin", "%2e%2e/secret.bin", "/etc/passwd", "file:///etc/passwd", "http://x/a.bin"];
    for (const uri of uris) {
      const asked: string[] = [];
      const resolve = (path: string) => (asked.push(path), triangleBuffer());
      thrown(() => Surface.fromBytes(externalGltf(uri), { resolve }), "invalid", /which is not read/);
      thrown(() => externalBuffers(externalGltf(uri)), "invalid", /which is not read/);
      expect(asked).toEqual([]);
    }
    expect(uris.length).toBe(5);
    expectUsable();
  });

  it("are asked for by their decoded path and byteLength, once decoded", () => {
    const asked: [string, number][] = [];
    const resolve = (path: string, byteLength: number) => (asked.push([path, byteLength]), triangleBuffer());
    Surface.fromBytes(externalGltf("my%20model.bin"), { resolve }).free();
    Surface.fromBytes(externalGltf("100%25.bin"), { resolve }).free();
    expect(asked).toEqual([
      ["my model.bin", 48],
      ["100%.bin", 48],
    ]);
    expect(externalBuffers(externalGltf("my%20model.bin"))).toEqual([
      { uri: "my%20model.bin", path: "my model.bin", byteLength: 48 },
    ]);
  });

  it("report what a throwing resolver said", () => {
    const resolve = () => {
      throw new Error("permission denied by the host");
    };
    thrown(() => Surface.fromBytes(externalGltf("a.bin"), { resolve }), "unsupported", /permission denied by the host/);
    const wrong = () => "not bytes" as unknown as Uint8Array;
    thrown(() => Surface.fromBytes(externalGltf("a.bin"), { resolve: wrong }), "unsupported", /not a Uint8Array/);
    expectUsable();
  });
});

describe("bytes and sizes", () => {
  it("take an ArrayBuffer or any typed array view, and name anything else", () => {
    const box = BOX();
    const copy = box.buffer.slice(box.byteOffset, box.byteOffset + box.byteLength);
    for (const bytes of [copy, new DataView(copy), box]) {
      const surface = Surface.fromBytes(bytes as ArrayBuffer);
      expect(surface.info().triangles).toBe(12);
      surface.free();
    }
    thrown(() => Surface.fromBytes("box.glb" as unknown as Uint8Array), "argument", /got string/);
    thrown(() => Surface.fromBytes(new Uint8Array()), "format", /empty/);
  });

  it("refuse models past maxTriangles before copying them", () => {
    const { positions, indices } = slope(20);
    const triangles = indices.length / 3;
    thrown(() => Surface.fromArrays(positions, indices, { maxTriangles: triangles - 1 }), "limit", /maxTriangles/);
    thrown(() => Surface.fromBytes(BOX(), { maxTriangles: 11 }), "limit", /more than 11 triangles/);
    Surface.fromArrays(positions, indices, { maxTriangles: triangles }).free();
  });

  it("refuse a step that would lay too many balls, and the bleeding stays usable and freeable", () => {
    const { positions, indices } = slope(20);
    const surface = Surface.fromArrays(positions, indices);
    const bleeding = new Bleeding(surface, { ballRadius: 0.002, ballSpacing: 1e-12 });
    const id = bleeding.addSource([0, 0, 0]);
    thrown(() => bleeding.step(1 / 60), "limit", /maxBallsPerStep/);
    expect(bleeding.ballCount).toBe(1);
    bleeding.step(0);
    expect(bleeding.takeNewBalls(id).length).toBe(BALL_STRIDE); // the one ball laid
    bleeding.free();
    surface.free();
    expectUsable();
  });
});

describe("options", () => {
  it("refuse NaN and Infinity, naming the option and value", () => {
    const s = surface();
    thrown(() => new Bleeding(s, { c1: NaN }), "argument", /option c1 must be finite, got NaN/);
    thrown(() => new Bleeding(s, { ballRadius: Infinity }), "argument", /ballRadius.*Infinity/);
    thrown(() => trace(s, [0, 1, 0], { maxSteps: NaN }), "argument", /maxSteps/);
    thrown(() => trace(s, [0, 1, 0], { gravity: [0, NaN, 0] }), "argument", /gravity/);
    thrown(() => Surface.fromBytes(BOX(), { weldTolerance: NaN }), "argument", /weldTolerance/);
    s.free();
  });

  it("refuse unknown options and options the object does not use", () => {
    const s = surface();
    const options = (o: object) => o as never;
    thrown(() => new Bleeding(s, options({ maxLength: 1 })), "argument", /maxLength is not used by Bleeding/);
    thrown(() => new Bleeding(s, options({ maxTime: 1 })), "argument", /maxTime/);
    thrown(() => trace(s, [0, 1, 0], options({ ballRadius: 0.001 })), "argument", /ballRadius is not used by trace/);
    thrown(() => new Bleeding(s, options({ c3: 1 })), "argument", /c3/);
    s.free();
  });

  it("make trace honour the speed model and count steps only up to maxTime", () => {
    const { positions, indices } = slope(20);
    const s = Surface.fromArrays(positions, indices);
    const at: [number, number, number] = [0, 0.05, -0.05];
    const closed = trace(s, at);
    const inertial = trace(s, at, { speedModel: "inertial", drag: 2 });
    expect(inertial.points).toEqual(closed.points);
    expect(inertial.time).toBeGreaterThan(closed.time + 0.4);
    const cut = trace(s, at, { maxTime: closed.time / 10 });
    expect(cut.stop).toBe("max-time");
    expect(cut.steps).toBeLessThan(closed.steps);
    thrown(() => trace(s, at, { c2: 1e6 }), "argument", /c2/);
    s.free();
  });
});

describe("extreme values", () => {
  it("treat huge gravity as its direction", () => {
    const { positions, indices } = slope(20);
    const s = Surface.fromArrays(positions, indices);
    const at: [number, number, number] = [0, 0.05, -0.05];
    expect(trace(s, at, { gravity: [0, -1e200, 0] })).toEqual(trace(s, at));
    s.free();
  });

  it("find the near side for far query points", () => {
    const s = surface();
    expect(s.closestPoint([1e200, 0, 0]).position[0]).toBe(0.5);
    expect(s.closestPoint([0, -1e300, 0]).position[1]).toBe(-0.5);
    s.free();
  });

  it("refuse source ids that are not whole numbers in range", () => {
    const s = surface();
    const bleeding = new Bleeding(s);
    bleeding.addSource([0, 1, 0]);
    for (const id of [NaN, 2 ** 32, -1, 0.5, undefined as unknown as number]) {
      thrown(() => bleeding.takeNewBalls(id), "argument", /source id must be a whole number/);
    }
    thrown(() => bleeding.droplet(1), "argument", /no bleeding source 1/);
    thrown(() => bleeding.addSource(undefined as never), "argument", /bleed position/);
    expect(bleeding.droplet(0).position[1]).toBeCloseTo(0.5, 9);
    bleeding.free();
    s.free();
  });
});

function surface() {
  return Surface.fromBytes(BOX());
}

describe("files other readers take, and files that used to cost too much", () => {
  const two = [0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0];

  function binaryStl(count: number, trailing = 0): Uint8Array {
    const bytes = new Uint8Array(84 + 100 + trailing);
    const view = new DataView(bytes.buffer);
    view.setUint32(80, count, true);
    for (let t = 0; t < 2; t++)
      for (let k = 0; k < 9; k++) view.setFloat32(84 + t * 50 + 12 + k * 4, two[t * 9 + k], true);
    return bytes;
  }

  it("reads binary STL with trailing bytes or a zero count, and OBJ with CR line ends or colours", () => {
    const shapes = [binaryStl(2), binaryStl(2, 37), binaryStl(0)].map((b) => {
      const s = Surface.fromBytes(b);
      const info = s.info();
      s.free();
      return info.triangles;
    });
    expect(shapes).toEqual([2, 2, 2]);
    const obj = "v 0 0 0\rv 1 0 0 0.9 0.1 0.1\rv 0 1 0\rv 1 1 0\rf 1 2 3\rf 2 4 3\rl 1 4\r";
    const s = Surface.fromBytes(new TextEncoder().encode(obj));
    expect([s.info().triangles, s.info().skippedPrimitives]).toEqual([2, 1]);
    s.free();
  });

  it("loads a node cycle of 200,000 links at once, and copies a shared accessor only where used", () => {
    const children = (c: number) => Array(200_000).fill(c);
    const cycle = glb(
      { nodes: [{ children: children(1) }, { children: children(0) }], scenes: [{ nodes: [0, 1] }] },
      new Uint8Array(4),
    );
    thrown(() => Surface.fromBytes(cycle), "invalid", /no triangles/);
    const n = 100_000;
    const positions = new Float32Array(n * 3).map(
      (_, i) => (i % 3 === 0 ? Math.floor(i / 3) * 1e-5 : ((i % 3) * Math.floor(i / 3)) % 7) * 1e-3,
    );
    const indices = Uint32Array.from({ length: 1200 }, (_, k) => Math.floor(k / 3) * 200 + (k % 3));
    const bin = new Uint8Array(positions.byteLength + indices.byteLength);
    bin.set(new Uint8Array(positions.buffer), 0);
    bin.set(new Uint8Array(indices.buffer), positions.byteLength);
    const accessors = [{ bufferView: 0, componentType: 5126, count: n, type: "VEC3" }];
    for (let p = 0; p < 400; p++)
      accessors.push({ bufferView: 1, byteOffset: p * 12, componentType: 5125, count: 3, type: "SCALAR" } as never);
    const doc = {
      bufferViews: [
        { buffer: 0, byteLength: positions.byteLength },
        { buffer: 0, byteOffset: positions.byteLength, byteLength: indices.byteLength },
      ],
      accessors,
      meshes: [
        { primitives: Array.from({ length: 400 }, (_, p) => ({ attributes: { POSITION: 0 }, indices: p + 1 })) },
      ],
      nodes: [{ mesh: 0 }],
      scenes: [{ nodes: [0] }],
    };
    const before = wasmMemoryBytes();
    const s = Surface.fromBytes(glb(doc, bin));
    expect(s.info().triangles + s.info().degenerateTriangles).toBe(400);
    s.free();
    // 400 copies of the accessor would be 400 × 2.4 MB; one is all it may take.
    expect(wasmMemoryBytes() - before).toBeLessThan(64 * 2 ** 20);
  });
});
