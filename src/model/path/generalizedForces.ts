// The generalized-force accumulation (CompiledPaths.accumulateGeneralizedForces): moving points slide in
// their bodies as their coordinates change, so tension does work on those coordinates directly,
// (dP/dq in ground) . (force on P), as OpenSim's GeometryPath::addInEquivalentForces adds it (without it the
// quadriceps lose the moment arm of their moving insertion).
import { POSE_STRIDE } from '../kinematics/layout.ts';
import { rotateInto } from '../math/quat.ts';
import type { PathState } from './state.ts';
import type { PathTables } from './tables.ts';

/** Overwrites `out` (N m per coordinate), from the last pass's active moving points. */
export function generalizedForceAccumulation(
  tables: PathTables,
  state: PathState,
): (tensions: Float64Array, out: Float64Array) => void {
  return function accumulateGeneralizedForces(tensions: Float64Array, out: Float64Array): void {
    // Locals, not the closure's: V8 reloads those inside the loop.
    const { movingIndex, movingArgument, movingCoordinates } = tables;
    const { movingMuscle, movingSource, movingBody, movingDirection, movingRate, poses, moved } = state;
    out.fill(0);
    for (let i = 0, n = state.movingCount; i < n; i++) {
      const t = tensions[movingMuscle[i]!]!;
      if (t === 0) continue;
      const s = movingSource[i]!;
      const mi = 3 * movingIndex[s]!;
      const b = movingBody[i]!;
      const o = 3 * i;
      const dx = movingDirection[o]!;
      const dy = movingDirection[o + 1]!;
      const dz = movingDirection[o + 2]!;
      for (let j = 3 * s; j < 3 * s + 3; j++) {
        const c = movingCoordinates[j]!;
        if (c < 0) break;
        // d(location in the body)/dq_c: each component's slope if it follows c (CompiledPoint.localRate).
        let gx = movingArgument[mi] === c ? movingRate[mi]! : 0;
        let gy = movingArgument[mi + 1] === c ? movingRate[mi + 1]! : 0;
        let gz = movingArgument[mi + 2] === c ? movingRate[mi + 2]! : 0;
        if (b >= 0) {
          // dP/dq in ground = R_body * d(local)/dq, by the body's quaternion.
          const k = POSE_STRIDE * b;
          rotateInto(poses[k + 3]!, poses[k + 4]!, poses[k + 5]!, poses[k + 6]!, gx, gy, gz, moved, 0);
          gx = moved[0]!;
          gy = moved[1]!;
          gz = moved[2]!;
        }
        out[c] = out[c]! + t * (gx * dx + gy * dy + gz * dz);
      }
    }
  };
}
