// A logged exercise replayed headless: the same core calls in the same order on the same
// model (see log.ts), so the blood comes out the same, bit for bit. The CLI's
// `bloodstream simulate MODEL --script LOG.jsonl` runs this; tests compare its totals with
// the log's "end" line.
import { Bleeding, type BleedingOptions, type Ledger } from "../core/stream.js";
import type { Surface } from "../core/surface.js";
import type { Vec3 } from "../core/types.js";
import { bloodLost, GRAVITY_EPSILON2, LogError, type LogLine, type Totals } from "./log.js";

export interface LogReplay {
  /** The totals the replay adds up (the same fields as the log's "end" line). */
  totals: Totals;
  /** Every layer's ledger added up, mL. */
  ledger: Ledger;
  /** Exercise seconds replayed. */
  time: number;
  /** The "end" line's totals, if the log has one: what the demo measured. */
  logged: Totals | null;
}

/** One layer: its Bleeding and the gravity it last took (as its BleedingView keeps it). */
interface Layer {
  bleeding: Bleeding;
  down: Vec3;
}

/** Replays `lines` (from `parseLog`) on `surface`; the Bleedings are freed before it returns. */
export function replayLog(surface: Surface, lines: readonly LogLine[]): LogReplay {
  const layers: Layer[] = [];
  const totals: Totals = { lostMl: 0, suctionedMl: 0, gauzeMl: 0, suctionSeconds: 0, actions: {} };
  const count = (tool: string) => (totals.actions[tool] = (totals.actions[tool] ?? 0) + 1);
  let down: Vec3 = [0, -1, 0];
  let time = 0;
  let logged: Totals | null = null;
  let version = 1;
  const layer = (i: number, where: string): Layer => {
    const l = layers[i];
    if (!l) throw new LogError(`${where}: layer ${i} was never made`);
    return l;
  };
  const follow = (l: Layer) => {
    const [x, y, z] = down;
    const d = l.down;
    if ((x - d[0]) ** 2 + (y - d[1]) ** 2 + (z - d[2]) ** 2 < GRAVITY_EPSILON2) return;
    l.down = down;
    l.bleeding.setGravity(down);
  };
  try {
    lines.forEach((line, i) => {
      const where = `log line ${i + 1} (${line.tool})`;
      switch (line.tool) {
        case "start":
          version = line.version;
          return;
        case "end":
          logged = line.totals;
          return;
        case "layer": {
          if (line.layer !== layers.length)
            throw new LogError(`${where}: layer ${line.layer}, expected ${layers.length}`);
          const bleeding = new Bleeding(surface, line.options as BleedingOptions);
          layers.push({ bleeding, down: unit(bleeding.options.gravity) });
          return;
        }
        case "step":
          for (const dt of line.dt) {
            for (const l of layers) {
              follow(l);
              if (dt > 0) l.bleeding.step(dt);
            }
            time += dt;
          }
          return;
        case "gravity":
          down = line.gravity;
          return;
        case "cut": {
          const l = layer(line.layer, where);
          follow(l);
          const id = l.bleeding.addSource(line.position, line.flow);
          if (id !== line.source) throw new LogError(`${where}: the cut got stream ${id}, the log says ${line.source}`);
          count("cut");
          return;
        }
        case "suction":
        case "gauze": {
          const l = layer(line.layer, where);
          const taken =
            line.tool === "suction"
              ? l.bleeding.suction(line.position, line.radius, line.maxMl).total
              : l.bleeding.blot(line.position, line.radius, line.capacityMl).total;
          if (line.tool === "suction") {
            totals.suctionedMl += taken;
            // Held suction works every step: its time is the step after it (one line per layer).
            if (line.layer === 0) totals.suctionSeconds += nextStep(lines, i);
          } else {
            totals.gauzeMl += taken;
          }
          return;
        }
        case "hold":
          count(line.held);
          return;
        case "lift":
          return;
        case "press":
          layer(line.layer, where).bleeding.press(line.source, line.factor);
          count("pressure");
          return;
        case "release":
          layer(line.layer, where).bleeding.release(line.source);
          return;
        case "clip":
          layer(line.layer, where).bleeding.clip(line.source);
          count("clip");
          return;
        case "cautery":
          layer(line.layer, where).bleeding.cauterize(line.source);
          count("cautery");
          return;
        case "remove":
          layer(line.layer, where).bleeding.removeSource(line.source);
          count("remove");
          return;
      }
    });
    const ledger = sumLedgers(layers.map((l) => l.bleeding.ledger()));
    totals.lostMl = bloodLost(ledger, version);
    return { totals, ledger, time, logged };
  } finally {
    for (const l of layers) l.bleeding.free();
  }
}

/** The first dt of the step line after line `i`: the step a held tool worked for. */
function nextStep(lines: readonly LogLine[], i: number): number {
  for (let k = i + 1; k < lines.length; k++) {
    const l = lines[k];
    if (l.tool === "step") return l.dt[0] ?? 0;
  }
  return 0;
}

/** The layers' ledgers added up, field by field. */
export function sumLedgers(ledgers: readonly Ledger[]): Ledger {
  const sum: Record<string, number> = {};
  for (const l of ledgers) for (const [k, v] of Object.entries(l)) sum[k] = (sum[k] ?? 0) + (v as number);
  return sum as unknown as Ledger;
}

/** `v` normalized as three.js does (x · 1/|v|), so the replay's gravity matches the view's to the bit. */
function unit(v: Vec3): Vec3 {
  const s = 1 / (Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) || 1);
  return [v[0] * s, v[1] * s, v[2] * s];
}
