// Wet organ tissue: a MeshPhysicalMaterial in a liver's dark red-brown under a clear wet
// coat, with fine detail (the lobules and furrows of tissueDetail.ts) sampled triplanar
// from the model-space position (organ meshes have no UVs) as bump and roughness, and a
// per-vertex `stain` (0–1, painted by stain.ts) that darkens and wets the tissue where
// blood has run, and stays after the blood is cleared.
import { Color, DoubleSide, MeshPhysicalMaterial, type Material, type Texture } from "three";
import { createTissueDetailTexture } from "./tissueDetail.js";

export interface TissueMaterialOptions {
  /** Base colour (sRGB hex): a liver's red-brown by default. */
  color?: number;
  /** Faked subsurface scattering: a soft reddish sheen. */
  sheenColor?: number;
  /** Size of one tile of detail in model units (meters: about ten lobules across). */
  detailSize?: number;
}

/**
 * Liver colour: a living liver's dark red-brown with a purple cast (blue about as high as
 * green); green and blue stay above a third of red (sRGB) under any light, so lit or
 * shaded tissue never passes for blood (a dark *saturated* red).
 */
export const LIVER_COLOR = 0x603431;
/** Blood soaked into the capsule: darker, redder, but still duller than blood itself. */
export const STAIN_COLOR = 0x3a1210;

/** The stain attribute's name on the tissue geometry. */
export const STAIN_ATTRIBUTE = "stain";

export function createTissueMaterial(options: TissueMaterialOptions = {}): MeshPhysicalMaterial {
  const detail = createTissueDetailTexture();
  const material = new MeshPhysicalMaterial({
    color: new Color(options.color ?? LIVER_COLOR),
    roughness: 0.62,
    metalness: 0,
    // The wet film on the capsule: thin and broken by the lobules (TISSUE_COAT), so its
    // highlights are many small glints, not one large plastic sheen.
    clearcoat: 0.55,
    clearcoatRoughness: 0.24,
    // Light scattered back out of the tissue: a dull purple-red glow toward the silhouette.
    sheen: 0.45,
    sheenRoughness: 0.6,
    sheenColor: new Color(options.sheenColor ?? 0x4a2634),
    specularIntensity: 0.4,
    side: DoubleSide,
  });
  material.name = "tissue";
  const uniforms = {
    tissueDetail: { value: detail as Texture },
    tissueDetailScale: { value: 1 / (options.detailSize ?? 0.016) },
    tissueStainColor: { value: new Color(STAIN_COLOR) },
  };
  material.userData.tissue = uniforms;
  (material as Material & { defaultAttributeValues?: object }).defaultAttributeValues = { [STAIN_ATTRIBUTE]: [0] };
  material.customProgramCacheKey = () => "bloodstream-tissue-2";
  material.onBeforeCompile = (shader) => {
    Object.assign(shader.uniforms, uniforms);
    shader.vertexShader = shader.vertexShader
      .replace("#include <common>", `#include <common>\n${TISSUE_VERTEX_PARS}`)
      .replace("#include <begin_vertex>", `#include <begin_vertex>\n${TISSUE_VERTEX}`);
    shader.fragmentShader = shader.fragmentShader
      .replace("#include <common>", `#include <common>\n${TISSUE_FRAGMENT_PARS}`)
      .replace("#include <color_fragment>", `#include <color_fragment>\n${TISSUE_COLOR}`)
      .replace("#include <roughnessmap_fragment>", `#include <roughnessmap_fragment>\n${TISSUE_ROUGHNESS}`)
      .replace("#include <normal_fragment_maps>", `#include <normal_fragment_maps>\n${TISSUE_BUMP}`)
      .replace(
        "#include <clearcoat_normal_fragment_maps>",
        `#include <clearcoat_normal_fragment_maps>\n${TISSUE_COAT_NORMAL}`,
      )
      .replace("#include <lights_physical_fragment>", `#include <lights_physical_fragment>\n${TISSUE_COAT}`);
  };
  const dispose = material.dispose.bind(material);
  material.dispose = () => {
    detail.dispose();
    dispose();
  };
  return material;
}

