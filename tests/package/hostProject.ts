// The host project the package tests use, made at test time in a temp folder outside the
// repository: the packed tarball installed by npm (with three, from npm's cache), the host's
// own files from tests/package/host/, two models, and its vite app built by our vite.
import { spawnSync } from "node:child_process";
import { cpSync, mkdirSync, mkdtempSync, readFileSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import { join } from "node:path";
import { fileURLToPath } from "node:url";
import { corpusPath } from "../corpus.js";

export const ROOT = fileURLToPath(new URL("../..", import.meta.url));
const FILES = fileURLToPath(new URL("host/", import.meta.url));

/** Runs a command to completion; throws with its output when it fails. */
export function sh(cmd: string, args: string[], cwd: string): string {
  const result = spawnSync(cmd, args, { cwd, encoding: "utf8", timeout: 300_000 });
  if (result.status !== 0) {
    throw new Error(
      `${cmd} ${args.join(" ")} (in ${cwd}) failed: ${result.error?.message ?? ""}\n${result.stdout}\n${result.stderr}`,
    );
  }
  return result.stdout;
}

/** `npm pack` of the repository into `dir`; the tarball's path. */
export function pack(dir: string): string {
  const out = JSON.parse(sh("npm", ["pack", "--json", "--pack-destination", dir], ROOT)) as { filename: string }[];
  return join(dir, out[0].filename);
}

/** Makes and installs the host project; returns its folder. */
export function makeHost(): string {
  const dir = mkdtempSync(join(tmpdir(), "bloodstream-host-"));
  const tarball = pack(dir);
  const host = join(dir, "host");
  cpSync(FILES, host, { recursive: true });
  mkdirSync(join(host, "models"));
  cpSync(join(ROOT, "public", "organ.glb"), join(host, "models", "organ.glb"));
  cpSync(corpusPath("organs/sofa/share/mesh/liver-smooth.obj"), join(host, "models", "liver-smooth.obj"));
  // The versions we build and test with, from our own package.json (npm's cache has them).
  const ours = JSON.parse(readFileSync(join(ROOT, "package.json"), "utf8")).devDependencies;
  const manifest = {
    name: "bloodstream-host",
    private: true,
    type: "module",
    dependencies: { bloodstream: `file:${tarball}`, three: ours.three },
    devDependencies: { "@types/three": ours["@types/three"], "@types/node": ours["@types/node"] },
  };
  writeFileSync(join(host, "package.json"), JSON.stringify(manifest, null, 2));
  sh("npm", ["install", "--prefer-offline", "--no-audit", "--no-fund"], host);
  return host;
}

/** Builds the host's vite app (host/app/dist) with our vite. */
export function buildHostApp(host: string): void {
  sh(process.execPath, [join(ROOT, "node_modules", "vite", "bin", "vite.js"), "build"], host);
}
