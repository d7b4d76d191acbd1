// Packs readable poses and coordinates into the flat arrays the compiled path update takes.
import { fromMat3 } from '../math/quat.ts';
import type { Model } from '../schema.ts';
import type { BodyPoses } from './forward.ts';
import { POSE_STRIDE } from './layout.ts';
import { coordinateVector, kinematicTree } from './tree.ts';

/** Poses of the bodies in bodyOrder in the POSE_STRIDE layout (px, py, pz, qx, qy, qz, qw). */
export function packBodyPoses(poses: BodyPoses, bodyOrder: readonly string[]): Float64Array {
  const out = new Float64Array(POSE_STRIDE * bodyOrder.length);
  bodyOrder.forEach((name, i) => {
    const pose = poses[name];
    if (!pose) throw new Error(`no pose for body ${name}`);
    const q = fromMat3(pose.rotation);
    out.set(
      [pose.translation.x, pose.translation.y, pose.translation.z, q.x, q.y, q.z, q.w],
      POSE_STRIDE * i,
    );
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
