// The third-party models in ../shared/corpus (beside the repository, never copied in).
import { existsSync, readFileSync } from "node:fs";
import { fileURLToPath } from "node:url";
import { join } from "node:path";

export const CORPUS = fileURLToPath(new URL("../../shared/corpus/", import.meta.url));

export function corpusPath(relative: string): string {
  const path = join(CORPUS, relative);
  if (!existsSync(path)) throw new Error(`test corpus file missing: ${path} (shared/ must sit beside the repo)`);
  return path;
}

export function corpusBytes(relative: string): Uint8Array {
  return readFileSync(corpusPath(relative));
}
