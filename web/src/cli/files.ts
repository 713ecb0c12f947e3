// What the CLI reads: the FILE it is given (a regular file, at most --max-bytes),
// and a .gltf's external buffers, only inside FILE's folder (links that lead out
// are refused), each a regular file read no further than its declared byteLength.
import { closeSync, openSync, readSync, realpathSync, statSync, type Stats } from "node:fs";
import { dirname, join, sep } from "node:path";
import { bloodstreamError } from "../core/errors.js";

function stat(path: string, what: string): Stats | undefined {
  try {
    return statSync(path);
  } catch (error) {
    const code = (error as NodeJS.ErrnoException).code;
    if (code === "ENOENT") return undefined;
    throw bloodstreamError("io", `cannot read ${what}: ${code ?? "stat failed"}`);
  }
}

/** The first `length` bytes of a regular file (it is opened once its kind is known). */
function readPrefix(path: string, length: number): Uint8Array {
  const bytes = new Uint8Array(length);
  const fd = openSync(path, "r");
  try {
    let at = 0;
    while (at < length) {
      const read = readSync(fd, bytes, at, length - at, at);
      if (read === 0) break;
      at += read;
    }
    return at === length ? bytes : bytes.subarray(0, at);
  } finally {
    closeSync(fd);
  }
}

/** The model FILE, refused when it is not a regular file or larger than `maxBytes`. */
export function readModel(file: string, maxBytes: number): Uint8Array {
  const info = stat(file, file);
  if (!info) throw bloodstreamError("io", `cannot read ${file}: ENOENT`);
  if (!info.isFile()) throw bloodstreamError("io", `${file} is not a regular file (a folder, FIFO or device)`);
  if (info.size > maxBytes) {
    throw bloodstreamError("limit", `${file} has ${info.size} bytes, more than --max-bytes (${maxBytes})`);
  }
  return readPrefix(file, info.size);
}

/**
 * An external buffer of `file`: `path` comes from the core, decoded and free of
 * `..` and absolute parts; links are resolved and must stay in the folder too.
 * Undefined when there is no such file (the core says "not provided").
 */
export function readSibling(file: string, path: string, byteLength: number): Uint8Array | undefined {
  const folder = realpathSync(dirname(file));
  const target = join(folder, ...path.split("/"));
  if (!stat(target, path)) return undefined;
  const real = realpathSync(target);
  if (!real.startsWith(folder + sep)) throw new Error(`it leads outside the model's folder (to ${real})`);
  const info = statSync(real);
  if (!info.isFile()) throw new Error("it is not a regular file");
  if (info.size < byteLength) throw new Error(`it has ${info.size} bytes, less than its byteLength ${byteLength}`);
  return readPrefix(real, byteLength);
}
