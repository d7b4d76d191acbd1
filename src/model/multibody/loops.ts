// Body constraints (PointConstraint, WeldConstraint, PointOnLineConstraint, ConstantDistanceConstraint) on the kinematic tree: their errors at a pose, and the
// assembly that OpenSim runs before a simulation starts (Model::assemble, Model::createAssemblySolver in
// OpenSim 4.6 Model.cpp): every coordinate that no coupler sets is a goal of weight 1 at its value (its default
// or the pose given), except those with is_free_to_satisfy_constraints, which have none; locked and held
// coordinates do not move; the constraints hold exactly. Solved here by sequential quadratic programming on the
// movable independent coordinates (Gauss-Newton on the constraints, redundant rows dropped at their pivots).
import { solveTree } from '../kinematics/forward.ts';
import { coordinateMotions, pointRate } from '../kinematics/jacobian.ts';
import { applyCouplers, isInSubtree, type KinematicTree } from '../kinematics/tree.ts';
import * as m3 from '../math/mat3.ts';
import { compose, fromFrame, IDENTITY_TRANSFORM, type Transform, transformPoint } from '../math/transform.ts';
import { add, cross, dot, fromTuple, sub, vec3, ZERO } from '../math/vec3.ts';
import type { BodyConstraint } from '../schema.ts';

/** A body constraint on the tree: frame1 on body1 (tree indices, 0 ground) kept on frame2 on body2. */
export interface CompiledLoop {
  readonly name: string;
  /** OpenSim's class, for messages. */
  readonly type:
    | 'PointConstraint'
    | 'WeldConstraint'
    | 'PointOnLineConstraint'
    | 'ConstantDistanceConstraint';
  /**
   * A point keeps the frames' origins together (3 rows), a weld the whole frames (6 rows), a point on a line
   * frame2's origin on frame1's x axis (2 rows: along frame1's y and z), a distance the origins `distance` apart
   * (1 row: their distance less it, Simbody's Rod).
   */
  readonly kind: 'point' | 'weld' | 'pointOnLine' | 'distance';
  readonly body1: number;
  readonly body2: number;
  /** In the bodies' frames (a point's: its location, no rotation; a line's: its point, x along it). */
  readonly frame1: Transform;
  readonly frame2: Transform;
  /** A distance's length (m); 0 for the others. */
  readonly distance: number;
}

export function compileLoops(tree: KinematicTree, constraints: readonly BodyConstraint[]): CompiledLoop[] {
  return constraints.map((c) => {
    const index = (b: string) => {
      const i = tree.bodyIndex.get(b);
      if (i === undefined) throw new Error(`${c.name}: unknown body ${b}`);
      return i;
    };
    const at = (p: readonly [number, number, number]): Transform => ({
      rotation: IDENTITY_TRANSFORM.rotation,
      translation: vec3(p[0], p[1], p[2]),
    });
    const body1 = index(c.body1);
    const body2 = index(c.body2);
    if (c.kind === 'point' || c.kind === 'distance')
      return {
        name: c.name,
        type: c.kind === 'point' ? 'PointConstraint' : 'ConstantDistanceConstraint',
        kind: c.kind,
        body1,
        body2,
        frame1: at(c.point1),
        frame2: at(c.point2),
        distance: c.kind === 'distance' ? c.distance : 0,
      };
    if (c.kind === 'weld') {
      const frame1 = fromFrame(c.frame1);
      return {
        name: c.name,
        type: 'WeldConstraint',
        kind: c.kind,
        body1,
        body2,
        frame1,
        frame2: fromFrame(c.frame2),
        distance: 0,
      };
    }
    return {
      name: c.name,
      type: 'PointOnLineConstraint',
      kind: c.kind,
      body1,
      body2,
      frame1: { rotation: m3.alignX(fromTuple(c.direction)), translation: fromTuple(c.point1) },
      frame2: at(c.point2),
      distance: 0,
    };
  });
}

/** Rows of one loop's error: 3 for a point, 6 for a weld, 2 for a point on a line, 1 for a distance. */
export function rowsOf(l: CompiledLoop): number {
  return l.kind === 'point' ? 3 : l.kind === 'weld' ? 6 : l.kind === 'pointOnLine' ? 2 : 1;
}

/** Rows of the loops' errors. */
export function loopRows(loops: readonly CompiledLoop[]): number {
  return loops.reduce((n, l) => n + rowsOf(l), 0);
}

