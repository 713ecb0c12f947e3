// Materials for blood and wounds (the tissue's is in tissueMaterial.ts).
//
// Blood is a MeshPhysicalMaterial with a few shader lines: it reads the groove's vertex
// data (the `color` attribute used as data, never as colour: r = born time of the blood
// there in bleeding seconds, g = film depth in mm, b = 1 groove / 0 moving front droplet)
// and the bleeding's time, and from them
//   - age = (time − born) · ageScale: fresh blood is a bright, glossy red; over minutes it
//     darkens toward brown and dulls (oxidised, drying);
//   - depth: thick film is darker; thin film lets the stained tissue below show through
//     (Beer–Lambert over the film's two passes: red passes far, green and blue barely), so
//     it reads slightly translucent where it thins out toward its edge;
//   - the rim, where the film's surface turns away from the eye: a thin bright red edge
//     (light through the thin meniscus), never a grey or white sheen: room reflections
//     are tinted by the blood they pass through, and whatever comes out keeps blood's hue
//     except in the key light's small white highlight (the gloss that says "wet").
// A geometry without the data (no `color` attribute) reads as born when the bleeding
// began, at nominal depth, in the groove.
import { Color, MeshPhysicalMaterial, MeshStandardMaterial, type Material } from "three";
import { STAIN_COLOR } from "./tissueMaterial.js";

export { createTissueMaterial, type TissueMaterialOptions } from "./tissueMaterial.js";

/** How blood ages on screen: one source for the demo, the element and the tests. */
export const BLOOD_AGEING = {
  /** Seconds (of age) for blood to go most of the way (1 − 1/e) from fresh to old. */
  timeConstant: 150,
  /** Film depth assumed where the geometry does not say, mm. */
  nominalDepthMm: 0.8,
} as const;

/** `born` for blood that is always fresh (falling drops): after any bleeding time. */
export const ALWAYS_FRESH = 1e30;

export interface BloodMaterialOptions {
  /** Fresh blood's colour (sRGB hex) where the film is thick. */
  color?: number;
  /** Age multiplier: 1 real time, 60 a minute of ageing per bleeding second (a time-lapse). */
  ageScale?: number;
}

interface BloodUniforms {
  bloodTime: { value: number };
  bloodAgeScale: { value: number };
  bloodFresh: { value: Color };
  bloodUnder: { value: Color };
}

/** Fresh blood on tissue: deep red, glossy, ageing to brown with the bleeding's time. */
export function createBloodMaterial(options: BloodMaterialOptions = {}): MeshPhysicalMaterial {
  const material = new MeshPhysicalMaterial({
    color: new Color(options.color ?? 0x6a0204),
    roughness: 0.1,
    metalness: 0,
    specularIntensity: 0.7,
    specularColor: new Color(1, 0.82, 0.8),
    envMapIntensity: 0.7,
  });
  const uniforms: BloodUniforms = {
    bloodTime: { value: 0 },
    bloodAgeScale: { value: options.ageScale ?? 1 },
    bloodFresh: { value: material.color.clone() },
    // What shows through a thin film: blood-stained tissue (the stain lies under every film).
    bloodUnder: { value: new Color(STAIN_COLOR) },
  };
  material.name = "blood";
  material.userData.blood = uniforms;
  // No data: born at the start, nominal depth, groove (three sets these when `color` is missing).
  (material as Material & { defaultAttributeValues?: object }).defaultAttributeValues = { color: [0, 0, 1] };
  material.customProgramCacheKey = () => "bloodstream-blood-2";
  material.onBeforeCompile = (shader) => {
    Object.assign(shader.uniforms, uniforms);
    shader.vertexShader = shader.vertexShader
      .replace("#include <common>", `#include <common>\n${BLOOD_VERTEX_PARS}`)
      .replace("#include <begin_vertex>", `#include <begin_vertex>\n${BLOOD_VERTEX}`);
    shader.fragmentShader = shader.fragmentShader
      .replace("#include <common>", `#include <common>\n${BLOOD_FRAGMENT_PARS}`)
      .replace("#include <color_fragment>", `#include <color_fragment>\n${BLOOD_COLOR}`)
      .replace("#include <roughnessmap_fragment>", `#include <roughnessmap_fragment>\n${BLOOD_ROUGHNESS}`)
      .replace("#include <lights_fragment_end>", `#include <lights_fragment_end>\n${BLOOD_REFLECTIONS}`)
      .replace("#include <opaque_fragment>", `${BLOOD_HUE}\n#include <opaque_fragment>`);
  };
  return material;
}

/** Sets the bleeding time (seconds) a blood material ages its blood by. */
export function setBloodTime(material: Material, time: number): void {
  const u = (material.userData as { blood?: BloodUniforms }).blood;
  if (u) u.bloodTime.value = time;
}

