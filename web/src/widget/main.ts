// The widget example page (web/widget.html): registers <bloodstream-organ>; the elements
// in the page then load their organs by themselves.
import { defineBloodstreamOrgan } from "./BloodstreamOrgan.js";

defineBloodstreamOrgan();
