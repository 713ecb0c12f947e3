// `bloodstream/element`: importing this module registers <bloodstream-organ>.
import { defineBloodstreamOrgan } from "./BloodstreamOrgan.js";

export { BloodstreamOrgan, defineBloodstreamOrgan } from "./BloodstreamOrgan.js";
export { sharedRenderer } from "./SharedRenderer.js";
export type { SharedRenderer } from "./SharedRenderer.js";
export type { BloodstreamOrganEventMap, LoadDetail, OrganErrorDetail } from "./BloodstreamOrgan.js";
export type {
  StartDetail,
  StopDetail,
  PoolDetail,
  DripDetail,
  BleedingEventDetails,
  BleedingEventType,
} from "../render/events.js";

defineBloodstreamOrgan();
