// BleedingView's options: what each one means and its default. Lengths are model units
// (meters unless `unitsPerMeter` says otherwise); the defaults given in meters follow it.
import type { Material } from "three";
import type { Surface } from "../core/surface.js";

export interface BleedingViewOptions {
  /** Lets pools hug the tissue (their balls are put on the closest surface point). */
  surface?: Surface | null;
  /** Model units per meter (default 1; 1000 for a model in millimetres): scales the defaults below given in meters and the drops' fall. */
  unitsPerMeter?: number;
  /** Groove ball radius r, meters: give the Bleeding's own `ballRadius` (core default 0.002). */
  ballRadius?: number;
  /** Nominal groove ball spacing, meters (the Bleeding's; default r/4). Weights use the actual spacing. */
  ballSpacing?: number;
  /** Marching-cubes resolution per world size: field cells per ball radius (default 3.5). */
  cellsPerRadius?: number;
  /** Field samples per tile edge (default 24: a tile draws 21 cells, 6 radii at 3.5 cells/r). */
  tileCells?: number;
  /** Ball centres sit this fraction of the groove's height above the surface along its normal (default 0.35). */
  normalOffset?: number;
  /** Groove height / width: < 1 squashes the tube along the normal into a flatter rivulet (default 0.7). */
  flatten?: number;
  /** Front droplet radius / r when the core does not give one (default 1.6). */
  dropletScale?: number;
  /** How much the droplet elongates at `referenceSpeed` (default 0.9: 1.9× as long). */
  elongation?: number;
  /** Speed (m/s) of full elongation (default 0.04, the core's c1). */
  referenceSpeed?: number;
  /** Wobble of the droplet's size and stretch, fraction (default 0.06). */
  wobble?: number;
  /** m³/s of blood still coming out of each cut once its front stopped (default 2e-8, 0.02 mL/s). */
  bleedRate?: number;
  /** Pools stop growing at this radius, meters (default 6·r). */
  poolMaxRadius?: number;
  /** Volume of one drop that drips off a mesh boundary, m³ (default: a sphere of radius 1.5·r). */
  dropVolume?: number;
  /** Drops fade out after falling this far, meters (default 0.08). */
  dropFall?: number;
  /** Draw a dark slit where each cut is (default true). */
  woundMarks?: boolean;
  /** Material of the blood (default: createBloodMaterial(); a given one is not disposed). */
  material?: Material;
  /** Step the bleeding in `update(dt)` (default true; false if you step it yourself). */
  stepBleeding?: boolean;
  /** Longest step per update, seconds (default 1/20): slow frames slow the blood, never jump it. */
  maxStep?: number;
}

/** Every option but the surface and the material, defaults filled in. */
export type ResolvedViewOptions = Required<Omit<BleedingViewOptions, "surface" | "material">>;

export function resolveViewOptions(options: BleedingViewOptions): ResolvedViewOptions {
  const u = options.unitsPerMeter ?? 1;
  const r = options.ballRadius ?? 0.002 * u;
  return {
    unitsPerMeter: u,
    ballRadius: r,
    ballSpacing: options.ballSpacing ?? r / 4,
    cellsPerRadius: options.cellsPerRadius ?? 3.5,
    tileCells: options.tileCells ?? 24,
    normalOffset: options.normalOffset ?? 0.35,
    flatten: Math.min(1, Math.max(0.2, options.flatten ?? 0.7)),
    dropletScale: options.dropletScale ?? 1.6,
    elongation: options.elongation ?? 0.9,
    referenceSpeed: options.referenceSpeed ?? 0.04 * u,
    wobble: options.wobble ?? 0.06,
    bleedRate: options.bleedRate ?? 2e-8 * u ** 3,
    poolMaxRadius: options.poolMaxRadius ?? 6 * r,
    dropVolume: options.dropVolume ?? (4 / 3) * Math.PI * (1.5 * r) ** 3,
    dropFall: options.dropFall ?? 0.08 * u,
    woundMarks: options.woundMarks ?? true,
    stepBleeding: options.stepBleeding ?? true,
    maxStep: options.maxStep ?? 1 / 20,
  };
}
