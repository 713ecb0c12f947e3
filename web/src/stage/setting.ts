// The setting the organ lies in: a surgical drape under it (not a void). The drape is a
// softly folded sheet of green cotton, flat where the organ rests, with a contact shadow
// under the organ baked into its vertex colours, and it soaks up the blood that falls on
// it (drapeSoak.ts: a drip stain where each drop lands, the soaked patch of a puddle). It
// lies in the world: turning the organ does not turn it, and `rest()` lowers or raises it
// to the organ's lowest point.
import {
  BufferAttribute,
  Color,
  DataTexture,
  LinearFilter,
  LinearMipmapLinearFilter,
  Mesh,
  MeshStandardMaterial,
  PlaneGeometry,
  RepeatWrapping,
  SRGBColorSpace,
  Vector3,
  type Object3D,
} from "three";
import { DrapeSoak } from "../render/drapeSoak.js";

/** The drape's cotton (sRGB): the green of surgical drapes. */
const DRAPE_COLOR = 0x2f6a5e;
/** Blood soaked into green cotton (linear): a dark maroon, near black where it gathers at a stain's rim. */
const SOAKED = new Color(0.032, 0.004, 0.0035);
const SOAKED_RIM = new Color(0.012, 0.0018, 0.0016);
const SEGMENTS = 200;
/** The organ size (bounding radius, m) the drape's cloth and folds are made for: a liver's. */
const REFERENCE_RADIUS = 0.15;
/** Half the side of the middle of the drape that can soak up blood (its frame, m): where drops land. */
const SOAK_HALF = 0.35;

export class Drape extends Mesh<PlaneGeometry, MeshStandardMaterial> {
  /** Half the drape's side, meters. */
  readonly halfSize: number;
  private readonly colors: BufferAttribute;
  private readonly shade: Float32Array;
  private readonly soaked = new DrapeSoak(SOAK_HALF);

  /** A drape `size` m across, flat in the middle `flat` m across. */
  constructor(size: number, flat: number) {
    const geometry = new PlaneGeometry(size, size, SEGMENTS, SEGMENTS);
    geometry.rotateX(-Math.PI / 2);
    foldOutside(geometry, flat / 2, size);
    geometry.computeVertexNormals();
    const count = geometry.getAttribute("position").count;
    const colors = new BufferAttribute(new Float32Array(count * 3).fill(1), 3);
    geometry.setAttribute("color", colors);
    super(
      geometry,
      new MeshStandardMaterial({
        color: new Color(DRAPE_COLOR),
        map: weaveTexture(),
        roughness: 0.95,
        metalness: 0,
        vertexColors: true,
      }),
    );
    this.name = "drape";
    this.halfSize = size / 2;
    this.colors = colors;
    this.shade = new Float32Array(count).fill(1);
    soakIntoMaterial(this.material, this.soaked);
  }

  /**
   * Moves the drape to just under `organ`'s lowest point (world), sized for an organ of
   * bounding radius `radius` m (the cloth is made for one of REFERENCE_RADIUS), and bakes
   * its contact shadow.
   */
  rest(organ: Object3D, radius: number): void {
    organ.updateWorldMatrix(true, true);
    // Every fifth tissue vertex in the world, xyz, flat (a large organ has hundreds of thousands).
    const parts: Float64Array[] = [];
    const q = new Vector3();
    organ.traverse((o) => {
      const mesh = o as Mesh;
      if (!mesh.isMesh || o.name !== "tissue") return;
      const position = mesh.geometry.getAttribute("position");
      const world = new Float64Array(3 * Math.ceil(position.count / 5));
      for (let i = 0, w = 0; i < position.count; i += 5, w += 3) {
        q.fromBufferAttribute(position, i).applyMatrix4(mesh.matrixWorld);
        world[w] = q.x;
        world[w + 1] = q.y;
        world[w + 2] = q.z;
      }
      parts.push(world);
    });
    const points = parts.length === 1 ? parts[0] : Float64Array.from(parts.flatMap((p) => Array.from(p)));
    if (points.length === 0) return;
    let minY = Infinity;
    for (let w = 1; w < points.length; w += 3) minY = Math.min(minY, points[w]);
    this.scale.setScalar(Math.max(radius, 1e-4) / REFERENCE_RADIUS);
    this.position.set(0, minY - 0.002 * this.scale.y, 0);
    this.updateMatrixWorld(true);
    const toLocal = this.matrixWorld.clone().invert(); // worldToLocal's, made once (not per point)
    for (let w = 0; w < points.length; w += 3) {
      q.set(points[w], points[w + 1], points[w + 2]).applyMatrix4(toLocal);
      points[w] = q.x;
      points[w + 1] = q.y;
      points[w + 2] = q.z;
    }
    this.bakeShadow(points);
  }

