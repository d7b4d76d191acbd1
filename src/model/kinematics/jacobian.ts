// How points move per unit rate of one coordinate: the column of a point's Jacobian, analytically.
import { transformPoint, transformVector } from '../math/transform.ts';
import type { Vec3 } from '../math/vec3.ts';
import { add, cross, sub, ZERO } from '../math/vec3.ts';
import type { TreePoses } from './forward.ts';
import { jointRates, jointSpeedRates, jointTransform, jointUses } from './joint.ts';
import { isInSubtree, type KinematicTree } from './tree.ts';

/** One joint's share of a coordinate's motion, in ground: everything beyond `child` turns and slides. */
export interface CoordinateMotion {
  /** Body index of the joint's child: the motion moves this body and every body beyond it. */
  readonly child: number;
  readonly angular: Vec3;
  /** The joint's M frame origin in ground (the point `linear` is the velocity of). */
  readonly origin: Vec3;
  readonly linear: Vec3;
}

/**
 * The motion of the tree per unit rate of coordinate c, at coordinates q (tree order) and their poses; with
 * `perSpeed`, per unit generalized speed instead (differs for Ball and Free rotations: see jointSpeedRates).
 */
export function coordinateMotions(
  tree: KinematicTree,
  poses: TreePoses,
  q: ArrayLike<number>,
  c: number,
  perSpeed = false,
): CoordinateMotion[] {
  const motions: CoordinateMotion[] = [];
  tree.joints.forEach((j, k) => {
    if (!jointUses(j, c)) return;
    const frame = poses.jointFrames[k]!;
    const rates = perSpeed ? jointSpeedRates(j, q, c) : jointRates(j, q, c);
    motions.push({
      child: tree.bodyIndex.get(j.child)!,
      angular: transformVector(frame, rates.angular),
      origin: transformPoint(frame, jointTransform(j, q).translation),
      linear: transformVector(frame, rates.linear),
    });
  });
  return motions;
}

/** Velocity in ground of point p (in ground, fixed on `body`) per unit rate of the coordinate. */
export function pointRate(
  tree: KinematicTree,
  motions: readonly CoordinateMotion[],
  body: number,
  p: Vec3,
): Vec3 {
  let v = ZERO;
  for (const m of motions) {
    if (isInSubtree(tree, m.child, body)) v = add(v, add(cross(m.angular, sub(p, m.origin)), m.linear));
  }
  return v;
}