/**
 * The loops' errors at the body poses, in ground: frame2's origin minus frame1's (m), and for a weld the
 * rotation vector of R1^T R2's antisymmetric part (sin of the angle along the axis, in frame1; 0 when they agree);
 * for a point on a line that difference along frame1's y and z (the line's normals, in ground); for a distance
 * the length of that difference less the distance.
 */
export function loopErrors(
  poses: readonly Transform[],
  loops: readonly CompiledLoop[],
  out: Float64Array,
): void {
  let r = 0;
  for (const l of loops) {
    const f1 = compose(poses[l.body1]!, l.frame1);
    const f2 = compose(poses[l.body2]!, l.frame2);
    if (l.kind === 'pointOnLine') {
      const d = sub(f2.translation, f1.translation);
      const n = f1.rotation;
      out[r++] = n[1] * d.x + n[4] * d.y + n[7] * d.z;
      out[r++] = n[2] * d.x + n[5] * d.y + n[8] * d.z;
      continue;
    }
    if (l.kind === 'distance') {
      const d = sub(f2.translation, f1.translation);
      const r2 = Math.sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
      // Where the points (nearly) coincide the distance has no direction; Simbody's Rod takes body 1's z axis
      // there (Constraint_RodImpl.h: Cz = Fz_A at r = 0), so the error is signed along it and assembly can move.
      out[r++] =
        (r2 > COINCIDENT ? r2 : f1.rotation[2]! * d.x + f1.rotation[5]! * d.y + f1.rotation[8]! * d.z) -
        l.distance;
      continue;
    }
    out[r++] = f2.translation.x - f1.translation.x;
    out[r++] = f2.translation.y - f1.translation.y;
    out[r++] = f2.translation.z - f1.translation.z;
    if (l.kind === 'weld') {
      const d = m3.multiply(m3.transpose(f1.rotation), f2.rotation);
      out[r++] = 0.5 * (d[7] - d[5]);
      out[r++] = 0.5 * (d[2] - d[6]);
      out[r++] = 0.5 * (d[3] - d[1]);
    }
  }
}

export interface AssemblyResult {
  readonly iterations: number;
  /** The largest error row left (m, or sin of an angle). */
  readonly violation: number;
  /** Whether the constraints could not be met within ASSEMBLY_ACCURACY and were relaxed (weighted errors). */
  readonly relaxed: boolean;
}

/** OpenSim 4.6's default assembly_accuracy (Model.cpp): the constraints' errors it accepts. */
const ASSEMBLY_ACCURACY = 1e-9;
/** OpenSim's constraint weight when the exact assembly fails (Model::assemble: setConstraintWeight(20)). */
const RELAXED_WEIGHT = 20;
/** A relaxed assembly leaving a loop further apart than this (m) is refused: the engine would snap it shut. */
const RELAXED_LIMIT = 1e-3;
const MAX_ITERATIONS = 60;
/** Steps below this (rad or m) end the iteration (the central differences leave about 1e-12 of noise). */
const STEP_TOLERANCE = 1e-11;
/** Central-difference step for the constraint Jacobian (rad or m). */
const JACOBIAN_STEP = 1e-7;
/** m: a distance loop's points this close have no direction of their own (ten Jacobian steps). */
const COINCIDENT = 10 * JACOBIAN_STEP;
/** A pivot below this fraction of the largest is a redundant row, dropped. */
const REDUNDANT_PIVOT = 1e-10;

/**
 * Moves the movable coordinates of q (tree order; dependent ones follow their couplers) the least, in the sum of
 * weight * change^2, so the loops hold: min 1/2 sum w (q - q0)^2 subject to e(q) = 0, each step the quadratic
 * program of e's linearization (d = -r - W^-1 J^T l, (J W^-1 J^T) l = e - J r, r = q - q0). A coordinate of
 * weight 0 (no goal) takes a tiny weight, so it moves only where the goals cannot. Where the loops cannot be met
 * within ASSEMBLY_ACCURACY (inconsistent redundant rows, a loop out of reach), as OpenSim's Model::assemble the
 * constraints are relaxed into the objective with weight 20 (Gauss-Newton on it); a relaxed loop left more than
 * RELAXED_LIMIT apart is refused, naming it.
 */
