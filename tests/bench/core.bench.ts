// Core costs: loading an organ, tracing from random points, and a frame of
// bleeding early and late in a long groove (the cost must not grow with it).
import { readFileSync } from "node:fs";
import { bench, describe } from "vitest";
import { Bleeding, initNode, Surface, trace, type Vec3 } from "../../web/src/core/node.js";
import { corpusPath } from "../corpus.js";

await initNode();
const liverBytes = readFileSync(corpusPath("organs/openhelp/Liver.stl"));
const liver = Surface.fromBytes(liverBytes);
const { min, max } = liver.info().bbox;

/** Deterministic points inside the organ's box. */
function randomPoints(count: number, seed = 7): Vec3[] {
  let s = seed;
  const next = () => ((s = (s * 1103515245 + 12345) % 2147483648) / 2147483648);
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

/** A bleeding whose 8 fronts have already run `seconds` (a long groove behind them). */
function bleedingAfter(seconds: number): Bleeding {
  const bleeding = new Bleeding(liver, { c1: 40, ballRadius: 2, ballSpacing: 0.5 }); // the STL is in mm
  for (const p of starts.slice(0, 8)) bleeding.addSource(p);
  for (let t = 0; t < seconds; t += 1 / 60) bleeding.step(1 / 60);
  return bleeding;
}

describe("one 1/60 s frame of 8 bleeding sources", () => {
  const early = bleedingAfter(0.1);
  const late = bleedingAfter(1.5);
  const frame = (b: Bleeding) => {
    b.step(1 / 60);
    for (let s = 0; s < b.sourceCount; s++) b.takeNewBalls(s);
  };
  bench("early (short grooves)", () => frame(early));
  bench("late (long grooves)", () => frame(late));
});