  /** A drop of `volume` mL landed at world point `at`: its drip stain soaks into the cotton. */
  splash(at: Vector3, volume: number): void {
    const local = this.worldToLocal(at.clone());
    this.soaked.drip(local.x, local.z, volume, this.scale.x);
  }

  /** A puddle centred on world point `at` has given `volume` mL to the cotton: its soaked patch (outline from `seed`). */
  soak(at: Vector3, volume: number, seed: number): void {
    const local = this.worldToLocal(at.clone());
    this.soaked.soak(local.x, local.z, volume, this.scale.x, seed);
  }

  /** Clears the soaked blood (a new organ). */
  clean(): void {
    this.soaked.clear();
  }

  dispose(): void {
    this.geometry.dispose();
    this.material.map?.dispose();
    this.soaked.dispose();
    this.material.dispose();
  }

  /** Darkens the cotton under and around the organ (what the room's light cannot reach). */
  /** `points`: the organ's sampled vertices in the drape's frame, xyz flat. */
  private bakeShadow(points: Float64Array): void {
    let minY = Infinity;
    for (let w = 1; w < points.length; w += 3) minY = Math.min(minY, points[w]);
    const position = this.geometry.getAttribute("position");
    const cell = 0.01;
    const half = this.halfSize;
    const n = Math.ceil((2 * half) / cell);
    const cover = new Float32Array(n * n);
    for (let w = 0; w < points.length; w += 3) {
      const i = Math.floor((points[w] + half) / cell);
      const j = Math.floor((points[w + 2] + half) / cell);
      if (i < 0 || j < 0 || i >= n || j >= n) continue;
      // Lower parts of the organ shade more: they are closer to the cloth.
      cover[j * n + i] = Math.max(cover[j * n + i], Math.exp(-(points[w + 1] - minY) / 0.03));
    }
    // The 9 × 9 blur e^(−(di² + dj²)/8) is separable: first along i for every row j and
    // column ci (a vertex's cell, up to 4 cells outside the grid), then along j per vertex.
    const pad = 4;
    const cols = n + 2 * pad;
    const alongI = new Float64Array(n * cols);
    const weightI = new Float64Array(cols);
    for (let c = 0; c < cols; c++) {
      const ci = c - pad;
      for (let di = -4; di <= 4; di++) {
        const i = ci + di;
        if (i < 0 || i >= n) continue;
        weightI[c] += SHADOW_BLUR_1D[di + 4];
        for (let j = 0; j < n; j++) alongI[j * cols + c] += SHADOW_BLUR_1D[di + 4] * cover[j * n + i];
      }
    }
    for (let v = 0; v < position.count; v++) {
      const x = position.getX(v);
      const z = position.getZ(v);
      let sum = 0;
      let weight = 0;
      const ci = Math.floor((x + half) / cell);
      const cj = Math.floor((z + half) / cell);
      if (ci >= -pad && ci < n + pad) {
        const c = ci + pad;
        let weightJ = 0;
        for (let dj = -4; dj <= 4; dj++) {
          const j = cj + dj;
          if (j < 0 || j >= n) continue;
          sum += SHADOW_BLUR_1D[dj + 4] * alongI[j * cols + c];
          weightJ += SHADOW_BLUR_1D[dj + 4];
        }
        weight = weightI[c] * weightJ;
      }
      this.shade[v] = 1 - 0.75 * Math.min(1, (2.2 * sum) / Math.max(weight, 1e-9));
    }
    this.updateColors();
  }

  private updateColors(): void {
    const c = this.colors.array as Float32Array;
    for (let v = 0; v < this.shade.length; v++) c.fill(this.shade[v], 3 * v, 3 * v + 3);
    this.colors.needsUpdate = true;
  }
}

/** The shadow's blur weights along one axis of its 9 × 9 cells, e^(−d²/8) (the 2-D weight is their product). */
const SHADOW_BLUR_1D = Float64Array.from({ length: 9 }, (_, k) => Math.exp(-((k - 4) ** 2) / 8));

