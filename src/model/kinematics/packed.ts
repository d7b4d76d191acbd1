// Packs readable poses and coordinates into the flat arrays the compiled path update takes.
import { fromMat3 } from '../math/quat.ts';
import type { Transform } from '../math/transform.ts';
import type { Model } from '../schema.ts';
import type { BodyPoses } from './forward.ts';
import { POSE_STRIDE } from './layout.ts';
import { coordinateVector, kinematicTree } from './tree.ts';

/** Poses of the bodies in bodyOrder in the POSE_STRIDE layout (px, py, pz, qx, qy, qz, qw). */
export function packBodyPoses(poses: BodyPoses, bodyOrder: readonly string[]): Float64Array {
  return packPoses(
    bodyOrder.map((name) => {
      const pose = poses[name];
      if (!pose) throw new Error(`no pose for body ${name}`);
      return pose;
    }),
  );
}

/** These transforms in the POSE_STRIDE layout, in their order, into out (a new array by default). */
export function packPoses(
  poses: readonly Transform[],
  out: Float64Array = new Float64Array(POSE_STRIDE * poses.length),
): Float64Array {
  poses.forEach((pose, i) => {
    const o = POSE_STRIDE * i;
    const q = fromMat3(pose.rotation);
    out[o] = pose.translation.x;
    out[o + 1] = pose.translation.y;
    out[o + 2] = pose.translation.z;
    out[o + 3] = q.x;
    out[o + 4] = q.y;
    out[o + 5] = q.z;
    out[o + 6] = q.w;
  });
  return out;
}

/** Coordinate values in coordinateOrder; names missing from q take the model default. */
export function packCoordinates(
  model: Model,
  q: Readonly<Record<string, number>>,
  coordinateOrder: readonly string[],
): Float64Array {
  const tree = kinematicTree(model);
  const all = coordinateVector(tree, q);
  return Float64Array.from(coordinateOrder, (name) => {
    const i = tree.coordinateIndex.get(name);
    if (i === undefined) throw new Error(`unknown coordinate ${name}`);
    return all[i]!;
  });
}
