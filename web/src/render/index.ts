// Rendering helpers: drop `BleedingView` into any three.js scene.
export { BleedingView } from "./BleedingView.js";
export type { BleedingViewOptions, BleedingViewStats } from "./BleedingView.js";
export { TileGrid, Tile } from "./TileGrid.js";
export type { TileGridOptions, TileGridStats } from "./TileGrid.js";
export * from "./field.js";
export { PoolGrowth, DripTimer, tangentFrame } from "./pool.js";
export type { PoolGrowthOptions } from "./pool.js";
export { createTissueMaterial, createBloodMaterial, createWoundMaterial } from "./materials.js";
export { geometryFromMesh } from "./surfaceGeometry.js";
export { unitsPerMeter, bleedingOptionsIn, MAX_ORGAN_METERS } from "./units.js";
