// Node, by package name: load a model with its units guessed and trace a bleed down it.
import { readFile } from "node:fs/promises";
import { initCore, Surface, trace } from "bloodstream";

await initCore();
const surface = Surface.fromBytes(await readFile(new URL("models/liver-smooth.obj", import.meta.url)), {
  units: "auto",
});
const info = surface.info();
const { min, max } = info.bbox;
/** @type {import("bloodstream").Vec3} */
const top = [(min[0] + max[0]) / 2, max[1], (min[2] + max[2]) / 2];
const track = trace(surface, top);
surface.free();
console.log(
  JSON.stringify({
    units: info.units,
    triangles: info.triangles,
    points: track.points.length,
    length: track.length,
    time: track.time,
    stop: track.stop,
  }),
);
