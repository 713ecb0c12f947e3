// A static file server on 127.0.0.1 for the host project, as a host would deploy it: every
// response carries a strict Content-Security-Policy; an HTML page's inline scripts (its
// import map) are allowed by their sha256 hashes, nothing else inline. Records each request.
import { createHash } from "node:crypto";
import { createServer, type Server } from "node:http";
import { readFile, stat } from "node:fs/promises";
import { extname, join, normalize, sep } from "node:path";

export const CSP = "default-src 'self'; script-src 'self' 'wasm-unsafe-eval'; style-src 'self'";

const TYPES: Record<string, string> = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript",
  ".mjs": "text/javascript",
  ".css": "text/css",
  ".wasm": "application/wasm",
  ".glb": "model/gltf-binary",
  ".gltf": "model/gltf+json",
  ".obj": "text/plain",
  ".json": "application/json",
};

/** The policy for a page: CSP, with 'sha256-…' for each of its inline <script> bodies. */
export function policyFor(html: string): string {
  const hashes = [...html.matchAll(/<script(?![^>]*\bsrc=)[^>]*>([\s\S]*?)<\/script>/g)].map(
    (m) => `'sha256-${createHash("sha256").update(m[1]).digest("base64")}'`,
  );
  return hashes.length === 0 ? CSP : CSP.replace("script-src 'self'", `script-src 'self' ${hashes.join(" ")}`);
}

export interface StaticServer {
  url: string;
  requests: { path: string; status: number }[];
  close(): Promise<void>;
}

/** Serves `root` on 127.0.0.1; with `csp: false` (the demo site, which is not made for a strict policy) no policy is sent. */
export async function serve(root: string, { csp = true } = {}): Promise<StaticServer> {
  const requests: StaticServer["requests"] = [];
  const server: Server = createServer(async (req, res) => {
    const path = decodeURIComponent(new URL(req.url ?? "/", "http://x").pathname);
    if (path === "/favicon.ico") {
      res.writeHead(204, { "content-security-policy": CSP }).end(); // no icon, and no 404 for it
      requests.push({ path, status: 204 });
      return;
    }
    const file = normalize(join(root, path));
    let status = 200;
    try {
      if (!file.startsWith(root + sep) || !(await stat(file)).isFile()) throw new Error("not a file");
      const body = await readFile(file);
      const type = TYPES[extname(file)] ?? "application/octet-stream";
      const policy = type.startsWith("text/html") ? policyFor(body.toString("utf8")) : CSP;
      const headers = { "content-type": type, "content-length": body.byteLength };
      res.writeHead(200, csp ? { ...headers, "content-security-policy": policy } : headers);
      res.end(body);
    } catch {
      status = 404;
      res.writeHead(404, { "content-type": "text/plain", "content-security-policy": CSP });
      res.end("not found");
    }
    requests.push({ path, status });
  });
  await new Promise<void>((resolve) => server.listen(0, "127.0.0.1", resolve));
  const address = server.address();
  const port = typeof address === "object" && address ? address.port : 0;
  return {
    url: `http://127.0.0.1:${port}/`,
    requests,
    close: () => new Promise((resolve) => server.close(() => resolve())),
  };
}
