// The wrench accumulation (CompiledPaths.accumulateWrenches): the muscles' pulls summed into one force and
// one torque per body, from the crossings only (a segment within one body pulls it equally and oppositely
// along one line, so it adds nothing), after a full or a lean pass alike.
import { WRENCH_STRIDE } from '../kinematics/layout.ts';
import type { PathState } from './state.ts';

/**
 * Overwrites `out` (WRENCH_STRIDE per body, torque about the body frame's origin, in ground): crossing i of
 * muscle m, from A's end to B's, pulls A by +tension[m] (unit where it leaves A) and B by -tension[m] (unit
 * where it reaches B), each at its end's offset from its body's origin.
 */
export function wrenchAccumulation(state: PathState): (tensions: Float64Array, out: Float64Array) => void {
  return function accumulateWrenches(tensions: Float64Array, out: Float64Array): void {
    // Locals, not the closure's: V8 reloads those inside the loop.
    const { crossMuscle, crossA, crossB, crossOffsetA, crossOffsetB, crossUnitA, crossUnitB } = state;
    out.fill(0);
    for (let i = 0, n = state.crossings; i < n; i++) {
      const t = tensions[crossMuscle[i]!]!;
      if (t === 0) continue;
      const o = 3 * i;
      const a = crossA[i]!;
      if (a >= 0) {
        const fx = t * crossUnitA[o]!;
        const fy = t * crossUnitA[o + 1]!;
        const fz = t * crossUnitA[o + 2]!;
        const f = WRENCH_STRIDE * a;
        const rx = crossOffsetA[o]!;
        const ry = crossOffsetA[o + 1]!;
        const rz = crossOffsetA[o + 2]!;
        out[f] = out[f]! + fx;
        out[f + 1] = out[f + 1]! + fy;
        out[f + 2] = out[f + 2]! + fz;
        out[f + 3] = out[f + 3]! + (ry * fz - rz * fy);
        out[f + 4] = out[f + 4]! + (rz * fx - rx * fz);
        out[f + 5] = out[f + 5]! + (rx * fy - ry * fx);
      }
      const b = crossB[i]!;
      if (b >= 0) {
        const fx = t * crossUnitB[o]!;
        const fy = t * crossUnitB[o + 1]!;
        const fz = t * crossUnitB[o + 2]!;
        const f = WRENCH_STRIDE * b;
        const rx = crossOffsetB[o]!;
        const ry = crossOffsetB[o + 1]!;
        const rz = crossOffsetB[o + 2]!;
        out[f] = out[f]! - fx;
        out[f + 1] = out[f + 1]! - fy;
        out[f + 2] = out[f + 2]! - fz;
        out[f + 3] = out[f + 3]! - (ry * fz - rz * fy);
        out[f + 4] = out[f + 4]! - (rz * fx - rx * fz);
        out[f + 5] = out[f + 5]! - (rx * fy - ry * fx);
      }
    }
  };
}
