import { beforeAll, describe, expect, it } from "vitest";
import { initNode, Surface } from "../../web/src/core/node.js";
import { corpusBytes } from "../corpus.js";
import { BAD_GLTF, gltfJson } from "../fixtures.js";

beforeAll(initNode);

/** Two triangles forming a unit square in the xz plane, each with its own vertices. */
const SPLIT_SQUARE = [0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0, 1, 0, 0, 1];

describe("Surface", () => {
  it("loads a GLB and reports welded counts", () => {
    const surface = Surface.fromBytes(corpusBytes("khronos/Box/glTF-Binary/Box.glb"));
    const info = surface.info();
    expect(info.triangles).toBe(12);
    expect(info.vertices).toBe(8); // 24 seam-split vertices weld to the cube's 8 corners
    expect(info.boundaryEdges).toBe(0);
    expect(info.bbox.min).toEqual([-0.5, -0.5, -0.5]);
    surface.free();
  });

  it("reads external .gltf buffers through the resolver", () => {
    const bin = corpusBytes("khronos/Box/glTF/Box0.bin");
    const asked: string[] = [];
    const surface = Surface.fromBytes(corpusBytes("khronos/Box/glTF/Box.gltf"), {
      resolve: (uri) => (asked.push(uri), uri === "Box0.bin" ? bin : undefined),
    });
    expect(asked).toEqual(["Box0.bin"]);
    expect(surface.info().triangles).toBe(12);
    surface.free();
  });

  it("welds a flat-shaded mesh from arrays", () => {
    const surface = Surface.fromArrays(SPLIT_SQUARE);
    expect(surface.info()).toMatchObject({ triangles: 2, vertices: 4, boundaryEdges: 4 });
    const mesh = surface.mesh();
    expect(mesh.positions.length).toBe(12);
    expect(mesh.normals.length).toBe(12);
    expect(mesh.indices.length).toBe(6);
    surface.free();
  });

  it("finds the closest surface point and its normal", () => {
    const surface = Surface.fromArrays(SPLIT_SQUARE);
    const hit = surface.closestPoint([0.25, 3, 0.5]);
    expect(hit.position[0]).toBeCloseTo(0.25, 9);
    expect(hit.position[1]).toBeCloseTo(0, 9);
    expect(hit.position[2]).toBeCloseTo(0.5, 9);
    expect(Math.abs(hit.normal[1])).toBeCloseTo(1, 9);
    surface.free();
  });

  it.each([
    ["garbage bytes", new TextEncoder().encode("hello, not a model"), /not a glTF, STL or OBJ/],
    ["a Draco-compressed box", corpusBytes("cesium-3d-tiles-tools/BoxDraco.glb"), /KHR_draco_mesh_compression/],
    ["a meshopt-compressed box", corpusBytes("cesium-3d-tiles-tools/BoxMeshopt.glb"), /EXT_meshopt_compression/],
    ["a glTF 1.0 GLB", corpusBytes("cesium-3d-tiles-tools/glTF1GlbWithoutBin.glb"), /version 1|glTF 1/i],
    ["a GLB without meshes", corpusBytes("cesium-3d-tiles-tools/glTF2GlbWithoutBin.glb"), /no triangles/],
    ["a truncated GLB", corpusBytes("khronos/Box/glTF-Binary/Box.glb").subarray(0, 700), /./],
    ["points only", corpusBytes("asset-generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf"), /no triangles/],
  ])("refuses %s with a message, and stays usable", (_name, bytes, message) => {
    const resolve = () => corpusBytes("asset-generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.bin");
    expect(() => Surface.fromBytes(bytes, { resolve })).toThrow(message);
    const ok = Surface.fromArrays(SPLIT_SQUARE);
    expect(ok.info().triangles).toBe(2);
    ok.free();
  });

  it("loads the unbroken handmade glTF that the bad-input cases break", () => {
    const surface = Surface.fromBytes(gltfJson({}));
    expect(surface.info().triangles).toBe(1);
    surface.free();
  });

  it.each(BAD_GLTF)("refuses a glTF with %s", (_name, bytes, message) => {
    expect(() => Surface.fromBytes(bytes)).toThrow(message);
  });

  it("refuses bad arrays with a message", () => {
    expect(() => Surface.fromArrays([0, 0, 0, 1, 0], [0, 1, 2])).toThrow(/multiple of 3/);
    expect(() => Surface.fromArrays([0, 0, 0, 1, 0, 0, 0, 0, 1], [0, 1, 7])).toThrow(/out of range/);
    expect(() => Surface.fromArrays([0, 0, 0, NaN, 0, 0, 0, 0, 1])).toThrow(/finite|NaN/);
    expect(() => Surface.fromArrays(SPLIT_SQUARE, undefined, { weldTolerance: -1 })).toThrow(/weldTolerance/);
  });
});
