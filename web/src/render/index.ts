// `bloodstream/three`: the three.js add-on. Drop a BleedingView on any Mesh (or on a
// Bleeding you made) in any scene; nothing here knows about a page, a canvas or a camera.
export { BleedingView } from "./BleedingView.js";
export type { BleedingViewOptions, MeshBleedingOptions, BleedingViewStats } from "./BleedingView.js";
export { BLEEDING_EVENTS } from "./events.js";
export type {
  BleedingViewEventMap,
  BleedingEventDetails,
  BleedingEventType,
  StartDetail,
  StopDetail,
  PoolDetail,
  DripDetail,
  ErrorDetail,
} from "./events.js";
export { surfaceFromMesh, worldScale } from "./meshSurface.js";
export { geometryFromMesh } from "./surfaceGeometry.js";
export { pickSurface } from "./pick.js";
export type { Picked } from "./pick.js";
export { createTissueMaterial, createBloodMaterial, createWoundMaterial } from "./materials.js";
export { setBloodTime, setBloodAgeScale, BLOOD_AGEING } from "./materials.js";
export { TissueStain } from "./stain.js";
export type { StainSink } from "./stain.js";
export type { TissueMaterialOptions, BloodMaterialOptions } from "./materials.js";
