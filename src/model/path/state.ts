// The compiled paths' per-step state: every typed array the passes write, allocated once for one set of
// tables, and the few writes every pass shares (the inputs taken, a crossing or moving point recorded). The
// passes (fullPass.ts, leanPass.ts, speeds.ts, wrenches.ts, generalizedForces.ts) read the tables and this,
// and allocate nothing. addCrossing takes doubles: the passes' calls are inlined (see segment.ts).
import { POSE_STRIDE } from '../kinematics/layout.ts';
import { quatToMatrix } from '../math/quat.ts';
import type { Segment } from './segment.ts';
import type { PathTables } from './tables.ts';

export interface PathState {
  // The last update's inputs (copies), and each body's rotation matrix (row-major) from its quaternion.
  readonly poses: Float64Array;
  readonly q: Float64Array;
  readonly rotations: Float64Array;
  /** Per source point (xyz): its location in its body at the last inputs (placement.ts's evaluateLocals). */
  readonly local: Float64Array;
  /** Per moving point (xyz): its location in its body and d(location)/d(its coordinates), from the last pass. */
  readonly movingLocal: Float64Array;
  readonly movingRate: Float64Array;

  // CompiledPaths' arrays (see there): per muscle count, lengths, speeds; per slot points, bodies, indices, directions.
  readonly count: Int32Array;
  readonly points: Float64Array;
  readonly pointBody: Int32Array;
  readonly pointIndex: Int32Array;
  readonly directions: Float64Array;
  readonly lengths: Float64Array;
  readonly speeds: Float64Array;

  /**
   * The segments between two different bodies (crossings), in muscle order: muscle, the bodies of the two
   * ends (A, B), each end's offset from its body's origin in ground (R * local), and the segment's unit
   * vectors where it leaves A's end and reaches B's. Only they move the bodies: the two ends of a segment
   * within one body pull on that body equally and oppositely along one line, so their forces and torques
   * cancel exactly.
   */
  readonly crossMuscle: Int32Array;
  readonly crossA: Int32Array;
  readonly crossB: Int32Array;
  readonly crossOffsetA: Float64Array;
  readonly crossOffsetB: Float64Array;
  readonly crossUnitA: Float64Array;
  readonly crossUnitB: Float64Array;
  crossings: number;
  /** The active moving points, in muscle order: source point, muscle, body and direction (as `directions`). */
  readonly movingSource: Int32Array;
  readonly movingMuscle: Int32Array;
  readonly movingBody: Int32Array;
  readonly movingDirection: Float64Array;
  movingCount: number;

  /** Whether a pass has taken inputs yet. */
  updated: boolean;
  /** Whether count, points, pointBody, pointIndex and directions are those of the last inputs. */
  pointsFresh: boolean;

  /** Scratch: one rotated vector. */
  readonly moved: Float64Array;
  /**
   * Wrapping: every body's pose as WrappedPath reads it (12 per body + 1, ground first); per wrapping muscle
   * (tables.wrapped order) its path points in ground and which are active, which its WrappedPath keeps reading.
   */
  readonly wrapPoses: Float64Array;
  readonly wrapPoints: readonly Float64Array[];
  readonly wrapActive: readonly boolean[][];
}