export function assemble(
  tree: KinematicTree,
  loops: readonly CompiledLoop[],
  q: Float64Array,
  movable: Uint8Array,
  weight: Float64Array,
): AssemblyResult {
  applyCouplers(tree.couplers, q);
  const rows = loopRows(loops);
  const free: number[] = [];
  for (let c = 0; c < q.length; c++) if (movable[c] && !tree.dependent[c]) free.push(c);
  const n = free.length;
  const q0 = Float64Array.from(q);
  const e = new Float64Array(rows);
  const ep = new Float64Array(rows);
  const em = new Float64Array(rows);
  const errorsAt = (x: Float64Array, out: Float64Array) => {
    applyCouplers(tree.couplers, x);
    loopErrors(solveTree(tree, x).bodies, loops, out);
  };
  const worst = (v: Float64Array) => v.reduce((m, x) => Math.max(m, Math.abs(x)), 0);
  const w = free.map((c) => Math.max(weight[c]!, 1e-6));
  const jac = new Float64Array(rows * n);
  const jacobian = () => {
    const x = Float64Array.from(q);
    free.forEach((c, j) => {
      x[c] = q[c]! + JACOBIAN_STEP;
      errorsAt(x, ep);
      x[c] = q[c]! - JACOBIAN_STEP;
      errorsAt(x, em);
      x[c] = q[c]!;
      for (let i = 0; i < rows; i++) jac[i * n + j] = (ep[i]! - em[i]!) / (2 * JACOBIAN_STEP);
    });
  };
  let it = 0;
  errorsAt(q, e);
  for (; it < MAX_ITERATIONS && n > 0 && worst(e) > 0; it++) {
    jacobian();
    // A = J W^-1 J^T, b = e - J r.
    const a = new Float64Array(rows * rows);
    const b = new Float64Array(rows);
    for (let i = 0; i < rows; i++) {
      let jr = 0;
      for (let j = 0; j < n; j++) jr += jac[i * n + j]! * (q[free[j]!]! - q0[free[j]!]!);
      b[i] = e[i]! - jr;
      for (let k = 0; k <= i; k++) {
        let s = 0;
        for (let j = 0; j < n; j++) s += (jac[i * n + j]! * jac[k * n + j]!) / w[j]!;
        a[i * rows + k] = s;
        a[k * rows + i] = s;
      }
    }
    const l = solveSemidefinite(a, b, rows);
    let step = 0;
    free.forEach((c, j) => {
      let jl = 0;
      for (let i = 0; i < rows; i++) jl += jac[i * n + j]! * l[i]!;
      const next = q0[c]! - jl / w[j]!;
      step = Math.max(step, Math.abs(next - q[c]!));
      q[c] = next;
    });
    errorsAt(q, e);
    if (step < STEP_TOLERANCE) break;
  }
  if (worst(e) <= ASSEMBLY_ACCURACY) return { iterations: it, violation: worst(e), relaxed: false };
  // Relaxed: min sum w (q - q0)^2 + 20 |e|^2 by Gauss-Newton, (W + 20 J^T J) d = -(W r + 20 J^T e).
  q.set(q0);
  errorsAt(q, e);
  for (let k = 0; k < MAX_ITERATIONS && n > 0; k++, it++) {
    jacobian();
    const a = new Float64Array(n * n);
    const b = new Float64Array(n);
    for (let i = 0; i < n; i++) {
      let je = 0;
      for (let r = 0; r < rows; r++) je += jac[r * n + i]! * e[r]!;
      b[i] = -(w[i]! * (q[free[i]!]! - q0[free[i]!]!) + RELAXED_WEIGHT * je);
      for (let j = 0; j <= i; j++) {
        let s = 0;
        for (let r = 0; r < rows; r++) s += jac[r * n + i]! * jac[r * n + j]!;
        a[i * n + j] = RELAXED_WEIGHT * s + (i === j ? w[i]! : 0);
        a[j * n + i] = a[i * n + j]!;
      }
    }
    const d = solveSemidefinite(a, b, n);
    let step = 0;
    free.forEach((c, j) => {
      q[c] = q[c]! + d[j]!;
      step = Math.max(step, Math.abs(d[j]!));
    });
    errorsAt(q, e);
    if (step < STEP_TOLERANCE) break;
  }
  const violation = worst(e);
  if (violation > RELAXED_LIMIT) {
    let at = 0;
    for (let i = 0; i < rows; i++) if (Math.abs(e[i]!) > Math.abs(e[at]!)) at = i;
    let loop = loops[0]!;
    for (let i = 0, row = 0; i < loops.length && row <= at; i++) {
      loop = loops[i]!;
      row += rowsOf(loop);
    }
    throw new Error(
      `cannot assemble the model: ${loop.type} '${loop.name}' stays ${violation.toExponential(2)} apart ` +
        `(${n} coordinates free to move)`,
    );
  }
  return { iterations: it, violation, relaxed: true };
}

