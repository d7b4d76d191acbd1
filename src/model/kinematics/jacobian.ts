// How points move per unit rate of one coordinate: the column of a point's Jacobian, analytically.
import { transformPoint, transformVector } from '../math/transform.ts';
import type { Vec3 } from '../math/vec3.ts';
import { add, cross, scale, sub, ZERO } from '../math/vec3.ts';
import type { TreePoses } from './forward.ts';
import { solveTree } from './forward.ts';
import { jointRates, jointSpeedRates, jointTransform, jointUses } from './joint.ts';
import { couplingVector, isInSubtree, type KinematicTree } from './tree.ts';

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

/**
 * Every body's velocity in ground (tree order, ground first) at coordinates q for generalized speeds u (tree
 * order; a dependent coordinate's own is ignored: it follows its coupler): the angular velocity and the velocity
 * of the body frame's origin, summed over the coordinates' motions per unit speed (OpenSim's speeds: a Ball's or
 * Free's rotation as angular velocity).
 */
export function bodyVelocities(
  tree: KinematicTree,
  q: ArrayLike<number>,
  u: ArrayLike<number>,
): { angular: Vec3; linear: Vec3 }[] {
  const poses = solveTree(tree, q);
  const out = poses.bodies.map(() => ({ angular: ZERO, linear: ZERO }));
  for (let c = 0; c < tree.coordinates.length; c++) {
    if (u[c] === 0 || tree.dependent[c] === 1) continue;
    const coupled = couplingVector(tree, q, c);
    coupled.forEach((rate, k) => {
      if (rate === 0) return;
      const speed = u[c]! * rate;
      for (const m of coordinateMotions(tree, poses, q, k, true)) {
        for (let b = 1; b < out.length; b++) {
          if (!isInSubtree(tree, m.child, b)) continue;
          const o = poses.bodies[b]!.translation;
          const v = add(cross(m.angular, sub(o, m.origin)), m.linear);
          out[b] = {
            angular: add(out[b]!.angular, scale(m.angular, speed)),
            linear: add(out[b]!.linear, scale(v, speed)),
          };
        }
      }
    });
  }
  return out;
}
