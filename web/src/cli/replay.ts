// `bloodstream simulate MODEL --script LOG.jsonl`: an exercise log (the demo's download,
// web/src/exercise/log.ts) replayed with the core (web/src/exercise/replay.ts makes the
// same calls in the same order), its totals compared with those the log's "end" line
// recorded. The replay is deterministic, so they agree to the last bit; the comparison
// allows a part in 10⁹ of the blood lost, and fails loudly past it.
import type { Surface, SurfaceOptions } from "../core/node.js";
import { parseLog, type Totals } from "../exercise/log.js";
import { replayLog, type LogReplay } from "../exercise/replay.js";

/** The replayed totals differ from the logged ones (exit 1, not a usage error). */
export class ReplayMismatch extends Error {}

/** The first non-blank line is a log's "start" line. */
export function isExerciseLog(text: string): boolean {
  const first = text.split("\n").find((l) => l.trim() !== "");
  try {
    const value = JSON.parse(first ?? "");
    return typeof value === "object" && value !== null && value.tool === "start";
  } catch {
    return false;
  }
}

/** Replays the log on the surface `load` makes for it; throws a ReplayMismatch when its totals differ from the logged. */
export function replayExerciseLog(
  text: string,
  load: (recorded: { modelSha256?: string; units?: SurfaceOptions["units"] }) => Surface,
): LogReplay & { matches: boolean | null } {
  const lines = parseLog(text);
  const start = lines[0] as { modelSha256?: string; units?: SurfaceOptions["units"] };
  const surface = load({ modelSha256: start.modelSha256, units: start.units });
  try {
    const replay = replayLog(surface, lines);
    const differs = replay.logged ? differences(replay.totals, replay.logged) : [];
    if (differs.length > 0) throw new ReplayMismatch(`the replay differs from the log: ${differs.join("; ")}`);
    return { ...replay, matches: replay.logged ? true : null };
  } finally {
    surface.free();
  }
}

const VOLUMES = ["lostMl", "suctionedMl", "gauzeMl", "suctionSeconds"] as const;

/** Each total that differs, as "name replayed vs logged". */
function differences(replayed: Totals, logged: Totals): string[] {
  const tolerance = 1e-9 * Math.max(1, Math.abs(logged.lostMl));
  const out = VOLUMES.filter((k) => !(Math.abs(replayed[k] - logged[k]) <= tolerance)).map(
    (k) => `${k} ${replayed[k]} vs ${logged[k]}`,
  );
  const tools = new Set([...Object.keys(replayed.actions), ...Object.keys(logged.actions ?? {})]);
  for (const t of tools) {
    const [a, b] = [replayed.actions[t] ?? 0, logged.actions?.[t] ?? 0];
    if (a !== b) out.push(`${t} actions ${a} vs ${b}`);
  }
  return out;
}
