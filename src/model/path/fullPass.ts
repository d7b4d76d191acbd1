// The full pass (CompiledPaths.update, and the lazy read of the points after a lean pass): every active point
// placed in ground, in slot order, with counts, bodies, directions and lengths, and the crossings and moving
// points the force accumulations read. The readable API's polyline (polyline.ts) gives the same points'
// length and directions by the same segment arithmetic, so the two agree bit for bit.
import { isActive, place } from './placement.ts';
import { MOVING } from './point.ts';
import { segment } from './segment.ts';
import { addCrossing, addMoving, type PathState } from './state.ts';
import type { PathTables } from './tables.ts';

/**
 * The pass as a closure over the tables and state (see compiled.ts), after placement.ts's evaluateLocals at
 * the state's inputs. With `fromInputs` it also writes the lengths; without, it completes a lean pass at the
 * same inputs, whose lengths stay. A point's direction is (0 - the unit where the segment before reaches it)
 * + the unit where the segment after leaves it, written once both are known. Each segment is one segment()
 * call, where a wrapped segment would come in. Crossings and moving points come out with the same bits as
 * the lean pass's.
 */
export function fullPass(tables: PathTables, state: PathState): (fromInputs: boolean) => void {
  return function full(fromInputs: boolean): void {
    // Locals, not the closure's: V8 reloads those inside the loop.
    const {
      nMuscles,
      isWrapped,
      first,
      capacity,
      kind,
      body,
      conditionCoordinate,
      conditionLo,
      conditionHi,
    } = tables;
    const { rotations, poses, q, local, points, directions, pointBody, pointIndex } = state;
    const { count, lengths, movingDirection } = state;
    let nc = 0;
    let nm = 0;
    for (let m = 0; m < nMuscles; m++) {
      // A wrapping muscle's slots are wrapPass.ts's.
      if (isWrapped[m] === 1) continue;
      const start = first[m]!;
      let slot = start;
      let length = 0;
      // The previous point: in ground (q), from its body's origin (s), its body and kind, and the unit where
      // the segment ending there reaches it (u; 0 if none).
      let qx = 0;
      let qy = 0;
      let qz = 0;
      let sx = 0;
      let sy = 0;
      let sz = 0;
      let pb = -2;
      let pk = -1;
      let ux = 0;
      let uy = 0;
      let uz = 0;
      for (let s = start, end = start + capacity[m]!; s < end; s++) {
        if (!isActive(conditionCoordinate, conditionLo, conditionHi, q, s)) continue;
        const b = body[s]!;
        const k = kind[s]!;
        const p = place(rotations, poses, b, local[3 * s]!, local[3 * s + 1]!, local[3 * s + 2]!);
        const o = 3 * slot;
        points[o] = p.px;
        points[o + 1] = p.py;
        points[o + 2] = p.pz;
        let vx = 0;
        let vy = 0;
        let vz = 0;
        if (slot > start) {
          const g = segment(qx, qy, qz, p.px, p.py, p.pz);
          length += g.length;
          // The previous point is complete: pulled back along the segment before, on along this one.
          const dx = 0 - ux + g.sx;
          const dy = 0 - uy + g.sy;
          const dz = 0 - uz + g.sz;
          directions[o - 3] = dx;
          directions[o - 2] = dy;
          directions[o - 1] = dz;
          if (b !== pb) addCrossing(state, nc++, m, pb, b, sx, sy, sz, p.ox, p.oy, p.oz, g);
          if (pk === MOVING) {
            movingDirection[3 * nm - 3] = dx;
            movingDirection[3 * nm - 2] = dy;
            movingDirection[3 * nm - 1] = dz;
          }
          vx = g.ex;
          vy = g.ey;
          vz = g.ez;
        }
        if (k === MOVING) addMoving(state, nm++, s, m, b);
        qx = p.px;
        qy = p.py;
        qz = p.pz;
        sx = p.ox;
        sy = p.oy;
        sz = p.oz;
        pb = b;
        pk = k;
        ux = vx;
        uy = vy;
        uz = vz;
        pointBody[slot] = b;
        pointIndex[slot] = s - start;
        slot++;
      }
      if (slot > start) {
        // The last point: pulled back along the segment before only.
        const o = 3 * (slot - 1);
        directions[o] = 0 - ux;
        directions[o + 1] = 0 - uy;
        directions[o + 2] = 0 - uz;
        if (pk === MOVING) {
          movingDirection[3 * nm - 3] = 0 - ux;
          movingDirection[3 * nm - 2] = 0 - uy;
          movingDirection[3 * nm - 1] = 0 - uz;
        }
      }
      count[m] = slot - start;
      if (fromInputs) lengths[m] = length;
    }
    state.crossings = nc;
    state.movingCount = nm;
    state.pointsFresh = true;
  };
}
