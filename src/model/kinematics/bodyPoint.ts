// A point moving with a body, given in ground: its velocity, and a force applied there onto the body's wrench
// (force, then the torque about the body frame's origin). Body -1 is the ground: it does not move and takes no
// wrench.
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from './layout.ts';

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
