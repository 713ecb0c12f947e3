import { describe, expect, it } from "vitest";
import { spawnSync } from "node:child_process";
import { fileURLToPath } from "node:url";
import { mkdtempSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { corpusBytes, corpusPath } from "../corpus.js";
import { BAD_GLTF } from "../fixtures.js";

const BIN = fileURLToPath(new URL("../../dist/cli/bin.js", import.meta.url));

function cli(...args: string[]) {
  const result = spawnSync(process.execPath, [BIN, ...args], { encoding: "utf8" });
  return { status: result.status, stdout: result.stdout, stderr: result.stderr };
}

function expectUsageError(result: ReturnType<typeof cli>, message: RegExp) {
  expect(result.status).toBe(2);
  expect(result.stdout).toBe("");
  const first = result.stderr.split("\n")[0];
  expect(first).toMatch(/^error: /);
  expect(first).toMatch(message);
  expect(result.stderr).not.toMatch(/\n\s+at |panicked|RuntimeError/);
}

const BOX = corpusPath("khronos/Box/glTF-Binary/Box.glb");
const LIVER = corpusPath("organs/openhelp/Liver.stl");

describe("bloodstream info", () => {
  it("prints welded counts and the bounding box as JSON", () => {
    const result = cli("info", BOX);
    expect(result.status).toBe(0);
    const info = JSON.parse(result.stdout);
    expect(info).toMatchObject({ triangles: 12, vertices: 8, boundaryEdges: 0, nonManifoldEdges: 0 });
    expect(info.degenerateTriangles).toBe(0);
    expect(info.bbox).toEqual({ min: [-0.5, -0.5, -0.5], max: [0.5, 0.5, 0.5] });
  });

  it("reads a .gltf's external buffer next to it", () => {
    const result = cli("info", corpusPath("khronos/Box/glTF/Box.gltf"));
    expect(result.status).toBe(0);
    expect(JSON.parse(result.stdout).triangles).toBe(12);
  });

  it("reads a CT-segmented STL organ", () => {
    const info = JSON.parse(cli("info", LIVER).stdout);
    expect(info.triangles).toBe(30726);
    expect(info.vertices).toBe(15365);
  });
});

describe("bloodstream trace", () => {
  it("accepts coordinates that start with a minus, in both option forms", () => {
    const spaced = cli("trace", BOX, "--at", "-0.3,0.6,0.1", "--gravity", "0,-1,0");
    const joined = cli("trace", BOX, "--at=-0.3,0.6,0.1");
    expect(spaced.status).toBe(0);
    expect(JSON.parse(spaced.stdout)).toEqual(JSON.parse(joined.stdout));
  });

  it("prints the track, speeds, length, time and stop", () => {
    const result = JSON.parse(cli("trace", LIVER, "--at", "-40,100,150", "--c1", "0.05", "--c2", "1").stdout);
    expect(result.start).toHaveLength(3);
    expect(result.points[0]).toEqual(result.start);
    expect(result.speeds).toHaveLength(result.points.length - 1);
    for (const v of result.speeds) {
      expect(v).toBeGreaterThanOrEqual(0.05 * Math.exp(-1) - 1e-12);
      expect(v).toBeLessThanOrEqual(0.05);
    }
    const time = result.points.slice(1).reduce((sum: number, p: number[], i: number) => {
      const q = result.points[i];
      return sum + Math.hypot(p[0] - q[0], p[1] - q[1], p[2] - q[2]) / result.speeds[i];
    }, 0);
    expect(result.time).toBeCloseTo(time, 6);
    expect(["minimum", "flat", "boundary", "max-steps"]).toContain(result.stop);
    expect(result.steps).toBeGreaterThan(0);
    for (let i = 1; i < result.points.length; i++) {
      expect(result.points[i][1]).toBeLessThanOrEqual(result.points[i - 1][1] + 1e-9);
    }
  });

  it.each([
    [["trace", BOX], /--at/],
    [["trace", BOX, "--at", "1,2"], /X,Y,Z/],
    [["trace", BOX, "--at", "a,b,c"], /number/],
    [["trace", BOX, "--at", "0,1,0", "--gravity", "0,0,0"], /gravity/],
    [["trace", BOX, "--at", "0,1,0", "--c1", "-1"], /c1/],
    [["trace", BOX, "--at", "0,1,0", "--speed-model", "fast"], /speed-model/],
    [["trace", BOX, "--bogus", "1"], /unknown option --bogus/],
    [["info"], /one FILE/],
    [["explode", BOX], /unknown command/],
    [[], /missing command/],
    [["info", "/nonexistent/organ.glb"], /cannot read/],
    [["info", corpusPath("cesium-3d-tiles-tools/BoxDraco.glb")], /KHR_draco_mesh_compression/],
    [["info", corpusPath("organs/openhelp/LICENSE")], /not a glTF, STL or OBJ/],
  ])("bloodstream %j fails with exit 2 and one error line", (args, message) => {
    expectUsageError(cli(...(args as string[])), message);
  });
});

describe("bloodstream on broken files", () => {
  const dir = mkdtempSync(join(tmpdir(), "bloodstream-cli-"));
  const write = (name: string, bytes: Uint8Array) => {
    const path = join(dir, name);
    writeFileSync(path, bytes);
    return path;
  };
  const broken: [string, string, RegExp][] = [
    ...BAD_GLTF.map(([name, bytes, message], i): [string, string, RegExp] => [
      name,
      write(`bad${i}.gltf`, bytes),
      message,
    ]),
    ["a truncated GLB", write("cut.glb", corpusBytes("khronos/Box/glTF-Binary/Box.glb").subarray(0, 700)), /./],
    ["a glTF 1.0 GLB", corpusPath("cesium-3d-tiles-tools/glTF1GlbWithoutBin.glb"), /glTF 1|version 1/i],
    ["points only", corpusPath("asset-generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf"), /no triangles/],
    ["a .gltf whose .bin is missing", write("lonely.gltf", corpusBytes("khronos/Box/glTF/Box.gltf")), /Box0\.bin/],
  ];
  it.each(broken)("info on %s fails with exit 2 and one error line", (_name, path, message) => {
    expectUsageError(cli("info", path), message);
  });
});
