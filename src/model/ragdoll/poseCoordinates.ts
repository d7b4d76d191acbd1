// The coordinates the pose controller drives, with their ranges, from the model alone (no Simulation, no
// Rapier), so the page can build its target sliders with the names and limits the worker's controller uses:
// every ragdoll coordinate a muscle crosses, the pelvis's excepted (hips, knees, ankles, lumbar). Ranges are
// the ragdoll's joint ranges (gait2392's, hip adduction cut to +-78 deg: src/model/ragdoll/spec.ts).
import { coordinatesCrossing } from '../path/crossing.ts';
import type { Model } from '../schema.ts';
import { buildRagdollSpec, type RagdollSpec } from './spec.ts';

export interface PoseCoordinate {
  readonly name: string;
  /** [min, max], rad. */
  readonly range: readonly [number, number];
}

export function poseCoordinates(model: Model, spec: RagdollSpec = buildRagdollSpec(model)): PoseCoordinate[] {
  const crossed = new Set(model.muscles.flatMap((m) => coordinatesCrossing(model, m)));
  return spec.joints.flatMap((j) =>
    j.coordinates.flatMap((name, k) => (crossed.has(name) ? [{ name, range: j.ranges[k]! }] : [])),
  );
}
