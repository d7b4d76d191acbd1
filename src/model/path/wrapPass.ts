// The wrapping muscles' part of the compiled paths: each one's WrappedPath (src/model/path/wrap/) wrapped at the
// state's inputs (`compute`, once per update: a wrap keeps what it found at the step before, as OpenSim's do), and
// its wrapped path written into its slots (`emit`, after every full or lean pass, which leave these muscles
// alone): the current path's points and tangent points (index -1, on their wrap object's body), each one's
// unit-tension force as its direction (GeometryPath::produceForces; zero for a point inside one body's run), each
// force as a crossing with one end (wrenches.ts) and a moving point's as a moving entry (generalizedForces.ts).
// So the wrenches, the moving points' generalized forces, the speeds (-sum of direction . velocity) and a
// reader's moment arms (sum of direction . dP/dq) are those of OpenSim's forces.
import { POSE_STRIDE } from '../kinematics/layout.ts';
import { place } from './placement.ts';
import { MOVING } from './point.ts';
import type { PathState } from './state.ts';
import type { PathTables } from './tables.ts';

const at = new Float64Array(3);

export function wrapPass(
  tables: PathTables,
  state: PathState,
): { compute(): void; emit(slots: boolean): void } {
  const { wrapped, first, body, conditionCoordinate, conditionLo, conditionHi, kind } = tables;
  return {
    compute(): void {
      if (wrapped.length === 0) return;
      const { rotations, poses, local, q, wrapPoses, wrapPoints, wrapActive, lengths } = state;
      // Bodies 1.. of the wrap numbering are bodyOrder's 0..: rotation row-major, then origin.
      for (let b = 0, nb = poses.length / POSE_STRIDE; b < nb; b++) {
        const o = 12 * (b + 1);
        for (let i = 0; i < 9; i++) wrapPoses[o + i] = rotations[9 * b + i]!;
        wrapPoses[o + 9] = poses[POSE_STRIDE * b]!;
        wrapPoses[o + 10] = poses[POSE_STRIDE * b + 1]!;
        wrapPoses[o + 11] = poses[POSE_STRIDE * b + 2]!;
      }
      for (let j = 0; j < wrapped.length; j++) {
        const w = wrapped[j]!;
        const points = wrapPoints[j]!;
        const active = wrapActive[j]!;
        const start = first[w.muscle]!;
        for (let i = 0; i < w.points; i++) {
          const s = start + i;
          const p = place(rotations, poses, body[s]!, local[3 * s]!, local[3 * s + 1]!, local[3 * s + 2]!);
          points[3 * i] = p.px;
          points[3 * i + 1] = p.py;
          points[3 * i + 2] = p.pz;
          const c = conditionCoordinate[s]!;
          active[i] = c < 0 || (q[c]! >= conditionLo[s]! && q[c]! <= conditionHi[s]!);
        }
        lengths[w.muscle] = w.path.compute(points, active, wrapPoses);
        w.path.forces();
      }
    },

    /**
     * `slots`: also the slots' points, bodies, indices, count and directions, which only readers take (the
     * physics step's lean update leaves them to the first read, as it leaves the straight muscles' points);
     * the crossings and moving entries, which the forces take, always.
     */
    emit(slots: boolean): void {
      if (wrapped.length === 0) return;
      const { points, directions, pointBody, pointIndex, count, poses } = state;
      const { crossMuscle, crossA, crossB, crossOffsetA, crossOffsetB, crossUnitA, crossUnitB } = state;
      const { movingSource, movingMuscle, movingBody, movingDirection } = state;
      let nc = state.crossings;
      let nm = state.movingCount;
      for (const w of wrapped) {
        const m = w.muscle;
        const start = first[m]!;
        const wp = w.path;
        const n = wp.currentLength;
        if (slots) {
          for (let k = 0; k < n; k++) {
            const e = wp.current[k]!;
            const slot = start + k;
            wp.entryLocation(e, at);
            points[3 * slot] = at[0]!;
            points[3 * slot + 1] = at[1]!;
            points[3 * slot + 2] = at[2]!;
            pointBody[slot] = wp.entryBody(e) - 1;
            pointIndex[slot] = e >= 0 ? e : -1;
            directions[3 * slot] = 0;
            directions[3 * slot + 1] = 0;
            directions[3 * slot + 2] = 0;
          }
          count[m] = n;
        }
        // forces() gives them in the current path's order, each entry once: each one's slot lies past the last's
        let k = 0;
        for (let f = 0; f < wp.forceCount; f++) {
          const e = wp.forceEntry[f]!;
          const fx = wp.forceVector[3 * f]!;
          const fy = wp.forceVector[3 * f + 1]!;
          const fz = wp.forceVector[3 * f + 2]!;
          if (slots) {
            while (wp.current[k] !== e) k++;
            const slot = start + k;
            directions[3 * slot] = fx;
            directions[3 * slot + 1] = fy;
            directions[3 * slot + 2] = fz;
          }
          const b = wp.forceBody[f]! - 1;
          if (b >= 0) {
            // A crossing with one end: the force on b at the point, B = -1 (nothing there).
            const o = 3 * nc;
            crossMuscle[nc] = m;
            crossA[nc] = b;
            crossB[nc] = -1;
            crossOffsetA[o] = wp.forcePoint[3 * f]! - poses[POSE_STRIDE * b]!;
            crossOffsetA[o + 1] = wp.forcePoint[3 * f + 1]! - poses[POSE_STRIDE * b + 1]!;
            crossOffsetA[o + 2] = wp.forcePoint[3 * f + 2]! - poses[POSE_STRIDE * b + 2]!;
            crossOffsetB[o] = 0;
            crossOffsetB[o + 1] = 0;
            crossOffsetB[o + 2] = 0;
            crossUnitA[o] = fx;
            crossUnitA[o + 1] = fy;
            crossUnitA[o + 2] = fz;
            crossUnitB[o] = 0;
            crossUnitB[o + 1] = 0;
            crossUnitB[o + 2] = 0;
            nc++;
          }
          if (e >= 0 && kind[start + e] === MOVING) {
            movingSource[nm] = start + e;
            movingMuscle[nm] = m;
            movingBody[nm] = b;
            movingDirection[3 * nm] = fx;
            movingDirection[3 * nm + 1] = fy;
            movingDirection[3 * nm + 2] = fz;
            nm++;
          }
        }
      }
      state.crossings = nc;
      state.movingCount = nm;
    },
  };
}
