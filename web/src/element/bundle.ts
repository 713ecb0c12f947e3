// The prebuilt build (dist/bloodstream-organ.js): the element, the three.js add-on and the
// core in one ES module whose only import is "three", for a plain page with an import map.
// Importing it registers <bloodstream-organ>; it exports all three entries' API (initCore
// among them, for a page that places the .wasm elsewhere; wasmMemoryBytes and
// sharedRenderer.memory for memory checks).
export * from "../core/index.js";
export * from "../render/index.js";
export * from "./index.js";