/** The drape's material reads the soak texture (its frame's x, z over the soaking square): blood in the weave. */
function soakIntoMaterial(material: MeshStandardMaterial, soak: DrapeSoak): void {
  const uniforms = {
    drapeSoak: { value: soak.texture },
    drapeSoakHalf: { value: soak.half },
    drapeSoaked: { value: SOAKED },
    drapeSoakedRim: { value: SOAKED_RIM },
  };
  material.customProgramCacheKey = () => "bloodstream-drape-1";
  material.onBeforeCompile = (shader) => {
    Object.assign(shader.uniforms, uniforms);
    shader.vertexShader = shader.vertexShader
      .replace("#include <common>", "#include <common>\nuniform float drapeSoakHalf;\nvarying vec2 vSoakUv;")
      .replace(
        "#include <begin_vertex>",
        "#include <begin_vertex>\nvSoakUv = position.xz / (2.0 * drapeSoakHalf) + 0.5;",
      );
    shader.fragmentShader = shader.fragmentShader
      .replace(
        "#include <common>",
        "#include <common>\nuniform sampler2D drapeSoak;\nuniform vec3 drapeSoaked;\nuniform vec3 drapeSoakedRim;\nvarying vec2 vSoakUv;",
      )
      .replace("#include <color_fragment>", `#include <color_fragment>\n${DRAPE_SOAK}`);
  };
}

const DRAPE_SOAK = /* glsl */ `
{
  vec2 soak = all(greaterThan(vSoakUv, vec2(0.0))) && all(lessThan(vSoakUv, vec2(1.0)))
    ? texture2D(drapeSoak, vSoakUv).rg : vec2(0.0);
  // The weave still shows through the blood in it (its threads lighter, the gaps darker).
  #ifdef USE_MAP
  float weave = sampledDiffuseColor.g * 1.15;
  #else
  float weave = 1.0;
  #endif
  vec3 blood = mix(drapeSoaked, drapeSoakedRim, soak.g) * weave;
  #ifdef USE_COLOR
  blood *= vColor.rgb;
  #endif
  diffuseColor.rgb = mix(diffuseColor.rgb, blood, soak.r);
}
`;

/** Soft folds in the cloth beyond `flatRadius` of the centre (where the organ lies flat). */
function foldOutside(geometry: PlaneGeometry, flatRadius: number, size: number): void {
  const position = geometry.getAttribute("position");
  for (let i = 0; i < position.count; i++) {
    const x = position.getX(i);
    const z = position.getZ(i);
    const r = Math.hypot(x, z);
    const t = Math.min(1, Math.max(0, (r - flatRadius) / (0.5 * size - flatRadius)));
    const fold =
      0.006 * Math.sin(x * 31 + 1.3 * Math.sin(z * 11)) +
      0.004 * Math.sin(z * 23 + 0.7 * x * 9) +
      0.003 * Math.sin((x + z) * 47);
    // The sheet also rises a little away from the organ (draped over the patient).
    position.setY(i, t * t * (fold + 0.05 * t));
  }
}

/** Woven cotton, made here: a plain weave of slightly uneven threads, repeated over the drape. */
function weaveTexture(): DataTexture {
  const size = 64;
  const data = new Uint8Array(size * size * 4);
  for (let y = 0; y < size; y++) {
    for (let x = 0; x < size; x++) {
      const threadX = Math.sin((x / size) * Math.PI * 16) ** 2;
      const threadY = Math.sin((y / size) * Math.PI * 16) ** 2;
      const over = (Math.floor((x / size) * 16) + Math.floor((y / size) * 16)) % 2 === 0;
      const v = 0.78 + 0.22 * (over ? threadX : threadY) - 0.06 * Math.sin(x * 1.7 + y * 0.3) ** 2;
      const i = (y * size + x) * 4;
      data[i] = data[i + 1] = data[i + 2] = Math.round(255 * Math.min(1, v));
      data[i + 3] = 255;
    }
  }
  const texture = new DataTexture(data, size, size);
  texture.wrapS = texture.wrapT = RepeatWrapping;
  texture.repeat.set(90, 90);
  texture.colorSpace = SRGBColorSpace;
  texture.generateMipmaps = true;
  texture.magFilter = LinearFilter;
  texture.minFilter = LinearMipmapLinearFilter;
  texture.needsUpdate = true;
  return texture;
}
