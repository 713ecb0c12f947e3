// Core costs: loading an organ, tracing from random points, and a frame of
// bleeding early and late in a long groove (the cost must not grow with it).
import { readFileSync } from "node:fs";
import { bench, describe } from "vitest";
import { Bleeding, initNode, Surface, trace, type Vec3 } from "../../web/src/core/node.js";
import { corpusPath } from "../corpus.js";
import { lcg } from "../random.js";

await initNode();
const liverBytes = readFileSync(corpusPath("organs/openhelp/Liver.stl"));
const liver = Surface.fromBytes(liverBytes);
const { min, max } = liver.info().bbox;

/** Deterministic points inside the organ's box. */
function randomPoints(count: number, seed = 7): Vec3[] {
  const next = lcg(seed);
  return Array.from({ length: count }, () => [0, 1, 2].map((i) => min[i] + next() * (max[i] - min[i])) as Vec3);
}
const starts = randomPoints(64);

describe("load", () => {
  bench("Liver.stl (30k triangles): parse, weld, adjacency, BVH", () => {
    Surface.fromBytes(liverBytes).free();
  });
});

describe("trace on Liver.stl", () => {
  let i = 0;
  bench("closest point + whole descent", () => {
    trace(liver, starts[i++ % starts.length]);
  });
  bench("closest point only", () => {
    liver.closestPoint(starts[i++ % starts.length]);
  });
});

const MM = { c1: 40, ballRadius: 2, ballSpacing: 0.5 }; // the STL is in millimetres

/** One second of bleeding from 8 fresh cuts at 60 frames per second, balls fetched each frame. */
function bleedOneSecond(frames: number) {
  const bleeding = new Bleeding(liver, MM);
  for (const p of starts.slice(0, 8)) bleeding.addSource(p);
  for (let f = 0; f < frames; f++) {
    bleeding.step(1 / frames);
    for (let s = 0; s < bleeding.sourceCount; s++) bleeding.takeNewBalls(s);
  }
  bleeding.free();
}

describe("1 s of bleeding from 8 cuts (divide by the frame count for a frame)", () => {
  bench("60 frames of 1/60 s", () => bleedOneSecond(60));
  bench("1 frame of 1 s", () => bleedOneSecond(1));
});
