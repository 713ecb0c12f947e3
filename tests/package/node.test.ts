// The packed package from the outside: what the tarball holds, node importing it by name,
// its CLI, and its TypeScript declarations in a host's code.
import { describe, expect, inject, it } from "vitest";
import { join } from "node:path";
import { readFileSync } from "node:fs";
import { ROOT, sh } from "./hostProject.js";

const TSC = join(ROOT, "node_modules", "typescript", "bin", "tsc");

describe("the npm package", () => {
  it("ships the built JS, .d.ts, .wasm, the prebuilt element and the CLI, and no sources, tests or fixtures", () => {
    const [listing] = JSON.parse(sh("npm", ["pack", "--dry-run", "--json"], ROOT)) as { files: { path: string }[] }[];
    const files = listing.files.map((f) => f.path);
    for (const wanted of [
      "package.json",
      "README.md",
      "dist/core/index.js",
      "dist/core/index.d.ts",
      "dist/core/node.js",
      "dist/core/node.d.ts",
      "dist/render/index.js",
      "dist/render/index.d.ts",
      "dist/element/index.js",
      "dist/element/index.d.ts",
      "dist/wasm/pkg/bloodstream_core.js",
      "dist/wasm/pkg/bloodstream_core_bg.wasm",
      "dist/bloodstream-organ.js",
      "dist/bloodstream_core_bg.wasm",
      "dist/cli/bin.js",
    ]) {
      expect(files).toContain(wanted);
    }
    const unwanted = files.filter((f) => /^(wasm-core|tests|web|public|dist\/site|node_modules)\//.test(f));
    expect(unwanted).toEqual([]);
    expect(files.filter((f) => /\.(rs|ts)$/.test(f) && !f.endsWith(".d.ts"))).toEqual([]);
    expect(files.length).toBeGreaterThan(40);
  });

  it("never builds itself when installed (no install-time scripts)", () => {
    const manifest = JSON.parse(
      readFileSync(join(inject("host"), "node_modules", "bloodstream", "package.json"), "utf8"),
    );
    const lifecycle = ["preinstall", "install", "postinstall", "prepare", "prepack"];
    expect(Object.keys(manifest.scripts ?? {}).filter((s) => lifecycle.includes(s))).toEqual([]);
    expect(manifest.peerDependencies.three).toMatch(/^>=0\.\d+\.0 <0\.\d+\.0$/);
    expect(manifest.dependencies ?? {}).toEqual({});
  });

  it("is imported by name in node and traces a model with its units guessed", () => {
    const out = JSON.parse(sh(process.execPath, ["trace.mjs"], inject("host")));
    console.log("node trace", out);
    expect(out.units).toBe("cm"); // the SOFA liver is 6.4 units across: centimetres
    expect(out.triangles).toBe(4384);
    expect(out.points).toBeGreaterThan(2);
    expect(out.length).toBeGreaterThan(0.005);
    expect(out.length).toBeLessThan(0.2);
    expect(out.time).toBeGreaterThan(0);
    expect(["minimum", "flat", "boundary", "overhang"]).toContain(out.stop);
  });

  it("runs its CLI from the install (npx bloodstream)", () => {
    const info = JSON.parse(sh("npx", ["--no-install", "bloodstream", "info", "models/organ.glb"], inject("host")));
    expect(info).toMatchObject({ triangles: 30726, units: "m", boundaryEdges: 0 });
  });

  it("type-checks a host's browser code and node code against its declarations", () => {
    const host = inject("host");
    sh(process.execPath, [TSC, "-p", "tsconfig.json"], host);
    sh(process.execPath, [TSC, "-p", "tsconfig.node.json"], host);
  });
});
