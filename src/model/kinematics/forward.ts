// Forward kinematics: every body's pose in ground from the coordinates, as OpenSim composes it:
// X_G,child = X_G,parent * X_parent,F * X_FM(q) * inverse(X_child,M).
import { compose, IDENTITY_TRANSFORM, inverse, type Transform } from '../math/transform.ts';
import type { AnyModel } from '../schema.ts';
import { jointTransform } from './joint.ts';
import { coordinateVector, type KinematicTree, kinematicTree } from './tree.ts';

/** Pose in ground of every body, by name, ground included. */
export type BodyPoses = Readonly<Record<string, Transform>>;

/** Poses in tree order (index 0 ground) and each joint's F frame in ground, for coordinates in tree order. */
export interface TreePoses {
  readonly bodies: readonly Transform[];
  /** Per joint (tree.joints order): the parent offset frame F in ground. */
  readonly jointFrames: readonly Transform[];
}

export function solveTree(tree: KinematicTree, q: ArrayLike<number>): TreePoses {
  const bodies: Transform[] = new Array(tree.bodies.length);
  const jointFrames: Transform[] = new Array(tree.joints.length);
  bodies[0] = IDENTITY_TRANSFORM;
  tree.joints.forEach((j, k) => {
    const parent = bodies[tree.bodyIndex.get(j.parent)!]!;
    const frame = compose(parent, j.parentOffset);
    jointFrames[k] = frame;
    bodies[tree.bodyIndex.get(j.child)!] = compose(
      compose(frame, jointTransform(j, q)),
      inverse(j.childOffset),
    );
  });
  return { bodies, jointFrames };
}

/** Every body's pose in ground (ground included); coordinates missing from `q` take their default. */
export function forwardKinematics(model: AnyModel, q: Readonly<Record<string, number>>): BodyPoses {
  const tree = kinematicTree(model);
  const { bodies } = solveTree(tree, coordinateVector(tree, q));
  return Object.fromEntries(tree.bodies.map((name, i) => [name, bodies[i]!]));
}
