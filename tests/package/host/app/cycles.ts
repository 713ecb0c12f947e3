// 100 create / load / cut / bleed / remove cycles of one <bloodstream-organ>, measuring the
// WASM memory and what the shared renderer holds after each (the test reads `cycles`).
import { wasmMemoryBytes } from "bloodstream";
import { sharedRenderer, type BloodstreamOrgan } from "bloodstream/element";

interface Sample {
  cycle: number;
  wasm: number;
  contexts: number;
  geometries: number;
  balls: number;
}

const nextFrame = () => new Promise((resolve) => requestAnimationFrame(resolve));

async function cycle(stage: HTMLElement, n: number): Promise<Sample> {
  const organ = document.createElement("bloodstream-organ") as BloodstreamOrgan;
  organ.src = "../../models/liver-smooth.obj";
  const loaded = new Promise((resolve, reject) => {
    organ.addEventListener("load", resolve, { once: true });
    organ.addEventListener("error", (e) => reject(new Error(e.detail.message)), { once: true });
  });
  stage.append(organ);
  await loaded;
  const { min, max } = organ.info!.bbox;
  organ.cut([(min[0] + max[0]) / 2, max[1], (min[2] + max[2]) / 2]); // the top of the organ
  while ((organ.stats()?.balls ?? 0) < 3) await nextFrame();
  const balls = organ.stats()!.balls;
  const { contexts, geometries } = sharedRenderer.memory; // while it is shown
  organ.remove();
  return { cycle: n, wasm: wasmMemoryBytes(), contexts, geometries, balls };
}

async function run(count: number): Promise<Sample[]> {
  const stage = document.getElementById("stage")!;
  const samples: Sample[] = [];
  for (let n = 1; n <= count; n++) samples.push(await cycle(stage, n));
  return samples;
}

Object.assign(window, { cycles: run });
