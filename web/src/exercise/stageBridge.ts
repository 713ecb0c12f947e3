// The exercise's view of the organ stage: the layers' Bleedings (each layer's BleedingView
// sits in the model group and holds its Bleeding), cutting through the stage, and world
// down in the model's frame computed exactly as a BleedingView does (so the logged
// gravity is the one the core got).
import { Matrix4, Vector3 } from "three";
import type { FlowOptions } from "../core/stream.js";
import type { Vec3 } from "../core/types.js";
import { BleedingView } from "../render/BleedingView.js";
import type { CutOptions, OrganStage } from "../stage/OrganStage.js";
import type { ExerciseStage } from "./Exercise.js";

const WORLD_DOWN = new Vector3(0, -1, 0);

export function stageBridge(stage: OrganStage, cutOptions: () => CutOptions): ExerciseStage {
  return {
    bleedings: () => views(stage).map((v) => v.bleeding),
    cut: (at: Vec3, flow: FlowOptions) => stage.cut(at, flow),
    cutOptions,
    down: () => {
      stage.model.updateWorldMatrix(true, false);
      const d = WORLD_DOWN.clone().transformDirection(new Matrix4().copy(stage.model.matrixWorld).invert());
      return [d.x, d.y, d.z];
    },
  };
}

/** The layers' views, oldest first (Layers adds each to the model group as it makes it). */
function views(stage: OrganStage): BleedingView[] {
  return stage.model.children.filter((c): c is BleedingView => c instanceof BleedingView);
}