/**
 * Solves A x = b for a symmetric positive semidefinite A by Cholesky with diagonal pivoting; a pivot below
 * REDUNDANT_PIVOT of the largest diagonal is a redundant row (its x 0).
 */
export function solveSemidefinite(a: Float64Array, b0: Float64Array, n: number): Float64Array {
  // Scaled to a unit diagonal first, so a redundant row is told by its own scale (rows of a weight-0
  // coordinate are 1e6 times the others').
  const scale = new Float64Array(n);
  for (let i = 0; i < n; i++) scale[i] = a[i * n + i]! > 0 ? 1 / Math.sqrt(a[i * n + i]!) : 0;
  const m = new Float64Array(n * n);
  for (let i = 0; i < n; i++)
    for (let j = 0; j < n; j++) m[i * n + j] = a[i * n + j]! * scale[i]! * scale[j]!;
  const b = Float64Array.from(b0, (x, i) => x * scale[i]!);
  const order = Array.from({ length: n }, (_, i) => i);
  let largest = 0;
  for (let i = 0; i < n; i++) largest = Math.max(largest, m[i * n + i]!);
  const keep: number[] = [];
  const lower = new Float64Array(n * n);
  // Pivoted Cholesky of the kept rows: L L^T = P A P^T restricted to them.
  for (let k = 0; k < n; k++) {
    let best = k;
    for (let i = k + 1; i < n; i++)
      if (m[order[i]! * n + order[i]!]! > m[order[best]! * n + order[best]!]!) best = i;
    [order[k], order[best]] = [order[best]!, order[k]!];
    const p = order[k]!;
    const d = m[p * n + p]!;
    if (!(d > REDUNDANT_PIVOT * largest)) break;
    const s = Math.sqrt(d);
    const col = keep.length;
    keep.push(p);
    lower[p * n + col] = s;
    for (let i = k + 1; i < n; i++) {
      const r = order[i]!;
      const v = m[r * n + p]! / s;
      lower[r * n + col] = v;
    }
    for (let i = k + 1; i < n; i++) {
      const r = order[i]!;
      for (let j = k + 1; j < n; j++) {
        const c = order[j]!;
        m[r * n + c] = m[r * n + c]! - lower[r * n + col]! * lower[c * n + col]!;
      }
    }
  }
  // Forward and back substitution over the kept rows (the others' x stays 0).
  const k = keep.length;
  const y = new Float64Array(k);
  for (let i = 0; i < k; i++) {
    let s = b[keep[i]!]!;
    for (let j = 0; j < i; j++) s -= lower[keep[i]! * n + j]! * y[j]!;
    y[i] = s / lower[keep[i]! * n + i]!;
  }
  const x = new Float64Array(n);
  for (let i = k - 1; i >= 0; i--) {
    let s = y[i]!;
    for (let j = i + 1; j < k; j++) s -= lower[keep[j]! * n + i]! * x[keep[j]!]!;
    x[keep[i]!] = s / lower[keep[i]! * n + i]!;
  }
  for (let i = 0; i < n; i++) x[i] = x[i]! * scale[i]!;
  return x;
}

/** A projected unit speed below this is a coordinate the constraints hold still (measured: 1e-14 on Neck3dof's pitch). */
const HELD_STILL = 1e-9;

/**
 * OpenSim's MomentArmSolver::computeCouplingVector on a model with body constraints: every speed after Simbody's
 * projectU of a unit speed of coordinate c (the others 0) onto the velocity constraints, over c's own. projectU
 * takes the least change in the speeds with unit weights (SimbodyMatterSubsystemRep::calcUUnitWeightsImpl sets
 * every u weight to 1; enforceVelocityConstraints solves the weighted least squares by a pseudoinverse, dropping
 * redundant rows), so the result is e_c's orthogonal projection onto the constraints' null space. The speeds are
 * every coordinate's (a dependent one's too, its coupler a row u_dep = scale f' u_ind; a Ball's or Free's rotation
 * its angular velocity), the locked coordinates but c held (a row each: OpenSim unlocks c alone), and each loop's
 * relative velocity of its two frames (and for a weld their relative angular velocity) a row each. Null where the
 * constraints hold c still (its projected speed below HELD_STILL: OpenSim divides round-off by round-off there).
 */
