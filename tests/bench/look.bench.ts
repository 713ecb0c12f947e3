// The look's CPU cost per frame (issue 10: at most 10 % more than the frame without it).
// The materials are GPU work; on the CPU the look adds the stain painter (every static ball
// the view lays raises the tissue's stain attribute around it), the drape's blood (a drip
// stain painted into the soak texture for every drop that lands on the floor, the puddles'
// wicking and their soaked patches) and two uniform writes per view. Side by side in one
// run: BleedingView.update(1/60) on the default organ (the CT liver, a floor under it) with
// and without them, each from a fresh bleeding with a front already running.
import { readFileSync } from "node:fs";
import { MeshBasicMaterial, Vector3 } from "three";
import { bench, describe } from "vitest";
import { Bleeding, initNode, Surface, type Vec3 } from "../../web/src/core/node.js";
import { BleedingView } from "../../web/src/render/BleedingView.js";
import { setBloodAgeScale, setBloodTime } from "../../web/src/render/materials.js";
import { DrapeSoak } from "../../web/src/render/drapeSoak.js";
import { FloorPools } from "../../web/src/render/FloorPools.js";
import { TissueStain } from "../../web/src/render/stain.js";
import { geometryFromMesh } from "../../web/src/render/surfaceGeometry.js";

await initNode();

const surface = Surface.fromBytes(readFileSync(new URL("../../public/organ.glb", import.meta.url)));
const FRAME = 1 / 60;
const FRAMES = 600;

/** The highest vertex that faces up: a cut there runs a long way. */
function topCut(): Vec3 {
  const { positions, normals } = surface.mesh();
  let best = 0;
  for (let v = 0; v < positions.length / 3; v++) {
    if (normals[3 * v + 1] > 0.7 && positions[3 * v + 1] > positions[3 * best + 1]) best = v;
  }
  return [positions[3 * best], positions[3 * best + 1], positions[3 * best + 2]];
}
const CUT = topCut();
/** The floor: the lowest vertex's height (drops that fall off land there, as on the demo's drape). */
const FLOOR_Y = (() => {
  const { positions } = surface.mesh();
  let low = Infinity;
  for (let v = 1; v < positions.length; v += 3) low = Math.min(low, positions[v]);
  return low;
})();

interface Run {
  bleeding: Bleeding;
  view: BleedingView;
  pools: FloorPools | null;
}

function start(withLook: boolean): Run {
  const bleeding = new Bleeding(surface, { floor: { point: [0, FLOOR_Y, 0], normal: [0, 1, 0] } });
  const view = new BleedingView(bleeding, { surface });
  let pools: FloorPools | null = null;
  if (withLook) {
    const stain = new TissueStain(geometryFromMesh(surface.mesh()));
    const drape = new DrapeSoak(0.35);
    const floor = new FloorPools(new MeshBasicMaterial(), (at, volume, seed) =>
      drape.soak(at.x, at.z, volume, 1, seed),
    );
    floor.position.set(0, FLOOR_Y, 0);
    floor.updateMatrixWorld();
    pools = floor;
    view.stainSink = {
      stainBalls: (balls) => stain.paintBalls(balls),
      stainSplash: (e) => {
        if (e.kind === "land") stain.paintSplash(e.position, e.volume);
        else {
          drape.drip(e.position[0], e.position[2], e.volume, 1);
          floor.land(new Vector3(e.position[0], 0, e.position[2]), e.volume, e.time);
        }
      },
    };
  }
  view.addSource(CUT);
  for (let i = 0; i < 20; i++) view.update(1 / 20);
  return { bleeding, view, pools };
}

function frameBench(withLook: boolean) {
  let run: Run | null = null;
  const free = () => {
    run?.view.dispose();
    run?.bleeding.free();
    run = null;
  };
  const frame = withLook
    ? () => {
        run!.view.update(FRAME);
        run!.pools?.update(run!.bleeding.time);
        setBloodTime(run!.view.material, run!.bleeding.time);
        setBloodAgeScale(run!.view.material, 1);
      }
    : () => run!.view.update(FRAME);
  return {
    fn: frame,
    options: {
      time: 0,
      iterations: FRAMES,
      warmupTime: 0,
      warmupIterations: 5,
      setup: () => {
        free();
        run = start(withLook);
      },
      teardown: free,
    },
  };
}

describe("one frame on the CT liver (1/60 s, one moving front): the look's CPU share", () => {
  const plain = frameBench(false);
  const look = frameBench(true);
  bench("(a) BleedingView.update", plain.fn, plain.options);
  bench("(b) BleedingView.update + stain painter + drape soak and puddles + age uniforms", look.fn, look.options);
});
