import { beforeAll, describe, expect, it } from "vitest";
import { BALL_STRIDE, Bleeding, defaultBleedingOptions, initNode, Surface } from "../../web/src/core/node.js";
import { bowl, onBowl, slope } from "../meshes.js";

beforeAll(initNode);

function withSurface(arrays: { positions: number[]; indices: number[] }, body: (s: Surface) => void) {
  const surface = Surface.fromArrays(arrays.positions, arrays.indices);
  try {
    body(surface);
  } finally {
    surface.free();
  }
}

describe("Bleeding", () => {
  it("is frame-rate independent: 60 steps of 1/60 s match one step of 1 s", () =>
    withSurface(bowl(), (surface) => {
      const [fine, coarse] = [new Bleeding(surface), new Bleeding(surface)];
      fine.addSource(onBowl(0.07, 0.02));
      coarse.addSource(onBowl(0.07, 0.02));
      for (let i = 0; i < 60; i++) fine.step(1 / 60);
      coarse.step(1);
      const [a, b] = [fine.droplet(0), coarse.droplet(0)];
      const spacing = 0.002 / 4;
      expect(Math.hypot(...a.position.map((v, i) => v - b.position[i]))).toBeLessThan(spacing);
      fine.free();
      coarse.free();
    }));

  it("sends each groove ball once, spaced at most radius/3", () =>
    withSurface(slope(), (surface) => {
      const bleeding = new Bleeding(surface, { ballRadius: 0.003, ballSpacing: 0.001 });
      const id = bleeding.addSource([0, 1, -0.09]);
      const all: number[] = [];
      for (let i = 0; i < 20; i++) {
        bleeding.step(0.1);
        all.push(...bleeding.takeNewBalls(id));
      }
      expect(bleeding.takeNewBalls(id).length).toBe(0);
      const count = all.length / BALL_STRIDE;
      expect(count).toBeGreaterThan(20);
      for (let k = 1; k < count; k++) {
        const gap = Math.hypot(...[0, 1, 2].map((c) => all[k * BALL_STRIDE + c] - all[(k - 1) * BALL_STRIDE + c]));
        expect(gap).toBeLessThanOrEqual(0.001 + 1e-6);
      }
      bleeding.free();
    }));

  it("reports the front droplet and its stop", () =>
    withSurface(bowl(), (surface) => {
      const bleeding = new Bleeding(surface);
      bleeding.addSource(onBowl(0.05, 0));
      bleeding.step(0.2);
      const moving = bleeding.droplet(0);
      expect(moving.stop).toBeNull();
      expect(moving.speed).toBeGreaterThan(0);
      expect(moving.position[0]).toBeLessThan(0.05);
      expect(moving.radius).toBeCloseTo(1.6 * 0.002, 12); // the front is larger than a groove ball
      bleeding.step(100);
      const stopped = bleeding.droplet(0);
      expect(stopped.stop).toBe("minimum");
      expect(stopped.speed).toBe(0);
      bleeding.free();
    }));

  it("bleeds from several sources at once and clears them", () =>
    withSurface(bowl(), (surface) => {
      const bleeding = new Bleeding(surface);
      bleeding.addSource(onBowl(0.05, 0));
      bleeding.addSource(onBowl(-0.05, 0.03));
      bleeding.step(0.5);
      expect(bleeding.sourceCount).toBe(2);
      expect(bleeding.droplet(0).position[0]).toBeGreaterThan(0);
      expect(bleeding.droplet(1).position[0]).toBeLessThan(0);
      bleeding.clear();
      expect(bleeding.sourceCount).toBe(0);
      bleeding.free();
    }));

  it("reports its resolved options with defaults derived from the ball radius", () =>
    withSurface(bowl(), (surface) => {
      const bleeding = new Bleeding(surface, { ballRadius: 0.004, c2: 1.2 });
      const options = bleeding.options;
      expect(options).toMatchObject({ ballRadius: 0.004, c2: 1.2, c1: 0.04, speedModel: "closed-form" });
      expect(options.ballSpacing).toBeCloseTo(0.001, 15);
      expect(options.dropletRadius).toBeCloseTo(0.0064, 15);
      bleeding.setGravity([1, -1, 0]);
      expect(bleeding.options.gravity).toEqual([1, -1, 0]);
      bleeding.free();
    }));

  it("publishes the defaults a Bleeding made without options uses", () =>
    withSurface(bowl(), (surface) => {
      const bleeding = new Bleeding(surface);
      expect(defaultBleedingOptions()).toEqual(bleeding.options);
      expect(defaultBleedingOptions()).toMatchObject({ c1: 0.04, c2: 0.8, ballRadius: 0.002, gravity: [0, -1, 0] });
      bleeding.free();
    }));

  it("refuses bad input with messages and keeps working", () =>
    withSurface(bowl(), (surface) => {
      expect(() => new Bleeding(surface, { ballRadius: 0.003, ballSpacing: 0.002 })).toThrow(/ballSpacing/);
      expect(() => new Bleeding(surface, { speedModel: "sideways" as never })).toThrow(/options/);
      const bleeding = new Bleeding(surface, { speedModel: "inertial" });
      expect(() => bleeding.droplet(3)).toThrow(/no bleeding source 3/);
      expect(() => bleeding.step(NaN)).toThrow(/dt/);
      expect(() => bleeding.setGravity([0, 0, 0])).toThrow(/gravity/);
      bleeding.addSource(onBowl(0.05, 0));
      bleeding.step(0.1);
      expect(bleeding.droplet(0).travelled).toBeGreaterThan(0);
      bleeding.free();
    }));
});