export function constrainedCouplingVector(
  tree: KinematicTree,
  loops: readonly CompiledLoop[],
  locked: Uint8Array,
  q: ArrayLike<number>,
  c: number,
): Float64Array | null {
  const n = tree.coordinates.length;
  const rows: Float64Array[] = [];
  for (const k of tree.couplers) {
    const row = new Float64Array(n);
    row[k.dependent] = 1;
    row[k.independent] = row[k.independent]! - k.scale * k.function.derivative(q[k.independent]!);
    rows.push(row);
  }
  for (let k = 0; k < n; k++) {
    if (!locked[k] || k === c) continue;
    const row = new Float64Array(n);
    row[k] = 1;
    rows.push(row);
  }
  const poses = solveTree(tree, q);
  const motions = tree.coordinates.map((_, k) => coordinateMotions(tree, poses, q, k, true));
  for (const l of loops) {
    const p1 = transformPoint(poses.bodies[l.body1]!, l.frame1.translation);
    const p2 = transformPoint(poses.bodies[l.body2]!, l.frame2.translation);
    const size = rowsOf(l);
    const block = Array.from({ length: size }, () => new Float64Array(n));
    for (let k = 0; k < n; k++) {
      const v = sub(pointRate(tree, motions[k]!, l.body2, p2), pointRate(tree, motions[k]!, l.body1, p1));
      if (l.kind === 'pointOnLine') {
        // d/dt of n . (p2 - p1) with n turning with body1: n . (v2 - v1) + (w1 x n) . (p2 - p1).
        let w1 = ZERO;
        for (const m of motions[k]!) if (isInSubtree(tree, m.child, l.body1)) w1 = add(w1, m.angular);
        const r1 = m3.multiply(poses.bodies[l.body1]!.rotation, l.frame1.rotation);
        const d = sub(p2, p1);
        for (let i = 0; i < 2; i++) {
          const normal = vec3(r1[1 + i]!, r1[4 + i]!, r1[7 + i]!);
          block[i]![k] = dot(normal, v) + dot(cross(w1, normal), d);
        }
        continue;
      }
      if (l.kind === 'distance') {
        // d/dt |p2 - p1| = u . (v2 - v1), u the unit direction from p1 to p2.
        const d = sub(p2, p1);
        block[0]![k] = dot(v, d) / Math.sqrt(dot(d, d));
        continue;
      }
      block[0]![k] = v.x;
      block[1]![k] = v.y;
      block[2]![k] = v.z;
      if (size === 6) {
        let w = ZERO;
        for (const m of motions[k]!) {
          const on2 = isInSubtree(tree, m.child, l.body2);
          const on1 = isInSubtree(tree, m.child, l.body1);
          if (on2 && !on1) w = add(w, m.angular);
          else if (on1 && !on2) w = sub(w, m.angular);
        }
        block[3]![k] = w.x;
        block[4]![k] = w.y;
        block[5]![k] = w.z;
      }
    }
    rows.push(...block);
  }
  const m = rows.length;
  const u = new Float64Array(n);
  u[c] = 1;
  if (m === 0) return u;
  // du = A^T y with (A A^T) y = A e_c: the least change that meets A u = 0.
  const a = new Float64Array(m * m);
  const b = new Float64Array(m);
  for (let i = 0; i < m; i++) {
    b[i] = rows[i]![c]!;
    for (let j = 0; j <= i; j++) {
      let s = 0;
      for (let k = 0; k < n; k++) s += rows[i]![k]! * rows[j]![k]!;
      a[i * m + j] = s;
      a[j * m + i] = s;
    }
  }
  const y = solveSemidefinite(a, b, m);
  for (let i = 0; i < m; i++) for (let k = 0; k < n; k++) u[k] = u[k]! - rows[i]![k]! * y[i]!;
  const own = u[c]!;
  if (!(Math.abs(own) > HELD_STILL)) return null;
  for (let k = 0; k < n; k++) u[k] = u[k]! / own;
  return u;
}
