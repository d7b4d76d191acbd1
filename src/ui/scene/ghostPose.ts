// The target pose's body frames for the scene's ghost: the ragdoll's body frames (posesAt, forward kinematics
// of the model) at the pose controller's targets over the pose the body started in, packed as a frame's bodies.

import { BODY_STRIDE } from '../../host/protocol.ts';
import { fromMat3 } from '../../model/math/quat.ts';
import { posesAt, type RagdollSpec } from '../../model/ragdoll/spec.ts';
import { LIFT_HEIGHT, standingPose } from '../../model/ragdoll/standing.ts';
import type { Model } from '../../model/schema.ts';

/**
 * Body poses (px, py, pz, qx, qy, qz, qw per body, in the ragdoll's body order, which is the frame's) of
 * `start` with `targets` over it (coordinate -> rad or m, OpenSim names). Head and arms ride on the torso. With
 * `planted` (the body standing on its feet), the pose is moved so that its feet stand where the start's stood.
 */
export function ghostPoses(
  model: Model,
  spec: RagdollSpec,
  start: Readonly<Record<string, number>>,
  targets: Readonly<Record<string, number>>,
  out = new Float32Array(BODY_STRIDE * spec.bodies.length),
  planted = false,
): Float32Array {
  // Standing, the ankles and the pelvis's pitch are the balance's: the ghost leans as the controller will, its
  // soles flat and its COM over the feet.
  const posed = { ...start, ...targets };
  const poses = posesAt(model, spec, planted ? standingPose(model, spec, undefined, posed) : posed);
  let dx = 0;
  let dy = 0;
  let dz = 0;
  if (planted) {
    // Standing where the start's feet stood: both feet's average, or the support foot's alone where the targets
    // lift the other (it ends more than LIFT_HEIGHT higher), as the stance plans it.
    const before = posesAt(model, spec, start);
    const all = spec.bodies.flatMap((b, i) => (b.name.startsWith('foot_') ? [i] : []));
    const lowest = Math.min(...all.map((f) => poses[f]!.translation.y));
    const feet = all.filter((f) => poses[f]!.translation.y - lowest <= LIFT_HEIGHT);
    for (const f of feet) {
      dx += (before[f]!.translation.x - poses[f]!.translation.x) / feet.length;
      dy += (before[f]!.translation.y - poses[f]!.translation.y) / feet.length;
      dz += (before[f]!.translation.z - poses[f]!.translation.z) / feet.length;
    }
  }
  poses.forEach((pose, i) => {
    const q = fromMat3(pose.rotation);
    const t = pose.translation;
    out.set([t.x + dx, t.y + dy, t.z + dz, q.x, q.y, q.z, q.w], BODY_STRIDE * i);
  });
  return out;
}
