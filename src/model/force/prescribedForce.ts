// OpenSim's PrescribedForce (opensim-core OpenSim/Simulation/Model/PrescribedForce.cpp, implProduceForces): at
// time t a force F(t) at a point P(t) and a torque T(t), each three functions of time, on one frame of a body:
//   F and T in ground (forceIsGlobal) or in the frame (then R_GF F), P in the frame or in ground (pointIsGlobal),
//   the frame's origin without point functions;
// consumePointForce takes the point to the body (X_BF P) and consumeTorque the torque onto the body, in ground. A
// force on the ground moves nothing and is dropped.
import { compileFunction } from '../function/compile.ts';
import type { ScalarFunction } from '../function/scalarFunction.ts';
import { addForceWithArm } from '../kinematics/bodyPoint.ts';
import { POSE_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import { rotateInto } from '../math/quat.ts';
import { fromFrame } from '../math/transform.ts';
import type { PrescribedForce, TimeVector } from '../schema.ts';

/** A PrescribedForce on the bodies of a pose array (index; -1: the ground), its functions compiled. */
export interface PrescribedForceOnBody {
  readonly body: number;
  /** The frame in the body: its rotation R_BF (row-major) and origin. */
  readonly rotation: Float64Array;
  readonly origin: readonly [number, number, number];
  readonly force: readonly ScalarFunction[] | null;
  readonly point: readonly ScalarFunction[] | null;
  readonly torque: readonly ScalarFunction[] | null;
  readonly forceIsGlobal: boolean;
  readonly pointIsGlobal: boolean;
}

function compiled(v: TimeVector | undefined): ScalarFunction[] | null {
  return v ? v.map(compileFunction) : null;
}

export function prescribedForceOnBody(
  f: PrescribedForce,
  bodyIndex: (body: string) => number,
): PrescribedForceOnBody {
  const x = fromFrame(f.frame);
  return {
    body: bodyIndex(f.body),
    rotation: Float64Array.from(x.rotation),
    origin: [x.translation.x, x.translation.y, x.translation.z],
    force: compiled(f.force),
    point: compiled(f.point),
    torque: compiled(f.torque),
    forceIsGlobal: f.forceIsGlobal,
    pointIsGlobal: f.pointIsGlobal,
  };
}

/** Scratch: a vector of the frame, the same in the body, then in ground. */
const s = new Float64Array(9);

/** v (in the frame) into the body (R_BF v) at s[3..5], then into ground (R_GB) at s[6..8]. */
function frameToGround(f: PrescribedForceOnBody, poses: Float64Array, x: number, y: number, z: number): void {
  const r = f.rotation;
  s[3] = r[0]! * x + r[1]! * y + r[2]! * z;
  s[4] = r[3]! * x + r[4]! * y + r[5]! * z;
  s[5] = r[6]! * x + r[7]! * y + r[8]! * z;
  const q = POSE_STRIDE * f.body;
  rotateInto(poses[q + 3]!, poses[q + 4]!, poses[q + 5]!, poses[q + 6]!, s[3]!, s[4]!, s[5]!, s, 6);
}

/**
 * Adds the force's wrench at time t to its body's entry of `wrenches` (WRENCH_STRIDE: force, torque about the
 * body's origin, in ground) at the poses (POSE_STRIDE); nothing for the ground.
 */
export function addPrescribedWrenches(
  f: PrescribedForceOnBody,
  t: number,
  poses: Float64Array,
  wrenches: Float64Array,
): void {
  if (f.body < 0) return;
  const q = POSE_STRIDE * f.body;
  if (f.force !== null) {
    let fx = f.force[0]!.value(t);
    let fy = f.force[1]!.value(t);
    let fz = f.force[2]!.value(t);
    if (!f.forceIsGlobal) {
      frameToGround(f, poses, fx, fy, fz);
      fx = s[6]!;
      fy = s[7]!;
      fz = s[8]!;
    }
    let rx: number;
    let ry: number;
    let rz: number;
    if (f.point !== null && f.pointIsGlobal) {
      // A station of ground: its arm from the body's origin.
      rx = f.point[0]!.value(t) - poses[q]!;
      ry = f.point[1]!.value(t) - poses[q + 1]!;
      rz = f.point[2]!.value(t) - poses[q + 2]!;
    } else {
      const px = f.point === null ? 0 : f.point[0]!.value(t);
      const py = f.point === null ? 0 : f.point[1]!.value(t);
      const pz = f.point === null ? 0 : f.point[2]!.value(t);
      // X_BF P: R_BF P + the frame's origin, then rotated into ground.
      const r = f.rotation;
      const o = f.origin;
      const bx = r[0]! * px + r[1]! * py + r[2]! * pz + o[0];
      const by = r[3]! * px + r[4]! * py + r[5]! * pz + o[1];
      const bz = r[6]! * px + r[7]! * py + r[8]! * pz + o[2];
      rotateInto(poses[q + 3]!, poses[q + 4]!, poses[q + 5]!, poses[q + 6]!, bx, by, bz, s, 0);
      rx = s[0]!;
      ry = s[1]!;
      rz = s[2]!;
    }
    addForceWithArm(wrenches, f.body, rx, ry, rz, fx, fy, fz);
  }
  if (f.torque !== null) {
    let tx = f.torque[0]!.value(t);
    let ty = f.torque[1]!.value(t);
    let tz = f.torque[2]!.value(t);
    if (!f.forceIsGlobal) {
      frameToGround(f, poses, tx, ty, tz);
      tx = s[6]!;
      ty = s[7]!;
      tz = s[8]!;
    }
    const k = WRENCH_STRIDE * f.body;
    wrenches[k + 3] = wrenches[k + 3]! + tx;
    wrenches[k + 4] = wrenches[k + 4]! + ty;
    wrenches[k + 5] = wrenches[k + 5]! + tz;
  }
}
