// Where a path point is in one pass: whether it is part of the path now, its location in its body, and that
// location placed in ground by its body's pose (R * local + origin). The one copy of the placement arithmetic:
// the compiled passes place their points with place(), and the readable API (geometry.ts) its own.
//
// place() returns a fresh object of six doubles, for the reason segment.ts gives: inlined, V8 keeps the
// fields in registers; a pass keeps its calls few so that V8 inlines them all.
import { POSE_STRIDE } from '../kinematics/layout.ts';
import type { PathState } from './state.ts';
import type { PathTables } from './tables.ts';

export interface Placed {
  /** The offset from the body frame's origin, in ground: R * local. */
  readonly ox: number;
  readonly oy: number;
  readonly oz: number;
  /** The point in ground: R * local + origin. */
  readonly px: number;
  readonly py: number;
  readonly pz: number;
}

/**
 * The point at (x, y, z) in body b, by the bodies' rotation matrices (row-major, 9 per body) and poses
 * (POSE_STRIDE per body, origin first); body -1 is ground, which stays at the origin unrotated.
 */
export function place(
  rotations: Float64Array,
  poses: Float64Array,
  b: number,
  x: number,
  y: number,
  z: number,
): Placed {
  let rx = x;
  let ry = y;
  let rz = z;
  let px = x;
  let py = y;
  let pz = z;
  if (b >= 0) {
    const r = 9 * b;
    const t = POSE_STRIDE * b;
    rx = rotations[r]! * x + rotations[r + 1]! * y + rotations[r + 2]! * z;
    ry = rotations[r + 3]! * x + rotations[r + 4]! * y + rotations[r + 5]! * z;
    rz = rotations[r + 6]! * x + rotations[r + 7]! * y + rotations[r + 8]! * z;
    px = rx + poses[t]!;
    py = ry + poses[t + 1]!;
    pz = rz + poses[t + 2]!;
  }
  return { ox: rx, oy: ry, oz: rz, px, py, pz };
}

/**
 * Whether source point s is part of the path at coordinates q: a conditional point only inside its widened,
 * inclusive range (CompiledPoint.isActive's test; the tables give other points coordinate -1).
 */
export function isActive(
  coordinate: Int32Array,
  lo: Float64Array,
  hi: Float64Array,
  q: Float64Array,
  s: number,
): boolean {
  const c = coordinate[s]!;
  if (c < 0) return true;
  const v = q[c]!;
  return v >= lo[s]! && v <= hi[s]!;
}

/**
 * Every source point's location in its body at the state's coordinates, into state.local: the tables' for
 * points that sit still there, and the moving points' from one FunctionBank pass (values and slopes, the
 * slopes kept in state.movingRate for the speeds and generalized forces).
 */
export function evaluateLocals(tables: PathTables, state: PathState): void {
  const { movingPoint } = tables;
  const { local, movingLocal } = state;
  tables.movingFunctions.evaluate(state.q, movingLocal, state.movingRate);
  for (let j = 0, n = movingPoint.length; j < n; j++) {
    const o = 3 * movingPoint[j]!;
    local[o] = movingLocal[3 * j]!;
    local[o + 1] = movingLocal[3 * j + 1]!;
    local[o + 2] = movingLocal[3 * j + 2]!;
  }
}
