// The speeds pass (CompiledPaths.updateSpeeds): every muscle's lengthening speed at the full pass's points,
// from body velocities and coordinate speeds: dL/dt = -sum over points of direction . velocity, a point's
// velocity being its body's at that point plus, for a moving point, its own in the body.
import { POSE_STRIDE, VELOCITY_STRIDE } from '../kinematics/layout.ts';
import { rotateInto } from '../math/quat.ts';
import { MOVING } from './point.ts';
import type { PathState } from './state.ts';
import type { PathTables } from './tables.ts';

/** Writes state.speeds; the points must be fresh (a full pass at the state's inputs). */
export function speedsPass(
  tables: PathTables,
  state: PathState,
): (bodyVelocities: Float64Array, qdot: Float64Array) => void {
  return function updateSpeeds(bodyVelocities: Float64Array, qdot: Float64Array): void {
    // Locals, not the closure's: V8 reloads those inside the loop.
    const { nMuscles, first, kind, movingIndex, movingArgument } = tables;
    const { poses, points, pointBody, pointIndex, directions, count, speeds, movingRate, moved } = state;
    for (let m = 0; m < nMuscles; m++) {
      const start = first[m]!;
      let speed = 0;
      for (let slot = start, end = start + count[m]!; slot < end; slot++) {
        const b = pointBody[slot]!;
        if (b < 0) continue;
        const o = 3 * slot;
        const k = POSE_STRIDE * b;
        const w = VELOCITY_STRIDE * b;
        // v = v_origin + ω x (P - origin) + R * (velocity of the point in its body)
        const rx = points[o]! - poses[k]!;
        const ry = points[o + 1]! - poses[k + 1]!;
        const rz = points[o + 2]! - poses[k + 2]!;
        const wx = bodyVelocities[w + 3]!;
        const wy = bodyVelocities[w + 4]!;
        const wz = bodyVelocities[w + 5]!;
        let vx = bodyVelocities[w]! + wy * rz - wz * ry;
        let vy = bodyVelocities[w + 1]! + wz * rx - wx * rz;
        let vz = bodyVelocities[w + 2]! + wx * ry - wy * rx;
        // A tangent point (index -1, a wrapped path's) moves with its wrap object's body only.
        const index = pointIndex[slot]!;
        const s = start + index;
        if (index >= 0 && kind[s] === MOVING) {
          // d(location)/dt in the body: the slopes the last pass evaluated at these coordinates, times qdot
          // (CompiledPoint.localVelocity's product, with the same bits).
          const j = 3 * movingIndex[s]!;
          rotateInto(
            poses[k + 3]!,
            poses[k + 4]!,
            poses[k + 5]!,
            poses[k + 6]!,
            movingRate[j]! * qdot[movingArgument[j]!]!,
            movingRate[j + 1]! * qdot[movingArgument[j + 1]!]!,
            movingRate[j + 2]! * qdot[movingArgument[j + 2]!]!,
            moved,
            0,
          );
          vx += moved[0]!;
          vy += moved[1]!;
          vz += moved[2]!;
        }
        speed -= directions[o]! * vx + directions[o + 1]! * vy + directions[o + 2]! * vz;
      }
      speeds[m] = speed;
    }
  };
}
