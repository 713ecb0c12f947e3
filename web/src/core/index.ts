export { initCore, wasmMemoryBytes } from "./wasm.js";
export { errorMessage, bloodstreamError, isBloodstreamError } from "./errors.js";
export type { BloodstreamError, ErrorKind } from "./errors.js";
export { Surface, defaultSurfaceOptions } from "./surface.js";
export type {
  SurfaceInfo,
  SurfaceOptions,
  SurfaceLimits,
  SurfaceHit,
  RayHit,
  SurfaceParts,
  AdoptionSteps,
  MeshArrays,
  BufferResolver,
  Unit,
} from "./surface.js";
export { trace, traceMany, tracksOf, TRACK_HEADER } from "./walk.js";
export type { TraceOptions, TraceResult } from "./walk.js";
export { Bleeding, BALL_STRIDE, SOURCE_BALL_STRIDE, defaultBleedingOptions } from "./stream.js";
// Exercise (#11): tools' results, wounds' states, named bleeds and the VIBe grade.
export { flowPresets, vibeGrade, vibeThresholds, vibeNames } from "./stream.js";
export type { RemovedBlood, SourceState, SourceStateName, BleedType, FlowPreset, VibeGrade } from "./stream.js";
export type {
  BleedingOptions,
  BleedingEvent,
  BleedingEventKind,
  DropletState,
  FallingDrop,
  Floor,
  FlowOptions,
  Ledger,
  PoolShape,
} from "./stream.js";
export { fetchSurface, externalBuffers, bufferUrl, DEFAULT_MAX_BYTES } from "./fetch.js";
export type { FetchOptions, ExternalBuffer, LoadProgress, LoadPhase } from "./fetch.js";
export type { Vec3, StopReason, SpeedModel, SpeedOptions } from "./types.js";
export { simulate, parseReplayScript } from "./simulate.js";
export type { ReplayScript, ReplayAction, ReplayResult } from "./simulate.js";
