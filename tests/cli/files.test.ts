// What the CLI reads: FILE itself (a regular file, at most --max-bytes) and a
// .gltf's external buffers inside FILE's folder only, never past byteLength.
import { describe, expect, it } from "vitest";
import { spawnSync } from "node:child_process";
import { fileURLToPath } from "node:url";
import { mkdirSync, mkdtempSync, symlinkSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { corpusPath } from "../corpus.js";
import { externalGltfText, glb, triangleBuffer } from "../fixtures.js";

const BIN = fileURLToPath(new URL("../../dist/cli/bin.js", import.meta.url));

function cli(...args: string[]) {
  const result = spawnSync(process.execPath, [BIN, ...args], { encoding: "utf8", timeout: 20_000 });
  return { status: result.status, stdout: result.stdout, stderr: result.stderr, signal: result.signal };
}

function expectError(result: ReturnType<typeof cli>, message: RegExp) {
  expect(result.signal, "the CLI hung").toBeNull();
  expect(result.status).toBe(2);
  expect(result.stdout).toBe("");
  expect(result.stderr.split("\n")[0]).toMatch(/^error: /);
  expect(result.stderr.split("\n")[0]).toMatch(message);
}

/** A .gltf in a fresh folder (models/) whose one buffer is `uri`, with a secret beside the folder. */
function modelFolder(uri: string, byteLength = 48) {
  const root = mkdtempSync(join(tmpdir(), "bloodstream-files-"));
  const folder = join(root, "models");
  mkdirSync(folder);
  const model = join(folder, "model.gltf");
  writeFileSync(model, externalGltfText(uri, byteLength));
  writeFileSync(join(root, "secret.bin"), triangleBuffer());
  return { root, folder, model };
}

describe("the CLI reads only inside the model's folder", () => {
  it("refuses URIs that leave it, even when the file they name exists", () => {
    const uris = [
      "../secret.bin",
      "%2e%2e/secret.bin",
      "..%2Fsecret.bin",
      "/etc/passwd",
      "/dev/zero",
      "file:///etc/passwd",
    ];
    for (const uri of uris) {
      expectError(cli("info", modelFolder(uri).model), /which is not read/);
    }
    expect(uris.length).toBe(6);
  });

  it("refuses a link inside the folder that leads out of it", () => {
    const { folder, root, model } = modelFolder("link.bin");
    symlinkSync(join(root, "secret.bin"), join(folder, "link.bin"));
    expectError(cli("info", model), /leads outside the model's folder/);
  });

  it("reads percent-encoded names decoded exactly once", () => {
    for (const [uri, name] of [
      ["my%20model.bin", "my model.bin"],
      ["100%25.bin", "100%.bin"],
    ]) {
      const { folder, model } = modelFolder(uri);
      writeFileSync(join(folder, name), triangleBuffer());
      const result = cli("info", model);
      expect(result.stderr).toBe("");
      expect(JSON.parse(result.stdout).triangles).toBe(1);
    }
  });

  it("checks a buffer's size against byteLength and reads no further", () => {
    const short = modelFolder("short.bin", 4096);
    writeFileSync(join(short.folder, "short.bin"), triangleBuffer());
    expectError(cli("info", short.model), /48 bytes, less than its byteLength 4096/);
    const long = modelFolder("long.bin");
    writeFileSync(join(long.folder, "long.bin"), triangleBuffer(1 << 20));
    expect(JSON.parse(cli("info", long.model).stdout).triangles).toBe(1);
  });

  it("refuses a FIFO, a folder or an oversized FILE instead of hanging", () => {
    const { folder, model } = modelFolder("pipe.bin");
    const fifo = join(folder, "pipe.bin");
    expect(spawnSync("mkfifo", [fifo]).status).toBe(0);
    expectError(cli("info", fifo), /not a regular file/);
    expectError(cli("info", model), /pipe\.bin.*not a regular file/);
    expectError(cli("info", folder), /not a regular file/);
    expectError(
      cli("info", corpusPath("khronos/Box/glTF-Binary/Box.glb"), "--max-bytes", "100"),
      /more than --max-bytes \(100\)/,
    );
  });
});

describe("the CLI honours every option it takes", () => {
  const BOX = corpusPath("khronos/Box/glTF-Binary/Box.glb");

  it("times the trace with the inertial model when asked", () => {
    const at = ["--at", "0.6,0.2,0.1"];
    const closed = JSON.parse(cli("trace", BOX, ...at).stdout);
    const inertial = JSON.parse(cli("trace", BOX, ...at, "--speed-model", "inertial", "--drag", "2").stdout);
    expect(inertial.points).toEqual(closed.points);
    expect(inertial.time).toBeGreaterThan(closed.time + 0.4);
  });

  it("refuses constants that would give no time, and options a command does not use", () => {
    expectError(cli("trace", BOX, "--at", "0.6,0.2,0.1", "--c2", "1e6"), /c2 must be in \[0, 100\]/);
    expectError(cli("info", BOX, "--at", "0,0,0"), /info does not take --at/);
    expectError(cli("info", BOX, "--max-triangles", "5"), /more than 5 triangles/);
  });
});

function writeTemp(name: string, bytes: Uint8Array): string {
  const path = join(mkdtempSync(join(tmpdir(), "bloodstream-defect-")), name);
  writeFileSync(path, bytes);
  return path;
}

describe("the CLI on the hardening pass's files", () => {
  it("refuses instancing past --max-triangles with exit 2, not a trap", () => {
    const n = 20_000;
    const positions = new Float32Array(n * 3).map((_, i) =>
      i % 3 === 2 ? 0 : ((Math.floor(i / 3) >> (i % 3)) & 1) * 1e-3,
    );
    const doc = {
      bufferViews: [{ buffer: 0, byteLength: positions.byteLength }],
      accessors: [{ bufferView: 0, componentType: 5126, count: n, type: "VEC3" }],
      meshes: [{ primitives: [{ attributes: { POSITION: 0 }, mode: 5 }] }],
      nodes: Array.from({ length: 31 }, (_, i) => ({ mesh: 0, translation: [0, 0, i * 0.01] })),
      scenes: [{ nodes: Array.from({ length: 31 }, (_, i) => i) }],
    };
    const file = writeTemp("strip.glb", glb(doc, new Uint8Array(positions.buffer)));
    expectError(cli("info", file, "--max-triangles", "100000"), /more than 100000 triangles \(maxTriangles\)/);
  });

  it("refuses a cycle of 200,000 child links at once", () => {
    const children = (c: number) => Array(200_000).fill(c);
    const doc = { nodes: [{ children: children(1) }, { children: children(0) }], scenes: [{ nodes: [0, 1] }] };
    expectError(cli("info", writeTemp("cycle.glb", glb(doc, new Uint8Array(4)))), /no triangles/);
  });
});

describe("the CLI's units", () => {
  it("scales a millimetre organ to meters and says so", () => {
    const liver = corpusPath("organs/openhelp/Liver.stl");
    const asIs = JSON.parse(cli("info", liver).stdout);
    const auto = JSON.parse(cli("info", liver, "--units", "auto").stdout);
    expect([asIs.units, asIs.unitsGuessed, auto.units, auto.unitsGuessed]).toEqual(["m", false, "mm", true]);
    expect(auto.bbox.max[1]).toBeCloseTo(asIs.bbox.max[1] / 1000, 6);
    expectError(cli("info", liver, "--units", "inch"), /--units must be m, cm, mm or auto/);
  });
});

describe("the CLI on extreme values and lenient files", () => {
  const BOX = corpusPath("khronos/Box/glTF-Binary/Box.glb");

  it("traces the same under huge gravity, and starts far query points on the near side", () => {
    const unit = JSON.parse(cli("trace", BOX, "--at", "0.6,0.2,0.1").stdout);
    const huge = JSON.parse(cli("trace", BOX, "--at", "0.6,0.2,0.1", "--gravity", "0,-1e200,0").stdout);
    expect(huge).toEqual(unit);
    const far = JSON.parse(cli("trace", BOX, "--at", "1e300,0,0").stdout);
    expect(far.start[0]).toBe(0.5);
  });

  it("reads a binary STL with a zero count and an OBJ with CR line ends", () => {
    const stl = new Uint8Array(84 + 50);
    new Float32Array(stl.buffer, 84 + 12, 9).set([0, 0, 0, 1, 0, 0, 0, 1, 0]);
    expect(JSON.parse(cli("info", writeTemp("zero.stl", stl)).stdout).triangles).toBe(1);
    const obj = new TextEncoder().encode("v 0 0 0\rv 1 0 0\rv 0 1 0\rf 1 2 3\r");
    expect(JSON.parse(cli("info", writeTemp("mac.obj", obj)).stdout).triangles).toBe(1);
  });
});