const TISSUE_VERTEX_PARS = /* glsl */ `
attribute float ${STAIN_ATTRIBUTE};
varying vec3 vTissuePos;
varying vec3 vTissueNormal;
varying float vStain;
`;

const TISSUE_VERTEX = /* glsl */ `
vTissuePos = position;
vTissueNormal = normal;
vStain = ${STAIN_ATTRIBUTE};
`;

const TISSUE_FRAGMENT_PARS = /* glsl */ `
uniform sampler2D tissueDetail;
uniform float tissueDetailScale;
uniform vec3 tissueStainColor;
varying vec3 vTissuePos;
varying vec3 vTissueNormal;
varying float vStain;
vec2 tissueSample; // x height, y roughness (0–1)
vec2 tissueSlope;  // the height's screen derivatives

/** The detail map projected along the three axes, blended by the normal. */
vec2 tissueTriplanar(vec3 p, vec3 n) {
  vec3 w = pow(abs(n), vec3(4.0));
  w /= (w.x + w.y + w.z + 1e-5);
  vec3 q = p * tissueDetailScale;
  return texture2D(tissueDetail, q.yz).rg * w.x + texture2D(tissueDetail, q.zx).rg * w.y
       + texture2D(tissueDetail, q.xy).rg * w.z;
}

/** Bump mapping from a height's screen derivatives (Mikkelsen 2010, as three's bump map). */
vec3 tissueBumped(vec3 surfPos, vec3 surfNormal, vec2 dHdxy, float faceDir) {
  vec3 sigmaX = normalize(dFdx(surfPos));
  vec3 sigmaY = normalize(dFdy(surfPos));
  vec3 r1 = cross(sigmaY, surfNormal);
  vec3 r2 = cross(surfNormal, sigmaX);
  float det = dot(sigmaX, r1) * faceDir;
  vec3 grad = sign(det) * (dHdxy.x * r1 + dHdxy.y * r2);
  return normalize(abs(det) * surfNormal - grad);
}
`;

const TISSUE_COLOR = /* glsl */ `
tissueSample = tissueTriplanar(vTissuePos, normalize(vTissueNormal));
// Furrows a little darker; blood soaked in darker and redder.
diffuseColor.rgb *= mix(0.78, 1.08, tissueSample.x);
diffuseColor.rgb = mix(diffuseColor.rgb, tissueStainColor, 0.9 * vStain);
`;

const TISSUE_ROUGHNESS = /* glsl */ `
// Where blood ran the capsule stays wet: smoother.
roughnessFactor *= mix(0.6, 1.35, tissueSample.y) * mix(1.0, 0.45, vStain);
`;

const TISSUE_BUMP = /* glsl */ `
{
  float h = tissueSample.x;
  tissueSlope = vec2(dFdx(h), dFdy(h));
  normal = tissueBumped(-vViewPosition, normal, tissueSlope * 0.9, faceDirection);
}
`;

const TISSUE_COAT_NORMAL = /* glsl */ `
#ifdef USE_CLEARCOAT
// The wet film follows the lobules too (three's clearcoat normal is the smooth one).
clearcoatNormal = tissueBumped(-vViewPosition, clearcoatNormal, tissueSlope * 0.35, faceDirection);
#endif
`;

const TISSUE_COAT = /* glsl */ `
#ifdef USE_CLEARCOAT
// Wetter in the furrows, a thinner film on the lobules' tops; blood soaked in wets it all.
material.clearcoat *= mix(mix(1.0, 0.45, tissueSample.y), 1.0, vStain);
material.clearcoatRoughness = clamp(material.clearcoatRoughness * mix(0.8, 1.4, tissueSample.y) * mix(1.0, 0.6, vStain), 0.04, 1.0);
#endif
`;
