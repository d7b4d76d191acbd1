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
