// fetchSurface in Chromium: external buffers are fetched by the path the core
// decoded (once), encoded back into the URL; URIs that leave the model's folder
// are refused before any request; oversized bodies are refused.
import { afterAll, beforeAll, describe, expect, inject, it } from "vitest";
import { launch, type Browser } from "./browser.js";
import { externalGltfText as gltf, triangleBuffer as triangle } from "../fixtures.js";

const triangleBuffer = () => Buffer.from(triangle());

let browser: Browser;
const requested: string[] = [];

/** Files the fake server holds, by URL path. */
const FILES: Record<string, string | Buffer> = {
  "/fixtures/models/space.gltf": gltf("my%20model.bin"),
  "/fixtures/models/my%20model.bin": triangleBuffer(),
  "/fixtures/models/percent.gltf": gltf("100%25.bin"),
  "/fixtures/models/100%25.bin": triangleBuffer(),
  "/fixtures/models/escape.gltf": gltf("%2e%2e/secret.bin"),
  "/fixtures/models/absolute.gltf": gltf("/fixtures/secret.bin"),
  "/fixtures/secret.bin": triangleBuffer(),
  "/fixtures/models/huge.glb": Buffer.alloc(4096),
};

beforeAll(async () => {
  browser = await launch();
  await browser.page.route("**/fixtures/**", (route) => {
    const path = new URL(route.request().url()).pathname;
    requested.push(path);
    const body = FILES[path];
    return body === undefined ? route.fulfill({ status: 404, body: "" }) : route.fulfill({ status: 200, body });
  });
  await browser.page.goto(`${inject("baseUrl")}element.html`);
});

afterAll(async () => {
  await browser?.close();
});

/**
 * Runs fetchSurface in the page: the triangle count, or the error's kind and
 * message. A string, so that vitest does not rewrite its dynamic import.
 */
function fetchInPage(url: string, maxBytes?: number): Promise<{ triangles?: number; kind?: string; message?: string }> {
  const options = JSON.stringify(maxBytes ? { maxBytes } : {});
  return browser.page.evaluate(`(async () => {
    const core = await import("/src/core/index.ts");
    await core.initCore();
    try {
      const surface = await core.fetchSurface(${JSON.stringify(url)}, ${options});
      const triangles = surface.info().triangles;
      surface.free();
      return { triangles };
    } catch (e) {
      return { kind: e.kind, message: e.message };
    }
  })()`);
}

describe("fetchSurface in the browser", () => {
  it("fetches buffers whose names are percent-encoded, decoded once", async () => {
    expect(await fetchInPage("/fixtures/models/space.gltf")).toEqual({ triangles: 1 });
    expect(await fetchInPage("/fixtures/models/percent.gltf")).toEqual({ triangles: 1 });
    expect(requested).toContain("/fixtures/models/my%20model.bin");
    expect(requested).toContain("/fixtures/models/100%25.bin");
  });

  it("refuses buffers outside the model's folder without requesting them", async () => {
    for (const model of ["escape", "absolute"]) {
      const result = await fetchInPage(`/fixtures/models/${model}.gltf`);
      expect(result).toMatchObject({ kind: "invalid" });
      expect(result.message).toMatch(/which is not read/);
    }
    expect(requested).not.toContain("/fixtures/secret.bin");
  });

  it("hands the model file's bytes to onBytes from the worker, fetching the file once", async () => {
    const model = "/fixtures/models/space.gltf";
    const before = requested.filter((p) => p === model).length;
    const heard = (await browser.page.evaluate(`(async () => {
      const core = await import("/src/core/index.ts");
      await core.initCore();
      let bytes = null;
      const phases = new Set();
      const surface = await core.fetchSurface(${JSON.stringify(model)}, {
        onBytes: (b) => (bytes = b),
        onProgress: (p) => phases.add(p.phase),
      });
      surface.free();
      return { text: bytes && new TextDecoder().decode(bytes), phases: [...phases] };
    })()`)) as { text: string | null; phases: string[] };
    expect(heard.text).toBe(FILES[model]);
    // Adopted on the page: built in the worker, which handed the bytes back.
    expect(heard.phases).toContain("adopt");
    expect(requested.filter((p) => p === model).length - before).toBe(1);
  });

  it("refuses a model larger than maxBytes", async () => {
    const result = await fetchInPage("/fixtures/models/huge.glb", 1000);
    expect(result).toMatchObject({ kind: "limit" });
  });
});
