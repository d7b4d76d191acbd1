// The target pose's body frames for the scene's ghost: the ragdoll's body frames (posesAt, forward kinematics
// of the model) at the pose controller's targets over the pose the body started in, packed as a frame's bodies.

import { BODY_STRIDE } from '../../host/protocol.ts';
import { fromMat3 } from '../../model/math/quat.ts';
import { posesAt, type RagdollSpec } from '../../model/ragdoll/spec.ts';
import type { Model } from '../../model/schema.ts';

/**
 * Body poses (px, py, pz, qx, qy, qz, qw per body, in the ragdoll's body order, which is the frame's) of
 * `start` with `targets` over it (coordinate -> rad or m, OpenSim names). Head and arms ride on the torso.
 */
export function ghostPoses(
  model: Model,
  spec: RagdollSpec,
  start: Readonly<Record<string, number>>,
  targets: Readonly<Record<string, number>>,
  out = new Float32Array(BODY_STRIDE * spec.bodies.length),
): Float32Array {
  posesAt(model, spec, { ...start, ...targets }).forEach((pose, i) => {
    const q = fromMat3(pose.rotation);
    const t = pose.translation;
    out.set([t.x, t.y, t.z, q.x, q.y, q.z, q.w], BODY_STRIDE * i);
  });
  return out;
}
