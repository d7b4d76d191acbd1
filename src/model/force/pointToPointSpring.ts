// OpenSim's PointToPointSpring (opensim-core OpenSim/Simulation/Model/PointToPointSpring.cpp), which adds Simbody's
// Force::TwoPointLinearSpring (simbody Simbody/src/Force.cpp, TwoPointLinearSpringImpl::calcForce): with the
// stations s1 = R_GB1 point1, s2 = R_GB2 point2 in ground and r = (o2 + s2) - (o1 + s1), d = |r|,
//   f1 = k (d - restLength) / d * r      on body 1 at its station, -f1 on body 2 at its own,
// as force and torque about each body's origin (s x f). Like Simbody's, it has no direction at d = 0 (NaN there).
import { addForceWithArm } from '../kinematics/bodyPoint.ts';
import { POSE_STRIDE } from '../kinematics/layout.ts';
import { rotateInto } from '../math/quat.ts';
import type { PointToPointSpring } from '../schema.ts';

/** A PointToPointSpring on the bodies of a pose array (indices; -1: the ground). */
export interface SpringOnBodies {
  readonly body1: number;
  readonly body2: number;
  readonly point1: readonly [number, number, number];
  readonly point2: readonly [number, number, number];
  readonly stiffness: number;
  readonly restLength: number;
}

export function springOnBodies(s: PointToPointSpring, bodyIndex: (body: string) => number): SpringOnBodies {
  return {
    body1: bodyIndex(s.body1),
    body2: bodyIndex(s.body2),
    point1: s.point1,
    point2: s.point2,
    stiffness: s.stiffness,
    restLength: s.restLength,
  };
}

/** Scratch: the two stations in ground. */
const station = new Float64Array(6);

/** A body's station (point in its frame) rotated into ground at out[o..o+2]; the ground's is the point itself. */
function stationInGround(
  poses: Float64Array,
  body: number,
  p: readonly number[],
  out: Float64Array,
  o: number,
) {
  if (body < 0) {
    out[o] = p[0]!;
    out[o + 1] = p[1]!;
    out[o + 2] = p[2]!;
    return;
  }
  const q = POSE_STRIDE * body;
  rotateInto(poses[q + 3]!, poses[q + 4]!, poses[q + 5]!, poses[q + 6]!, p[0]!, p[1]!, p[2]!, out, o);
}

/**
 * Adds the spring's force to the bodies' wrenches (WRENCH_STRIDE: force, torque about the body's origin, in
 * ground) at the poses (POSE_STRIDE: origin, quaternion); the ground's share is dropped. Returns the tension
 * k (d - restLength), N.
 */
export function addSpringWrenches(s: SpringOnBodies, poses: Float64Array, wrenches: Float64Array): number {
  const st = station;
  stationInGround(poses, s.body1, s.point1, st, 0);
  stationInGround(poses, s.body2, s.point2, st, 3);
  const o1 = POSE_STRIDE * s.body1;
  const o2 = POSE_STRIDE * s.body2;
  const p1x = (s.body1 < 0 ? 0 : poses[o1]!) + st[0]!;
  const p1y = (s.body1 < 0 ? 0 : poses[o1 + 1]!) + st[1]!;
  const p1z = (s.body1 < 0 ? 0 : poses[o1 + 2]!) + st[2]!;
  const p2x = (s.body2 < 0 ? 0 : poses[o2]!) + st[3]!;
  const p2y = (s.body2 < 0 ? 0 : poses[o2 + 1]!) + st[4]!;
  const p2z = (s.body2 < 0 ? 0 : poses[o2 + 2]!) + st[5]!;
  const rx = p2x - p1x;
  const ry = p2y - p1y;
  const rz = p2z - p1z;
  // Simbody's Vec3::norm: the square root of the sum of squares.
  const d = Math.sqrt(rx * rx + ry * ry + rz * rz);
  const tension = s.stiffness * (d - s.restLength);
  const c = tension / d;
  const fx = c * rx;
  const fy = c * ry;
  const fz = c * rz;
  // Body 2 takes -f at its station (negation is exact, so -(s x f) = s x -f).
  addForceWithArm(wrenches, s.body1, st[0]!, st[1]!, st[2]!, fx, fy, fz);
  addForceWithArm(wrenches, s.body2, st[3]!, st[4]!, st[5]!, -fx, -fy, -fz);
  return tension;
}
