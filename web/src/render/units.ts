// Model units. The core and BleedingView take lengths in the model's own units and their
// defaults are meters (glTF's unit). CT-derived organs often come in millimetres (an STL
// 180 units across): read as meters, 2 mm balls and 4 cm/s would be a thousandth of the
// organ. No organ is 5 m across, so a larger model is taken to be in millimetres.
import { defaultBleedingOptions, type BleedingOptions } from "../core/stream.js";
import type { Vec3 } from "../core/types.js";

/** No organ is this many meters across. */
export const MAX_ORGAN_METERS = 5;

/** Model units per meter: 1000 (millimetres) when the box's diagonal is over 5 units, else 1 (meters). */
export function unitsPerMeter(bbox: { min: Vec3; max: Vec3 }): number {
  const { min, max } = bbox;
  const diagonal = Math.hypot(max[0] - min[0], max[1] - min[1], max[2] - min[2]);
  return diagonal > MAX_ORGAN_METERS ? 1000 : 1;
}

/** Bleeding options given in meters and m/s, for a model of `u` units per meter. */
export function bleedingOptionsIn(u: number, options: BleedingOptions): BleedingOptions {
  if (u === 1) return options;
  const scaled = (value: number | undefined) => (value === undefined ? undefined : value * u);
  const defaults = defaultBleedingOptions(); // in meters: scaled too when left out
  return {
    ...options,
    c1: (options.c1 ?? defaults.c1) * u,
    ballRadius: (options.ballRadius ?? defaults.ballRadius) * u,
    ballSpacing: scaled(options.ballSpacing),
    dropletRadius: scaled(options.dropletRadius),
  };
}
