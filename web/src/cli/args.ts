// Command-line parsing. Values may start with "-" (`--at -0.7,0.2,0.1`), which
// util.parseArgs alone rejects, so options are taken as `--name value` or `--name=value`.

export class UsageError extends Error {}

export interface ParsedArgs {
  command: string | undefined;
  positionals: string[];
  options: Map<string, string>;
}

export function parseArgs(argv: string[], known: ReadonlySet<string>, flags: ReadonlySet<string>): ParsedArgs {
  const positionals: string[] = [];
  const options = new Map<string, string>();
  for (let i = 0; i < argv.length; i++) {
    const arg = argv[i];
    if (!arg.startsWith("--") || arg === "--") {
      positionals.push(arg);
      continue;
    }
    const [name, inline] = splitOption(arg.slice(2));
    if (!known.has(name) && !flags.has(name)) throw new UsageError(`unknown option --${name}`);
    if (flags.has(name)) {
      options.set(name, "true");
      continue;
    }
    const value = inline ?? argv[++i];
    if (value === undefined) throw new UsageError(`--${name} needs a value`);
    options.set(name, value);
  }
  return { command: positionals[0], positionals: positionals.slice(1), options };
}

function splitOption(body: string): [string, string | undefined] {
  const eq = body.indexOf("=");
  return eq < 0 ? [body, undefined] : [body.slice(0, eq), body.slice(eq + 1)];
}

export function parseNumber(name: string, text: string): number {
  const value = Number(text);
  if (text.trim() === "" || !Number.isFinite(value)) throw new UsageError(`--${name} must be a number, got "${text}"`);
  return value;
}

export function parseVec3(name: string, text: string): [number, number, number] {
  const parts = text.split(",");
  if (parts.length !== 3) throw new UsageError(`--${name} must be X,Y,Z (three numbers), got "${text}"`);
  const [x, y, z] = parts.map((p) => parseNumber(name, p));
  return [x, y, z];
}