/** Sets how fast a blood material's blood ages (1: real time). */
export function setBloodAgeScale(material: Material, scale: number): void {
  const u = (material.userData as { blood?: BloodUniforms }).blood;
  if (u) u.bloodAgeScale.value = Math.max(0, scale);
}

const BLOOD_VERTEX_PARS = /* glsl */ `
#ifndef USE_COLOR
attribute vec3 color;
#endif
varying vec3 vBloodData;
`;

const BLOOD_VERTEX = /* glsl */ `
vBloodData = color;
`;

const BLOOD_FRAGMENT_PARS = /* glsl */ `
uniform float bloodTime;
uniform float bloodAgeScale;
uniform vec3 bloodFresh;
uniform vec3 bloodUnder;
varying vec3 vBloodData;
float bloodAged;  // 0 fresh … 1 old
float bloodThick; // 0 thin film … 1 thick
float bloodRim;   // 0 facing the eye … 1 edge-on
`;

const BLOOD_COLOR = /* glsl */ `
{
  float age = max(0.0, bloodTime - vBloodData.r) * bloodAgeScale;
  bloodAged = 1.0 - exp(-age / ${BLOOD_AGEING.timeConstant.toFixed(1)});
  float depthMm = vBloodData.g > 0.0 ? vBloodData.g : ${BLOOD_AGEING.nominalDepthMm.toFixed(2)};
  bloodThick = smoothstep(0.15, 1.5, depthMm);
  bloodRim = 1.0 - abs(dot(normalize(vNormal), normalize(vViewPosition)));
  // Linear colours: fresh thick = the material colour, fresh thin lighter and warmer;
  // old blood dark reddish brown.
  vec3 freshThin = vec3(0.24, 0.007, 0.006);
  vec3 oldThick = vec3(0.02, 0.008, 0.0042);
  vec3 oldThin = vec3(0.046, 0.019, 0.0095);
  vec3 fresh = mix(freshThin, bloodFresh, bloodThick);
  vec3 old = mix(oldThin, oldThick, bloodThick);
  vec3 c = mix(fresh, old, bloodAged);
  // Thin film: the tissue below shows through it. The film thins toward the meniscus (where
  // the surface turns away); light crosses it twice; penetration depths in mm per channel
  // (whole blood: red goes far, green and blue are absorbed within a few hundredths of a mm).
  float filmMm = depthMm * (1.0 - 0.85 * bloodRim * bloodRim);
  vec3 through = exp(-2.0 * filmMm / vec3(0.7, 0.045, 0.055));
  c = c * (1.0 - through) + bloodUnder * through;
  // The meniscus: light comes back out of the thin edge red (a thin bright rim).
  c = mix(c, mix(vec3(0.45, 0.025, 0.015), oldThin, bloodAged), 0.5 * pow(bloodRim, 2.0));
  diffuseColor.rgb = c;
}
`;

const BLOOD_ROUGHNESS = /* glsl */ `
// Fresh and the moving droplet (b = 0) glossy; old blood dull.
roughnessFactor = mix(roughnessFactor * mix(0.6, 1.0, vBloodData.b), 0.55, bloodAged);
`;

const BLOOD_REFLECTIONS = /* glsl */ `
// The room seen in blood comes back through it: red, never a grey glassy sheen.
reflectedLight.indirectSpecular *= mix(vec3(1.0, 0.32, 0.28), vec3(0.5, 0.3, 0.25), bloodAged);
`;

const BLOOD_HUE = /* glsl */ `
{
  // Keep blood's hue at every angle: green and blue stay well below red, except in the
  // brightest part of the key light's highlight.
  // (The film's own colour sets the floor: where it thins out to the tissue, the tissue's hue.)
  float peak = max(max(outgoingLight.r, outgoingLight.g), 1e-5);
  float own = max(diffuseColor.g, diffuseColor.b) / max(diffuseColor.r, 1e-5);
  float allow = mix(max(mix(0.08, 0.5, bloodAged), own), 0.9, smoothstep(1.2, 2.8, peak));
  outgoingLight.g = min(outgoingLight.g, outgoingLight.r * allow);
  outgoingLight.b = min(outgoingLight.b, outgoingLight.r * allow);
}
`;

/** The wound: a dark, matte slit drawn just above the tissue. */
export function createWoundMaterial(): MeshStandardMaterial {
  return new MeshStandardMaterial({
    color: new Color(0x240404),
    roughness: 0.6,
    metalness: 0,
    polygonOffset: true,
    polygonOffsetFactor: -2,
    polygonOffsetUnits: -2,
  });
}
