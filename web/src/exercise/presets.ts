// Bleeds a clinician names instead of raw numbers: the core's presets (capillary ooze,
// venous, arterial pulsing: rate, pulsation and clotting; the groove's width follows from
// the rate through the thin-film model). The cut's length scales the rate: a longer
// incision opens more vessels.
import { flowPresets, type BleedType, type FlowOptions } from "../core/stream.js";

export type { BleedType } from "../core/stream.js";

/** The named bleeds, in the order a panel lists them (the core's names). */
export const BLEED_TYPES: readonly BleedType[] = ["capillary", "venous", "arterial-pulsatile"];

/** A click (no drag) is a cut of this length; its rate is the preset's (or the panel's). */
export const REFERENCE_CUT_MM = 10;
/** A drag's length counts between these (a 1 mm drag is still a cut, a huge one is capped). */
export const MIN_CUT_MM = 2;
export const MAX_CUT_MM = 40;

export function isBleedType(value: unknown): value is BleedType {
  return typeof value === "string" && (BLEED_TYPES as readonly string[]).includes(value);
}

/** The preset's label ("capillary ooze"). */
export function bleedLabel(type: BleedType): string {
  return flowPresets()[type].label;
}

/** The preset's rate, mL/min. */
export function presetRate(type: BleedType): number {
  return flowPresets()[type].rate;
}

/**
 * The flow of a cut of type `type`: `baseRate` (mL/min, default the preset's) for a cut of
 * REFERENCE_CUT_MM, scaled by the cut's length `lengthMm` (default: a click).
 */
export function flowFor(type: BleedType, lengthMm = REFERENCE_CUT_MM, baseRate?: number): Required<FlowOptions> {
  const { rate, pulse, heartRate, clotHalfLife } = flowPresets()[type];
  const length = Math.min(Math.max(lengthMm, MIN_CUT_MM), MAX_CUT_MM);
  return { rate: roundRate(((baseRate ?? rate) * length) / REFERENCE_CUT_MM), pulse, heartRate, clotHalfLife };
}

/** Rates to 0.01 mL/min: what the log and the panel show is what the core gets. */
function roundRate(rate: number): number {
  return Math.round(rate * 100) / 100;
}
