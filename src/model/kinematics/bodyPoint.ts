// A point moving with a body, given in ground: its velocity, and a force applied there onto the body's wrench
// (force, then the torque about the body frame's origin). Body -1 is the ground: it does not move and takes no
// wrench.
import * as m3 from '../math/mat3.ts';
import { quatToMatrix } from '../math/quat.ts';
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from './layout.ts';

/**
 * A frame fixed in body b (rotation row-major then origin, 12 numbers) in ground, into out[o..o+11]: the body's
 * pose times it (the ground's: the frame itself). `rotation` is 9 numbers of scratch the caller owns.
 */
export function bodyFrameInGround(
  poses: Float64Array,
  body: number,
  frame: Float64Array,
  rotation: Float64Array,
  out: Float64Array,
  o: number,
): void {
  if (body < 0) {
    for (let j = 0; j < 12; j++) out[o + j] = frame[j]!;
    return;
  }
  const p = POSE_STRIDE * body;
  const r = rotation;
  quatToMatrix(poses, p + 3, r, 0);
  m3.multiplyInto(r, 0, frame, 0, out, o);
  out[o + 9] = r[0]! * frame[9]! + r[1]! * frame[10]! + r[2]! * frame[11]! + poses[p]!;
  out[o + 10] = r[3]! * frame[9]! + r[4]! * frame[10]! + r[5]! * frame[11]! + poses[p + 1]!;
  out[o + 11] = r[6]! * frame[9]! + r[7]! * frame[10]! + r[8]! * frame[11]! + poses[p + 2]!;
}

/** Body b's velocity (ground) at the point P (px, py, pz) into out[o..o+2]: v + w x (P - origin); 0 for the ground. */
export function pointVelocityInto(
  poses: Float64Array,
  velocities: Float64Array,
  b: number,
  px: number,
  py: number,
  pz: number,
  out: Float64Array,
  o: number,
): void {
  if (b < 0) {
    out[o] = 0;
    out[o + 1] = 0;
    out[o + 2] = 0;
    return;
  }
  const v = VELOCITY_STRIDE * b;
  const p = POSE_STRIDE * b;
  const rx = px - poses[p]!;
  const ry = py - poses[p + 1]!;
  const rz = pz - poses[p + 2]!;
  const wx = velocities[v + 3]!;
  const wy = velocities[v + 4]!;
  const wz = velocities[v + 5]!;
  out[o] = velocities[v]! + (wy * rz - wz * ry);
  out[o + 1] = velocities[v + 1]! + (wz * rx - wx * rz);
  out[o + 2] = velocities[v + 2]! + (wx * ry - wy * rx);
}

/** Adds F (fx, fy, fz) at the arm r (rx, ry, rz) from body b's origin to its wrench: (F, r x F); nothing for the ground. */
export function addForceWithArm(
  wrenches: Float64Array,
  b: number,
  rx: number,
  ry: number,
  rz: number,
  fx: number,
  fy: number,
  fz: number,
): void {
  if (b < 0) return;
  const k = WRENCH_STRIDE * b;
  wrenches[k] = wrenches[k]! + fx;
  wrenches[k + 1] = wrenches[k + 1]! + fy;
  wrenches[k + 2] = wrenches[k + 2]! + fz;
  wrenches[k + 3] = wrenches[k + 3]! + (ry * fz - rz * fy);
  wrenches[k + 4] = wrenches[k + 4]! + (rz * fx - rx * fz);
  wrenches[k + 5] = wrenches[k + 5]! + (rx * fy - ry * fx);
}

/** Adds F at the point P (ground) to body b's wrench, its torque about the body's origin; nothing for the ground. */
export function addForceAt(
  wrenches: Float64Array,
  poses: Float64Array,
  b: number,
  px: number,
  py: number,
  pz: number,
  fx: number,
  fy: number,
  fz: number,
): void {
  if (b < 0) return;
  const p = POSE_STRIDE * b;
  addForceWithArm(wrenches, b, px - poses[p]!, py - poses[p + 1]!, pz - poses[p + 2]!, fx, fy, fz);
}
