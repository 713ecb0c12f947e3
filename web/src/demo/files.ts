// Models from the file picker or a drop: one .glb/.gltf/.stl/.obj, plus any .bin (or
// other) files a .gltf names as external buffers, matched by file name.
import { Surface, type SurfaceLimits } from "../core/surface.js";
import { DEFAULT_MAX_BYTES, externalBuffers } from "../core/fetch.js";

const MODEL = /\.(glb|gltf|stl|obj)$/i;

export interface LoadedModel {
  surface: Surface;
  name: string;
}

/** Last segment of a buffer path (the core decoded it): "textures/liver a.bin" → "liver a.bin". */
export function pathFileName(path: string): string {
  return path.split("/").pop() ?? path;
}

/** Builds a surface from dropped/picked files (with `units` etc.). Throws a readable Error (the previous organ stays). */
export async function surfaceFromFiles(files: readonly File[], limits: SurfaceLimits = {}): Promise<LoadedModel> {
  if (files.length === 0) throw new Error("no file given");
  const models = files.filter((f) => MODEL.test(f.name));
  if (models.length === 0) {
    throw new Error(`${files.map((f) => f.name).join(", ")}: not a model (use .glb, .gltf, .stl or .obj)`);
  }
  const main = models[0];
  const huge = files.find((f) => f.size > DEFAULT_MAX_BYTES);
  if (huge) throw new Error(`${huge.name} has ${huge.size} bytes, more than ${DEFAULT_MAX_BYTES}`);
  const others = new Map<string, Uint8Array>();
  for (const f of files) if (f !== main) others.set(f.name, new Uint8Array(await f.arrayBuffer()));
  const bytes = new Uint8Array(await main.arrayBuffer());
  if (bytes.byteLength === 0) throw new Error(`${main.name} is empty`);
  const find = (path: string) => others.get(path) ?? others.get(pathFileName(path));
  const missing = externalBuffers(bytes).filter((b) => !find(b.path));
  if (missing.length > 0) {
    const names = missing.map((b) => b.path).join(", ");
    throw new Error(`${main.name} needs ${names}: pick or drop it together with the .gltf`);
  }
  const resolve = find;
  // Throws the core's readable message, "model has no triangles" included.
  return { surface: Surface.fromBytes(bytes, { ...limits, resolve }), name: main.name };
}
