export { initCore } from "./wasm.js";
export { Surface } from "./surface.js";
export type { SurfaceInfo, SurfaceOptions, SurfaceHit, MeshArrays } from "./surface.js";
export { trace } from "./walk.js";
export type { TraceOptions, TraceResult } from "./walk.js";
export { Bleeding, BALL_STRIDE, defaultBleedingOptions } from "./stream.js";
export type { BleedingOptions, DropletState } from "./stream.js";
export { fetchSurface, externalBufferUris } from "./fetch.js";
export type { Vec3, StopReason, SpeedModel, SpeedOptions } from "./types.js";
