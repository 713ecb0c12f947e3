// Materials for wet tissue and blood. Colours are picked so blood stays a dark, saturated
// red on screen (R high, G and B low) while the tissue is a lighter pink: the e2e test
// tells them apart by that.
import { Color, DoubleSide, MeshPhysicalMaterial, MeshStandardMaterial } from "three";

export interface TissueMaterialOptions {
  color?: number;
  /** Faked subsurface scattering: a reddish sheen and a faint red glow. */
  sheenColor?: number;
}

/** Wet organ tissue: a clear-coated, reddish-pink body with a soft red sheen. */
export function createTissueMaterial(options: TissueMaterialOptions = {}): MeshPhysicalMaterial {
  return new MeshPhysicalMaterial({
    color: new Color(options.color ?? 0xc46a60),
    roughness: 0.45,
    metalness: 0,
    clearcoat: 0.8,
    clearcoatRoughness: 0.18,
    sheen: 0.8,
    sheenRoughness: 0.45,
    sheenColor: new Color(options.sheenColor ?? 0xff6e5e),
    emissive: new Color(0x2a0604),
    specularIntensity: 0.6,
    side: DoubleSide,
  });
}

export interface BloodMaterialOptions {
  color?: number;
}

/** Fresh blood: dark red, glossy, wet (clear coat, low roughness). */
export function createBloodMaterial(options: BloodMaterialOptions = {}): MeshPhysicalMaterial {
  return new MeshPhysicalMaterial({
    color: new Color(options.color ?? 0x7a0303),
    roughness: 0.12,
    metalness: 0,
    clearcoat: 1,
    clearcoatRoughness: 0.04,
    specularIntensity: 0.8,
    emissive: new Color(0x140000),
  });
}

/** The wound: a dark, matte slit drawn just above the tissue. */
export function createWoundMaterial(): MeshStandardMaterial {
  return new MeshStandardMaterial({
    color: new Color(0x2a0505),
    roughness: 0.7,
    metalness: 0,
    polygonOffset: true,
    polygonOffsetFactor: -2,
    polygonOffsetUnits: -2,
  });
}
