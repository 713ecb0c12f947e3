// Models from the file picker or a drop: one .glb/.gltf/.stl/.obj, plus any .bin (or
// other) files a .gltf names as external buffers, matched by file name.
import { Surface } from "../core/surface.js";
import { externalBufferUris } from "../core/fetch.js";

const MODEL = /\.(glb|gltf|stl|obj)$/i;

export interface LoadedModel {
  surface: Surface;
  name: string;
}

/** Last path segment of a URI, percent-decoded: "textures/../liver%20a.bin" → "liver a.bin". */
export function uriFileName(uri: string): string {
  let name = uri.split(/[\\/]/).pop() ?? uri;
  try {
    name = decodeURIComponent(name);
  } catch {
    // keep it as written
  }
  return name;
}

/** Builds a surface from dropped/picked files. Throws a readable Error (the previous organ stays). */
export async function surfaceFromFiles(files: readonly File[]): Promise<LoadedModel> {
  if (files.length === 0) throw new Error("no file given");
  const models = files.filter((f) => MODEL.test(f.name));
  if (models.length === 0) {
    throw new Error(`${files.map((f) => f.name).join(", ")}: not a model (use .glb, .gltf, .stl or .obj)`);
  }
  const main = models[0];
  const others = new Map<string, Uint8Array>();
  for (const f of files) if (f !== main) others.set(f.name, new Uint8Array(await f.arrayBuffer()));
  const bytes = new Uint8Array(await main.arrayBuffer());
  if (bytes.byteLength === 0) throw new Error(`${main.name} is empty`);
  const missing = externalBufferUris(bytes).filter((uri) => !others.has(uri) && !others.has(uriFileName(uri)));
  if (missing.length > 0) {
    throw new Error(`${main.name} needs ${missing.join(", ")}: pick or drop it together with the .gltf`);
  }
  const resolve = (uri: string) => others.get(uri) ?? others.get(uriFileName(uri));
  // Throws the core's readable message, "model has no triangles" included.
  return { surface: Surface.fromBytes(bytes, { resolve }), name: main.name };
}
