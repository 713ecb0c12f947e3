// Baseline for the frame bench (issue 9): the tile strategy as it was before the sparse
// rewrite, kept verbatim (imports adjusted) so the bench can run both side by side.
// BleedingView's options: what each one means and its default. Everything is in meters and
// seconds. The blood's sizes are not options here: the view reads the ball radius, ball
// spacing, droplet radius and c1 from the Bleeding it draws (one source for each setting).
import type { Material } from "three";
import type { BleedingOptions } from "../../../web/src/core/stream.js";
import type { Surface, SurfaceLimits } from "../../../web/src/core/surface.js";
import type { Vec3 } from "../../../web/src/core/types.js";

export interface BleedingViewOptions {
  /** Lets pools hug the tissue (their balls are put on the closest surface point). */
  surface?: Surface | null;
  /** World direction of gravity (default [0, -1, 0]); the view turns it into its own frame every update. */
  gravity?: Vec3;
  /** Marching-cubes resolution: field cells per ball radius (default 3.5). */
  cellsPerRadius?: number;
  /** Field samples per tile edge (default 24: a tile draws 21 cells, 6 radii at 3.5 cells/r). */
  tileCells?: number;
  /** Ball centres sit this fraction of the groove's height above the surface along its normal (default 0.35). */
  normalOffset?: number;
  /** Groove height / width: < 1 squashes the tube along the normal into a flatter rivulet (default 0.7). */
  flatten?: number;
  /** How much the droplet elongates at `referenceSpeed` (default 0.9: 1.9× as long). */
  elongation?: number;
  /** Speed (m/s) of full elongation (default: the Bleeding's c1). */
  referenceSpeed?: number;
  /** Wobble of the droplet's size and stretch, fraction (default 0.06). */
  wobble?: number;
  /** Draw a dark slit where each cut is (default true). */
  woundMarks?: boolean;
  /** Material of the blood (default: createBloodMaterial(); a given one is not disposed). */
  material?: Material;
  /** Step the bleeding in `update(dt)` (default true; false if you step it yourself). */
  stepBleeding?: boolean;
  /** Longest step per update, seconds (default 1/20): slow frames slow the blood, never jump it. */
  maxStep?: number;
}

/**
 * Options of a view made on a three.js Mesh: the view makes (and frees) the Surface and the
 * Bleeding itself. `units` is what one scene unit is (default "m", three.js's convention;
 * "auto" guesses from the mesh's size in the scene, see SurfaceLimits).
 */
export interface MeshBleedingOptions extends Omit<BleedingViewOptions, "surface">, SurfaceLimits {
  /** The Bleeding's options (c1, c2, speed model, ball radius, …; the core's defaults). */
  bleeding?: Omit<BleedingOptions, "gravity">;
}

/** What the view reads from the Bleeding it draws. */
export interface BleedingSizes {
  ballRadius: number;
  ballSpacing: number;
  dropletRadius: number;
  c1: number;
}

/** Every option but the surface, gravity and the material, defaults filled in, with the Bleeding's sizes. */
export type ResolvedViewOptions = Required<Omit<BleedingViewOptions, "surface" | "material" | "gravity">> &
  BleedingSizes;

export function resolveViewOptions(options: BleedingViewOptions, sizes: BleedingSizes): ResolvedViewOptions {
  return {
    ...sizes,
    cellsPerRadius: options.cellsPerRadius ?? 3.5,
    tileCells: options.tileCells ?? 24,
    normalOffset: options.normalOffset ?? 0.35,
    flatten: Math.min(1, Math.max(0.2, options.flatten ?? 0.7)),
    elongation: options.elongation ?? 0.9,
    referenceSpeed: options.referenceSpeed ?? sizes.c1,
    wobble: options.wobble ?? 0.06,
    woundMarks: options.woundMarks ?? true,
    stepBleeding: options.stepBleeding ?? true,
    maxStep: options.maxStep ?? 1 / 20,
  };
}
