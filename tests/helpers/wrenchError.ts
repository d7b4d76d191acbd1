// A body's wrench (WRENCH_STRIDE: force, then torque about its origin, in ground) against the force and torque
// OpenSim recorded for it.
import { WRENCH_STRIDE } from '../../src/model/kinematics/layout.ts';

/**
 * The worst component error of body b's wrench in w: each force component relative to the largest of OpenSim's
 * three, each torque component to the largest of its; an all-zero record is matched only by zeros.
 */
export function wrenchError(
  w: Float64Array,
  b: number,
  force: readonly number[],
  torque: readonly number[],
): number {
  const fScale = Math.max(1e-300, ...force.map(Math.abs));
  const tScale = Math.max(1e-300, ...torque.map(Math.abs));
  const at = WRENCH_STRIDE * b;
  let worst = 0;
  for (let k = 0; k < 3; k++) {
    worst = Math.max(
      worst,
      Math.abs(w[at + k]! - force[k]!) / fScale,
      Math.abs(w[at + 3 + k]! - torque[k]!) / tScale,
    );
  }
  return worst;
}

/**
 * wrenchError against a point force OpenSim recorded on body b (`<name>.<body>.force.X` ... and `.point.X` ..., in
 * ground, as a PointToPointSpring or a body actuator records it): its torque about the body's origin `origin`.
 */
export function pointForceError(
  w: Float64Array,
  b: number,
  record: Readonly<Record<string, number>>,
  prefix: string,
  origin: readonly number[],
): number {
  const f = ['X', 'Y', 'Z'].map((a) => record[`${prefix}.force.${a}`]!);
  const p = ['X', 'Y', 'Z'].map((a) => record[`${prefix}.point.${a}`]!);
  const r = [p[0]! - origin[0]!, p[1]! - origin[1]!, p[2]! - origin[2]!];
  const t = [r[1]! * f[2]! - r[2]! * f[1]!, r[2]! * f[0]! - r[0]! * f[2]!, r[0]! * f[1]! - r[1]! * f[0]!];
  return wrenchError(w, b, f, t);
}
