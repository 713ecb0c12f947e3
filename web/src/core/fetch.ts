import { Surface, type SurfaceOptions } from "./surface.js";

/**
 * Loads a model by URL in the browser. A `.gltf` with external buffers has them
 * fetched first (relative to the model), since the WASM loader is synchronous.
 */
export async function fetchSurface(url: string | URL, options: SurfaceOptions = {}): Promise<Surface> {
  const base = new URL(url, globalThis.location?.href);
  const bytes = await fetchBytes(base);
  const buffers = await fetchExternalBuffers(bytes, base);
  return Surface.fromBytes(bytes, { ...options, resolve: (uri) => buffers.get(uri) ?? options.resolve?.(uri) });
}

async function fetchBytes(url: URL): Promise<Uint8Array> {
  const response = await fetch(url);
  if (!response.ok) throw new Error(`could not fetch ${url.href}: HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

/** External buffer URIs of a glTF JSON file (none for GLB, STL, OBJ). */
export function externalBufferUris(bytes: Uint8Array): string[] {
  const text = new TextDecoder().decode(bytes);
  if (!text.trimStart().startsWith("{")) return [];
  try {
    const json = JSON.parse(text) as { buffers?: { uri?: string }[] };
    return (json.buffers ?? []).map((b) => b.uri).filter((u): u is string => !!u && !u.startsWith("data:"));
  } catch {
    return []; // the WASM loader reports bad JSON with a proper message
  }
}

async function fetchExternalBuffers(bytes: Uint8Array, base: URL): Promise<Map<string, Uint8Array>> {
  const uris = externalBufferUris(bytes);
  const entries = await Promise.all(uris.map(async (uri) => [uri, await fetchBytes(new URL(uri, base))] as const));
  return new Map(entries);
}
