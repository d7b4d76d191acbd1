// The wrench accumulation (CompiledPaths.accumulateWrenches): the muscles' pulls summed into one force and
// one torque per body, from the crossings only (a segment within one body pulls it equally and oppositely
// along one line, so it adds nothing), after a full or a lean pass alike.
import { addForceWithArm } from '../kinematics/bodyPoint.ts';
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
      addForceWithArm(
        out,
        crossA[i]!,
        crossOffsetA[o]!,
        crossOffsetA[o + 1]!,
        crossOffsetA[o + 2]!,
        t * crossUnitA[o]!,
        t * crossUnitA[o + 1]!,
        t * crossUnitA[o + 2]!,
      );
      // B is pulled back along its unit: the negated force (negation is exact, so -(r x F) = r x -F).
      addForceWithArm(
        out,
        crossB[i]!,
        crossOffsetB[o]!,
        crossOffsetB[o + 1]!,
        crossOffsetB[o + 2]!,
        -(t * crossUnitB[o]!),
        -(t * crossUnitB[o + 1]!),
        -(t * crossUnitB[o + 2]!),
      );
    }
  };
}
