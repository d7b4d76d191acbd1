// The body actuators' forces, tension = optimalForce * control (OpenSim's computeActuation):
// - PointActuator (opensim-core OpenSim/Actuators/PointActuator.cpp, implProduceForces): tension along
//   UnitVec3(direction), in the body's frame (then R_GB d) or in ground (force_is_global), at the point, of the
//   body (then R_GB p from its origin) or a station of ground (point_is_global);
// - PointToPointActuator and PistonActuator (OpenSim/Actuators/PointToPointActuator.cpp,
//   OpenSim/Examples/CustomActuatorExample/PistonActuator.cpp): with the points in ground pA, pB (the bodies'
//   stations, or ground points as given when points_are_global), tension along UnitVec3(pA - pB) on body A at pA
//   and its negative on body B at pB; a ControllableSpring (OpenSim/Examples/CustomActuatorExample/
//   ControllableSpring.h) the same with the tension (restLength - |pA - pB|) times optimalForce * control;
// - TorqueActuator (OpenSim/Actuators/TorqueActuator.cpp): tension (N m) about UnitVec3(axis), in ground or in body
//   A's frame (torque_is_global false), on body A and its negative on body B.
// Each as force and torque about the body's origin, in ground; the ground's share is dropped.
import { addForceWithArm } from '../kinematics/bodyPoint.ts';
import { POSE_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import { rotateInto } from '../math/quat.ts';
import type { BodyActuator } from '../schema.ts';

/** A body actuator on the bodies of a pose array (indices; -1: the ground). */
export type BodyActuatorOnBodies =
  | {
      readonly kind: 'point';
      readonly body: number;
      readonly point: readonly [number, number, number];
      readonly pointIsGlobal: boolean;
      /** The direction made unit, as SimTK::UnitVec3 makes it. */
      readonly direction: readonly [number, number, number];
      readonly forceIsGlobal: boolean;
      readonly optimalForce: number;
    }
  | {
      readonly kind: 'twoPoints';
      readonly bodyA: number;
      readonly pointA: readonly [number, number, number];
      readonly bodyB: number;
      readonly pointB: readonly [number, number, number];
      readonly pointsAreGlobal: boolean;
      readonly optimalForce: number;
      /** A ControllableSpring's rest length (m), else null. */
      readonly restLength: number | null;
    }
  | {
      readonly kind: 'torque';
      readonly bodyA: number;
      readonly bodyB: number;
      /** The axis made unit. */
      readonly axis: readonly [number, number, number];
      readonly torqueIsGlobal: boolean;
      readonly optimalForce: number;
    };

/** SimTK::UnitVec3(v): v / v.norm(), the norm the square root of the sum of squares. */
function unit([x, y, z]: readonly [number, number, number]): [number, number, number] {
  const n = Math.sqrt(x * x + y * y + z * z);
  return [x / n, y / n, z / n];
}

export function bodyActuatorOnBodies(
  a: BodyActuator,
  bodyIndex: (body: string) => number,
): BodyActuatorOnBodies {
  if (a.kind === 'twoPoints') {
    return {
      kind: 'twoPoints',
      bodyA: bodyIndex(a.bodyA),
      pointA: a.pointA,
      bodyB: bodyIndex(a.bodyB),
      pointB: a.pointB,
      pointsAreGlobal: a.pointsAreGlobal,
      optimalForce: a.optimalForce,
      restLength: a.restLength ?? null,
    };
  }
  if (a.kind === 'torque') {
    return {
      kind: 'torque',
      bodyA: bodyIndex(a.bodyA),
      bodyB: bodyIndex(a.bodyB),
      axis: unit(a.axis),
      torqueIsGlobal: a.torqueIsGlobal,
      optimalForce: a.optimalForce,
    };
  }
  return {
    kind: 'point',
    body: bodyIndex(a.body),
    point: a.point,
    pointIsGlobal: a.pointIsGlobal,
    direction: unit(a.direction),
    forceIsGlobal: a.forceIsGlobal,
    optimalForce: a.optimalForce,
  };
}

/** Scratch: two vectors in ground. */
const s = new Float64Array(6);

/** Body b's vector v (its frame) rotated into ground at s[o..o+2]; the ground's is v itself. */
function toGround(poses: Float64Array, b: number, v: readonly number[], o: number): void {
  if (b < 0) {
    s[o] = v[0]!;
    s[o + 1] = v[1]!;
    s[o + 2] = v[2]!;
    return;
  }
  const q = POSE_STRIDE * b;
  rotateInto(poses[q + 3]!, poses[q + 4]!, poses[q + 5]!, poses[q + 6]!, v[0]!, v[1]!, v[2]!, s, o);
}

/**
 * Adds the actuator's forces at this control to the bodies' wrenches (WRENCH_STRIDE: force, torque about each
 * body's origin, in ground) at the poses (POSE_STRIDE). Returns its tension, optimalForce * control (N; a
 * ControllableSpring's times its rest length less its length).
 */
export function addBodyActuatorWrenches(
  a: BodyActuatorOnBodies,
  control: number,
  poses: Float64Array,
  wrenches: Float64Array,
): number {
  let tension = a.optimalForce * control;
  if (a.kind === 'point') {
    if (a.body < 0) return tension;
    const q = POSE_STRIDE * a.body;
    if (a.forceIsGlobal) {
      s[0] = a.direction[0];
      s[1] = a.direction[1];
      s[2] = a.direction[2];
    } else toGround(poses, a.body, a.direction, 0);
    if (a.pointIsGlobal) {
      s[3] = a.point[0] - poses[q]!;
      s[4] = a.point[1] - poses[q + 1]!;
      s[5] = a.point[2] - poses[q + 2]!;
    } else toGround(poses, a.body, a.point, 3);
    addForceWithArm(wrenches, a.body, s[3]!, s[4]!, s[5]!, tension * s[0]!, tension * s[1]!, tension * s[2]!);
    return tension;
  }
  if (a.kind === 'torque') {
    if (a.torqueIsGlobal) {
      s[0] = a.axis[0];
      s[1] = a.axis[1];
      s[2] = a.axis[2];
    } else toGround(poses, a.bodyA, a.axis, 0);
    addTorque(wrenches, a.bodyA, tension * s[0]!, tension * s[1]!, tension * s[2]!);
    addTorque(wrenches, a.bodyB, -tension * s[0]!, -tension * s[1]!, -tension * s[2]!);
    return tension;
  }
  // The points' arms from their bodies' origins (s) and the points in ground.
  const oA = POSE_STRIDE * a.bodyA;
  const oB = POSE_STRIDE * a.bodyB;
  const originA = (k: number) => (a.bodyA < 0 ? 0 : poses[oA + k]!);
  const originB = (k: number) => (a.bodyB < 0 ? 0 : poses[oB + k]!);
  let ax: number;
  let ay: number;
  let az: number;
  let bx: number;
  let by: number;
  let bz: number;
  if (a.pointsAreGlobal) {
    [ax, ay, az] = a.pointA;
    [bx, by, bz] = a.pointB;
    s[0] = ax - originA(0);
    s[1] = ay - originA(1);
    s[2] = az - originA(2);
    s[3] = bx - originB(0);
    s[4] = by - originB(1);
    s[5] = bz - originB(2);
  } else {
    toGround(poses, a.bodyA, a.pointA, 0);
    toGround(poses, a.bodyB, a.pointB, 3);
    ax = originA(0) + s[0]!;
    ay = originA(1) + s[1]!;
    az = originA(2) + s[2]!;
    bx = originB(0) + s[3]!;
    by = originB(1) + s[4]!;
    bz = originB(2) + s[5]!;
  }
  const rx = ax - bx;
  const ry = ay - by;
  const rz = az - bz;
  // UnitVec3(pA - pB): NaN where the points meet, as Simbody's.
  const n = Math.sqrt(rx * rx + ry * ry + rz * rz);
  // ControllableSpring: (rest_length - length) * stiffness, its stiffness computeActuation's.
  if (a.restLength !== null) tension = (a.restLength - n) * tension;
  const fx = tension * (rx / n);
  const fy = tension * (ry / n);
  const fz = tension * (rz / n);
  addForceWithArm(wrenches, a.bodyA, s[0]!, s[1]!, s[2]!, fx, fy, fz);
  addForceWithArm(wrenches, a.bodyB, s[3]!, s[4]!, s[5]!, -fx, -fy, -fz);
  return tension;
}

/** Adds a torque (ground) to body b's wrench; nothing for the ground. */
function addTorque(wrenches: Float64Array, b: number, tx: number, ty: number, tz: number): void {
  if (b < 0) return;
  const k = WRENCH_STRIDE * b + 3;
  wrenches[k] = wrenches[k]! + tx;
  wrenches[k + 1] = wrenches[k + 1]! + ty;
  wrenches[k + 2] = wrenches[k + 2]! + tz;
}
