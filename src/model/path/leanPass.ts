// The lean pass (CompiledPaths.updateLengths, the physics step's): only what the MTU lengths, the body
// wrenches and the moving points' generalized forces need. A segment between two points that sit still in
// one body has a constant length (the tables' rest lengths), so its ends are not placed in ground at all;
// only the ends of the other segments (crossings, and those with a moving point) are, by the full pass's
// placement and segment arithmetic, so crossings and moving points carry the full pass's bits and the lengths
// agree with its lengths to rounding.
import { isActive, place } from './placement.ts';
import { FIXED, MOVING } from './point.ts';
import { segment } from './segment.ts';
import { addCrossing, addMoving, type PathState } from './state.ts';
import type { PathTables } from './tables.ts';

/**
 * The pass as a closure over the tables and state (see compiled.ts), after placement.ts's evaluateLocals at
 * the state's inputs; the points stay stale. It places only the tables' placeable points, every one that can
 * end a segment that is not rigid, as soon as it meets them (one place() call: see segment.ts on why few).
 * Both come from the tables (a segment is rigid when they hold its rest length): a segment a wrap object may
 * bend is to have none there, and then is one segment() call here like any other.
 */
export function leanPass(tables: PathTables, state: PathState): () => void {
  return function lean(): void {
    // Locals, not the closure's: V8 reloads those inside the loop.
    const { nMuscles, isWrapped, first, capacity, kind, body, restFirst, restLength, placeable } = tables;
    const { conditionCoordinate, conditionLo, conditionHi } = tables;
    const { rotations, poses, q, local, lengths, movingDirection } = state;
    let nc = 0;
    let nm = 0;
    for (let m = 0; m < nMuscles; m++) {
      // A wrapping muscle's slots are wrapPass.ts's.
      if (isWrapped[m] === 1) continue;
      const start = first[m]!;
      let length = 0;
      // The previous active point: source index (-1: none yet), kind, body; if placeable, its offset from its
      // body's origin (s) and its location in ground (q); and the unit where the segment ending there reaches
      // it when that segment is not rigid (u; 0 otherwise: no moving point ends a rigid one).
      let ps = -1;
      let pk = FIXED;
      let pb = -2;
      let sx = 0;
      let sy = 0;
      let sz = 0;
      let qx = 0;
      let qy = 0;
      let qz = 0;
      let ux = 0;
      let uy = 0;
      let uz = 0;
      for (let s = start, end = start + capacity[m]!; s < end; s++) {
        if (!isActive(conditionCoordinate, conditionLo, conditionHi, q, s)) continue;
        const k = kind[s]!;
        const b = body[s]!;
        let rx = 0;
        let ry = 0;
        let rz = 0;
        let px = 0;
        let py = 0;
        let pz = 0;
        if (placeable[s] === 1) {
          const p = place(rotations, poses, b, local[3 * s]!, local[3 * s + 1]!, local[3 * s + 2]!);
          rx = p.ox;
          ry = p.oy;
          rz = p.oz;
          px = p.px;
          py = p.py;
          pz = p.pz;
        }
        let vx = 0;
        let vy = 0;
        let vz = 0;
        // A rigid segment (both ends still in one body) has its constant length in the tables, the others NaN.
        const rest = ps >= 0 ? restLength[restFirst[s]! + s - 1 - ps]! : Number.NaN;
        if (!Number.isNaN(rest)) {
          length += rest;
        } else if (ps >= 0) {
          const g = segment(qx, qy, qz, px, py, pz);
          length += g.length;
          if (b !== pb) addCrossing(state, nc++, m, pb, b, sx, sy, sz, rx, ry, rz, g);
          if (pk === MOVING) {
            movingDirection[3 * nm - 3] = 0 - ux + g.sx;
            movingDirection[3 * nm - 2] = 0 - uy + g.sy;
            movingDirection[3 * nm - 1] = 0 - uz + g.sz;
          }
          vx = g.ex;
          vy = g.ey;
          vz = g.ez;
        }
        if (k === MOVING) addMoving(state, nm++, s, m, b);
        ps = s;
        pk = k;
        pb = b;
        sx = rx;
        sy = ry;
        sz = rz;
        qx = px;
        qy = py;
        qz = pz;
        ux = vx;
        uy = vy;
        uz = vz;
      }
      if (pk === MOVING && ps >= 0) {
        movingDirection[3 * nm - 3] = 0 - ux;
        movingDirection[3 * nm - 2] = 0 - uy;
        movingDirection[3 * nm - 1] = 0 - uz;
      }
      lengths[m] = length;
    }
    state.crossings = nc;
    state.movingCount = nm;
  };
}