export function pathState(tables: PathTables): PathState {
  const nSlots = tables.nSlots;
  const nMuscles = tables.nMuscles;
  const nBodies = tables.bodyOrder.length;
  return {
    poses: new Float64Array(POSE_STRIDE * nBodies),
    q: new Float64Array(tables.coordinateOrder.length),
    rotations: new Float64Array(9 * nBodies),
    local: Float64Array.from(tables.fixedLocal),
    movingLocal: new Float64Array(3 * tables.movingPoint.length),
    movingRate: new Float64Array(3 * tables.movingPoint.length),
    count: new Int32Array(nMuscles),
    points: new Float64Array(3 * nSlots),
    pointBody: new Int32Array(nSlots),
    pointIndex: new Int32Array(nSlots),
    directions: new Float64Array(3 * nSlots),
    lengths: new Float64Array(nMuscles),
    speeds: new Float64Array(nMuscles),
    crossMuscle: new Int32Array(nSlots),
    crossA: new Int32Array(nSlots),
    crossB: new Int32Array(nSlots),
    crossOffsetA: new Float64Array(3 * nSlots),
    crossOffsetB: new Float64Array(3 * nSlots),
    crossUnitA: new Float64Array(3 * nSlots),
    crossUnitB: new Float64Array(3 * nSlots),
    crossings: 0,
    movingSource: new Int32Array(nSlots),
    movingMuscle: new Int32Array(nSlots),
    movingBody: new Int32Array(nSlots),
    movingDirection: new Float64Array(3 * nSlots),
    movingCount: 0,
    updated: false,
    pointsFresh: false,
    moved: new Float64Array(3),
    wrapPoses: groundFirst(nBodies),
    wrapPoints: tables.wrapped.map((w) => new Float64Array(3 * w.points)),
    wrapActive: tables.wrapped.map((w) => new Array<boolean>(w.points).fill(false)),
  };
}

/** 12 per body and ground first (identity rotation, origin 0). */
function groundFirst(nBodies: number): Float64Array {
  const out = new Float64Array(12 * (nBodies + 1));
  out[0] = 1;
  out[4] = 1;
  out[8] = 1;
  return out;
}

/** Copies the inputs and makes the rotation matrices; the points are stale until a full pass. */
export function takeInputs(state: PathState, bodyPoses: Float64Array, q: Float64Array): void {
  const { poses, q: lastQ, rotations } = state;
  if (bodyPoses.length < poses.length || q.length < lastQ.length) {
    throw new Error(`compilePaths: update needs ${poses.length} pose and ${lastQ.length} coordinate values`);
  }
  // Plain loops: subarray() would allocate a view every step.
  for (let i = 0; i < poses.length; i++) poses[i] = bodyPoses[i]!;
  for (let i = 0; i < lastQ.length; i++) lastQ[i] = q[i]!;
  for (let b = 0, nb = poses.length / POSE_STRIDE; b < nb; b++)
    quatToMatrix(poses, POSE_STRIDE * b + 3, rotations, 9 * b);
  state.updated = true;
  state.pointsFresh = false;
}

/**
 * Records crossing i: muscle m's segment g from a point on body a to one on body b, at offsets (ax, ay, az)
 * and (bx, by, bz) from their bodies' origins.
 */
export function addCrossing(
  state: PathState,
  i: number,
  m: number,
  a: number,
  b: number,
  ax: number,
  ay: number,
  az: number,
  bx: number,
  by: number,
  bz: number,
  g: Segment,
): void {
  const o = 3 * i;
  const { crossOffsetA, crossOffsetB, crossUnitA, crossUnitB } = state;
  state.crossMuscle[i] = m;
  state.crossA[i] = a;
  state.crossB[i] = b;
  crossOffsetA[o] = ax;
  crossOffsetA[o + 1] = ay;
  crossOffsetA[o + 2] = az;
  crossOffsetB[o] = bx;
  crossOffsetB[o + 1] = by;
  crossOffsetB[o + 2] = bz;
  crossUnitA[o] = g.sx;
  crossUnitA[o + 1] = g.sy;
  crossUnitA[o + 2] = g.sz;
  crossUnitB[o] = g.ex;
  crossUnitB[o + 1] = g.ey;
  crossUnitB[o + 2] = g.ez;
}

/** Records active moving point i: source point s of muscle m, on body b (its direction comes later). */
export function addMoving(state: PathState, i: number, s: number, m: number, b: number): void {
  state.movingSource[i] = s;
  state.movingMuscle[i] = m;
  state.movingBody[i] = b;
}
