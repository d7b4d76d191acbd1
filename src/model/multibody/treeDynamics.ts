// The equations of motion of a model in its own coordinates, as Simbody forms them for OpenSim (reduced
// coordinates): the generalized coordinates q are the coordinates no coupler sets and nothing holds, their speeds
// u their rates; a dependent coordinate follows its coupler (q_dep = scale f(q_indep), OpenSim 4.6
// CoordinateCouplerConstraint.cpp), a held one stays where it is. Then
//   M(q) qdd = tau + tau_g(q) - c(q, u) - G^T lambda,   G qdd = -(dG/dt) u - 2 beta G u - beta^2 e(q)
// with M = sum over bodies of J^T diag(m, I) J (Kane's method: J a body's centre-of-mass velocity and angular
// velocity per unit speed, through the couplers' chain rule, so a follower's inertia and weight load its
// independent coordinate exactly as the coupler's reaction does in OpenSim), c the bodies' Newton-Euler forces
// at qdd = 0 (their accelerations then taken by central differences along the motion q + t u), and the body
// constraints (loops.ts: point, weld, point on a line, distance) as rows G = de/dq with Baumgarte's
// stabilization of their drift (Baumgarte 1972, "Stabilization of constraints and integrals of motion in
// dynamical systems", Comput. Methods Appl. Mech. Eng. 1: 1-16). Any joint the kinematic tree evaluates is a
// joint here: a coupler's follower may carry joints of its own, and a constraint may hold it.
import { solveTree, type TreePoses } from '../kinematics/forward.ts';
import { coordinateMotions } from '../kinematics/jacobian.ts';
import { applyCouplers, couplingVector, isInSubtree, type KinematicTree } from '../kinematics/tree.ts';
import type { Mat3 } from '../math/mat3.ts';
import * as m3 from '../math/mat3.ts';
import { compose } from '../math/transform.ts';
import type { MassProps } from '../ragdoll/massProps.ts';
import { type CompiledLoop, loopErrors, loopRows, solveSemidefinite } from './loops.ts';

/** rad (or m): the largest coordinate change of the central differences along the motion (velocity terms). */
const ALONG_STEP = 1e-4;
/** A pivot of the mass matrix below this share of its largest diagonal is a coordinate that moves no mass. */
const SINGULAR_PIVOT = 1e-14;
/** rad (or m): the central-difference step of the constraints' Jacobian. */
const CONSTRAINT_STEP = 1e-6;

/** The model's mass matrix is singular (a coordinate that moves no mass): the model cannot be simulated. */
export class SingularMassError extends Error {
  override name = 'SingularMassError';
}

export class TreeDynamics {
  /** Generalized coordinates: the tree coordinate of each. */
  readonly free: Int32Array;
  readonly n: number;
  /** Every tree coordinate at the last pose (held ones at their values, dependent ones from their couplers). */
  readonly q: Float64Array;
  /** The body poses at the last pose (tree order, ground first). */
  poses: TreePoses;
  /**
   * Per generalized coordinate k, per model body b (tree index b + 1): its angular velocity and its origin's
   * velocity per unit u_k, in ground (J[(k * bodies + b) * 6 ..]), at the last jacobian().
   */
  readonly J: Float64Array;
  /** The mass matrix (n x n, row-major) at the last accelerations(). */
  readonly M: Float64Array;
  /** Constraint rows (loops' errors). */
  readonly rows: number;
  private readonly bodies: number;
  private readonly subtree: readonly Int32Array[];
  private readonly coupling: Float64Array;
  private readonly moving: Int32Array;
  private readonly qa: Float64Array;
  private readonly qb: Float64Array;
  private readonly rhs: Float64Array;
  private readonly lower: Float64Array;
  private readonly errors: Float64Array;
  private readonly errorsA: Float64Array;
  private readonly errorsB: Float64Array;
  private readonly G: Float64Array;
  /** Scratch reused by every call: per coordinate, per constraint row, per projection (removeAlong). */
  private readonly vc: Float64Array;
  private readonly shifted: Float64Array;
  private readonly bias: Float64Array;
  private readonly column: Float64Array;
  private readonly solved: Float64Array;
  private along = { Y: new Float64Array(0), A: new Float64Array(0), g: new Float64Array(0) };
  /** Whether `along` holds M^-1 G^T and G M^-1 G^T at the current pose (constrain's, for forcedAccelerations). */
  private alongG = false;

  constructor(
    private readonly tree: KinematicTree,
    /** Per model body (tree index b + 1): its mass properties. */
    private readonly masses: readonly MassProps[],
    free: readonly number[],
    /** Every tree coordinate's initial value: the held ones stay at theirs. */
    initial: Float64Array,
    private readonly gravity: readonly [number, number, number],
    private readonly loops: readonly CompiledLoop[],
    /** 1/s: Baumgarte's rate (the constraints' drift decays as exp(-beta t), critically damped). */
    private readonly beta: number,
  ) {
    this.free = Int32Array.from(free);
    this.n = free.length;
    this.bodies = tree.bodies.length - 1;
    this.q = Float64Array.from(initial);
    // The shifted poses' coordinates: the held ones at their values too.
    this.qa = Float64Array.from(initial);
    this.qb = Float64Array.from(initial);
    this.subtree = tree.bodies.map((_, a) =>
      Int32Array.from(tree.bodies.flatMap((__, b) => (b > 0 && isInSubtree(tree, a, b) ? [b] : []))),
    );
    // The coordinates that move: generalized ones and those their couplers set.
    const nc = tree.coordinates.length;
    const moves = new Uint8Array(nc);
    for (const c of free) moves[c] = 1;
    for (const k of tree.couplers) if (moves[k.independent]) moves[k.dependent] = 1;
    this.moving = Int32Array.from({ length: nc }, (_, c) => c).filter((c) => moves[c] === 1);
    this.coupling = new Float64Array(nc * this.n);
    this.J = new Float64Array(this.n * this.bodies * 6);
    this.M = new Float64Array(this.n * this.n);
    this.rhs = new Float64Array(this.n);
    this.lower = new Float64Array(this.n * this.n);
    this.rows = loopRows(loops);
    this.errors = new Float64Array(this.rows);
    this.errorsA = new Float64Array(this.rows);
    this.errorsB = new Float64Array(this.rows);
    this.G = new Float64Array(this.rows * this.n);
    this.vc = new Float64Array(3 * this.n);
    this.shifted = new Float64Array(this.n);
    this.bias = new Float64Array(this.rows);
    this.column = new Float64Array(this.n);
    this.solved = new Float64Array(this.n);
    this.poses = solveTree(tree, this.q);
  }

  /** Every tree coordinate from the generalized ones (into `out`). */
  expand(q: ArrayLike<number>, out: Float64Array): void {
    for (let k = 0; k < this.n; k++) out[this.free[k]!] = q[k]!;
    applyCouplers(this.tree.couplers, out);
  }

  /** Poses the tree at generalized coordinates q (this.q, this.poses). */
  pose(q: ArrayLike<number>): void {
    this.expand(q, this.q);
    this.poses = solveTree(this.tree, this.q);
    this.alongG = false;
  }

  /** The bodies' velocities per unit speed at the last pose (this.J), through the couplers' chain rule. */
  jacobian(): void {
    const { tree, n, bodies } = this;
    const nc = tree.coordinates.length;
    const C = this.coupling;
    for (let k = 0; k < n; k++) {
      const v = couplingVector(tree, this.q, this.free[k]!);
      for (let c = 0; c < nc; c++) C[c * n + k] = v[c]!;
    }
    const J = this.J;
    J.fill(0);
    const poses = this.poses.bodies;
    for (const c of this.moving) {
      for (const m of coordinateMotions(tree, this.poses, this.q, c)) {
        const a = m.angular;
        for (let k = 0; k < n; k++) {
          const r = C[c * n + k]!;
          if (r === 0) continue;
          for (const b of this.subtree[m.child]!) {
            const o = poses[b]!.translation;
            const dx = o.x - m.origin.x;
            const dy = o.y - m.origin.y;
            const dz = o.z - m.origin.z;
            const i = (k * bodies + b - 1) * 6;
            J[i] = J[i]! + r * a.x;
            J[i + 1] = J[i + 1]! + r * a.y;
            J[i + 2] = J[i + 2]! + r * a.z;
            J[i + 3] = J[i + 3]! + r * (a.y * dz - a.z * dy + m.linear.x);
            J[i + 4] = J[i + 4]! + r * (a.z * dx - a.x * dz + m.linear.y);
            J[i + 5] = J[i + 5]! + r * (a.x * dy - a.y * dx + m.linear.z);
          }
        }
      }
    }
  }

  /** Every tree coordinate's rate (into `out`) at speeds u, at the last jacobian(); held coordinates' 0. */
  coordinateRates(u: ArrayLike<number>, out: Float64Array): void {
    const { n } = this;
    out.fill(0);
    for (const c of this.moving) {
      let s = 0;
      for (let k = 0; k < n; k++) s += this.coupling[c * n + k]! * u[k]!;
      out[c] = s;
    }
  }

  /**
   * Adds the generalized forces of body wrenches (WRENCH_STRIDE per model body: force, then torque about the
   * body's origin, in ground) and of forces on tree coordinates (per unit rate of each: moving path points,
   * actuators, limit forces; a dependent coordinate's reaches its independent one through the chain rule) into
   * `out` (n), at the last jacobian().
   */
  addGeneralizedForces(
    wrenches: Float64Array | null,
    coordinateForces: Float64Array | null,
    out: Float64Array,
  ): void {
    const { n, bodies, J } = this;
    for (let k = 0; k < n; k++) {
      let s = 0;
      if (wrenches !== null) {
        for (let b = 0; b < bodies; b++) {
          const w = 6 * b;
          const i = (k * bodies + b) * 6;
          s +=
            wrenches[w]! * J[i + 3]! +
            wrenches[w + 1]! * J[i + 4]! +
            wrenches[w + 2]! * J[i + 5]! +
            wrenches[w + 3]! * J[i]! +
            wrenches[w + 4]! * J[i + 1]! +
            wrenches[w + 5]! * J[i + 2]!;
        }
      }
      if (coordinateForces !== null) {
        for (const c of this.moving) {
          const f = coordinateForces[c]!;
          if (f !== 0) s += f * this.coupling[c * n + k]!;
        }
      }
      out[k] = out[k]! + s;
    }
  }

  /**
   * The generalized accelerations (into qdd) at coordinates q and speeds u under the applied generalized forces
   * tau (n; gravity is added here): the tree posed at q and its Jacobian formed on the way (`posed`: the caller
   * has posed it at q and formed the Jacobian already).
   */
  accelerations(
    q: ArrayLike<number>,
    u: ArrayLike<number>,
    tau: ArrayLike<number>,
    qdd: Float64Array,
    posed = false,
  ): void {
    const { n, bodies, J, M } = this;
    if (!posed) {
      this.pose(q);
      this.jacobian();
    }
    const poses = this.poses.bodies;
    // Along the motion (q +- h u, qdd = 0): the bodies' accelerations by central differences.
    let top = 0;
    for (let k = 0; k < n; k++) top = Math.max(top, Math.abs(u[k]!));
    const h = top > 0 ? ALONG_STEP / top : 0;
    let ahead: TreePoses | null = null;
    let behind: TreePoses | null = null;
    if (h > 0) {
      for (let k = 0; k < n; k++) this.rhs[k] = q[k]! + h * u[k]!;
      this.expand(this.rhs, this.qa);
      ahead = solveTree(this.tree, this.qa);
      for (let k = 0; k < n; k++) this.rhs[k] = q[k]! - h * u[k]!;
      this.expand(this.rhs, this.qb);
      behind = solveTree(this.tree, this.qb);
    }
    M.fill(0);
    const rhs = this.rhs;
    for (let k = 0; k < n; k++) rhs[k] = tau[k]!;
    const [gx, gy, gz] = this.gravity;
    const vc = this.vc;
    for (let b = 0; b < bodies; b++) {
      const mp = this.masses[b]!;
      const m = mp.mass;
      const I = mp.inertia;
      if (!(m > 0) && I.every((x) => x === 0)) continue;
      const X = poses[b + 1]!;
      const R = X.rotation;
      // The centre of mass from the origin, and the inertia about it, in ground.
      const lc = mp.com;
      const rx = R[0] * lc.x + R[1] * lc.y + R[2] * lc.z;
      const ry = R[3] * lc.x + R[4] * lc.y + R[5] * lc.z;
      const rz = R[6] * lc.x + R[7] * lc.y + R[8] * lc.z;
      const Ig = rotateInertia(R, I);
      let wx = 0;
      let wy = 0;
      let wz = 0;
      for (let k = 0; k < n; k++) {
        const i = (k * bodies + b) * 6;
        const ax = J[i]!;
        const ay = J[i + 1]!;
        const az = J[i + 2]!;
        vc[3 * k] = J[i + 3]! + ay * rz - az * ry;
        vc[3 * k + 1] = J[i + 4]! + az * rx - ax * rz;
        vc[3 * k + 2] = J[i + 5]! + ax * ry - ay * rx;
        wx += ax * u[k]!;
        wy += ay * u[k]!;
        wz += az * u[k]!;
      }
      for (let k = 0; k < n; k++) {
        const ik = (k * bodies + b) * 6;
        const ax = J[ik]!;
        const ay = J[ik + 1]!;
        const az = J[ik + 2]!;
        const iwx = Ig[0] * ax + Ig[1] * ay + Ig[2] * az;
        const iwy = Ig[3] * ax + Ig[4] * ay + Ig[5] * az;
        const iwz = Ig[6] * ax + Ig[7] * ay + Ig[8] * az;
        for (let l = k; l < n; l++) {
          const il = (l * bodies + b) * 6;
          const v =
            m *
              (vc[3 * k]! * vc[3 * l]! + vc[3 * k + 1]! * vc[3 * l + 1]! + vc[3 * k + 2]! * vc[3 * l + 2]!) +
            iwx * J[il]! +
            iwy * J[il + 1]! +
            iwz * J[il + 2]!;
          M[k * n + l] = M[k * n + l]! + v;
        }
        rhs[k] = rhs[k]! + m * (gx * vc[3 * k]! + gy * vc[3 * k + 1]! + gz * vc[3 * k + 2]!);
      }
      if (ahead === null || behind === null) continue;
      // The centre of mass's acceleration and the angular acceleration along the motion at qdd = 0.
      const A = ahead.bodies[b + 1]!;
      const B = behind.bodies[b + 1]!;
      const ca = comOf(A, lc);
      const cb = comOf(B, lc);
      const h2 = h * h;
      const acx = (ca[0] - 2 * (X.translation.x + rx) + cb[0]) / h2;
      const acy = (ca[1] - 2 * (X.translation.y + ry) + cb[1]) / h2;
      const acz = (ca[2] - 2 * (X.translation.z + rz) + cb[2]) / h2;
      const [pa, pb, pc] = turnRate(A.rotation, R, h);
      const [qa, qb, qc] = turnRate(R, B.rotation, h);
      const alx = (pa - qa) / h;
      const aly = (pb - qb) / h;
      const alz = (pc - qc) / h;
      // Newton-Euler at qdd = 0: m a_c, and I alpha + w x I w about the centre of mass.
      const iwx = Ig[0] * wx + Ig[1] * wy + Ig[2] * wz;
      const iwy = Ig[3] * wx + Ig[4] * wy + Ig[5] * wz;
      const iwz = Ig[6] * wx + Ig[7] * wy + Ig[8] * wz;
      const tx = Ig[0] * alx + Ig[1] * aly + Ig[2] * alz + (wy * iwz - wz * iwy);
      const ty = Ig[3] * alx + Ig[4] * aly + Ig[5] * alz + (wz * iwx - wx * iwz);
      const tz = Ig[6] * alx + Ig[7] * aly + Ig[8] * alz + (wx * iwy - wy * iwx);
      for (let k = 0; k < n; k++) {
        const ik = (k * bodies + b) * 6;
        rhs[k] =
          rhs[k]! -
          m * (acx * vc[3 * k]! + acy * vc[3 * k + 1]! + acz * vc[3 * k + 2]!) -
          (tx * J[ik]! + ty * J[ik + 1]! + tz * J[ik + 2]!);
      }
    }
    for (let k = 0; k < n; k++) for (let l = 0; l < k; l++) M[k * n + l] = M[l * n + k]!;
    const singular = cholesky(M, this.lower, n);
    if (singular >= 0) {
      throw new SingularMassError(
        `the mass matrix is singular: ${this.tree.coordinates[this.free[singular]!]} moves no mass the ` +
          "coordinates before it do not move (bodies without mass); OpenSim 4.6's accelerations are NaN for such " +
          'a model too',
      );
    }
    solveCholesky(this.lower, n, rhs, qdd);
    if (this.rows === 0) return;
    this.constrain(q, u, h, ahead, behind, qdd);
  }

  /**
   * The accelerations that applied generalized forces tau alone give (into out), the loops held: M^-1 tau less
   * its part along the loops' rows, at the last accelerations()'s q (its factor and rows).
   */
  forcedAccelerations(tau: ArrayLike<number>, out: Float64Array): void {
    solveCholesky(this.lower, this.n, tau, out);
    if (this.rows > 0) this.removeAlong(this.G, this.rows, null, out, this.alongG);
  }

  /**
   * An inelastic stop (into u): the speeds projected, in the mass matrix's metric, onto those that keep the loops
   * and hold each generalized coordinate of `stops` still, u -= M^-1 C^T (C M^-1 C^T)^-1 C u with C the loops'
   * rows and a unit row per stop (the least change in kinetic energy: a plastic impact on the stops, Moreau's
   * sweeping process, Moreau 1988, "Unilateral contact and dry friction in finite freedom dynamics"), M and the
   * loops' rows at q.
   */
  stop(q: ArrayLike<number>, u: Float64Array, stops: readonly number[]): void {
    const { n } = this;
    const scratch = new Float64Array(n);
    this.accelerations(q, u, scratch, scratch);
    const rows = this.rows + stops.length;
    const C = new Float64Array(rows * n);
    C.set(this.G.subarray(0, this.rows * n));
    stops.forEach((k, i) => {
      C[(this.rows + i) * n + k] = 1;
    });
    this.removeAlong(C, rows, null, u);
  }

  /**
   * x -= M^-1 C^T lambda with (C M^-1 C^T) lambda = C x - b (b null: 0), so that C x = b after, in the metric of
   * M (the last accelerations()'s factor); C is rows x n, row-major; redundant rows dropped at their pivots.
   */
  private removeAlong(
    C: Float64Array,
    rows: number,
    b: Float64Array | null,
    x: Float64Array,
    reuse = false,
  ): void {
    const { n } = this;
    if (this.along.g.length !== rows) {
      this.along = {
        Y: new Float64Array(n * rows),
        A: new Float64Array(rows * rows),
        g: new Float64Array(rows),
      };
    }
    const { Y, A, g } = this.along;
    if (!reuse) {
      const col = this.column;
      const y = this.solved;
      for (let r = 0; r < rows; r++) {
        for (let k = 0; k < n; k++) col[k] = C[r * n + k]!;
        solveCholesky(this.lower, n, col, y);
        for (let k = 0; k < n; k++) Y[k * rows + r] = y[k]!;
      }
      for (let r = 0; r < rows; r++) {
        for (let c = 0; c < rows; c++) {
          let t = 0;
          for (let k = 0; k < n; k++) t += C[r * n + k]! * Y[k * rows + c]!;
          A[r * rows + c] = t;
        }
      }
    }
    this.alongG = C === this.G;
    for (let r = 0; r < rows; r++) {
      let s = 0;
      for (let k = 0; k < n; k++) s += C[r * n + k]! * x[k]!;
      g[r] = b === null ? s : s - b[r]!;
    }
    const lambda = solveSemidefinite(A, g, rows);
    for (let k = 0; k < n; k++) {
      let s = 0;
      for (let r = 0; r < rows; r++) s += Y[k * rows + r]! * lambda[r]!;
      x[k] = x[k]! - s;
    }
  }

  /**
   * The point and weld loops' rows of G from the bodies' Jacobian: frame2's origin's velocity less frame1's, and
   * for a weld R1^T (w2 - w1), the rate of its rotation error's axial vector where the frames agree (loopErrors).
   */
  private pointJacobian(): void {
    const { n, bodies, J, G } = this;
    const poses = this.poses.bodies;
    let r = 0;
    for (const l of this.loops) {
      const f1 = compose(poses[l.body1]!, l.frame1);
      const f2 = compose(poses[l.body2]!, l.frame2);
      const R = f1.rotation;
      for (let k = 0; k < n; k++) {
        let vx = 0;
        let vy = 0;
        let vz = 0;
        let wx = 0;
        let wy = 0;
        let wz = 0;
        for (const [b, p, sign] of [
          [l.body2, f2.translation, 1],
          [l.body1, f1.translation, -1],
        ] as const) {
          if (b === 0) continue;
          const i = (k * bodies + b - 1) * 6;
          const o = poses[b]!.translation;
          const dx = p.x - o.x;
          const dy = p.y - o.y;
          const dz = p.z - o.z;
          const ax = J[i]!;
          const ay = J[i + 1]!;
          const az = J[i + 2]!;
          vx += sign * (J[i + 3]! + ay * dz - az * dy);
          vy += sign * (J[i + 4]! + az * dx - ax * dz);
          vz += sign * (J[i + 5]! + ax * dy - ay * dx);
          wx += sign * ax;
          wy += sign * ay;
          wz += sign * az;
        }
        G[r * n + k] = vx;
        G[(r + 1) * n + k] = vy;
        G[(r + 2) * n + k] = vz;
        if (l.kind === 'weld') {
          G[(r + 3) * n + k] = R[0] * wx + R[3] * wy + R[6] * wz;
          G[(r + 4) * n + k] = R[1] * wx + R[4] * wy + R[7] * wz;
          G[(r + 5) * n + k] = R[2] * wx + R[5] * wy + R[8] * wz;
        }
      }
      r += l.kind === 'weld' ? 6 : 3;
    }
  }

  /**
   * The constraints' multipliers on the unconstrained accelerations qdd (replaced by the constrained ones):
   * G a = b with b = -(dG/dt) u - 2 beta G u - beta^2 e, a = a0 - M^-1 G^T lambda, (G M^-1 G^T) lambda = G a0 - b
   * (redundant rows dropped at their pivots).
   */
  private constrain(
    q: ArrayLike<number>,
    u: ArrayLike<number>,
    h: number,
    ahead: TreePoses | null,
    behind: TreePoses | null,
    qdd: Float64Array,
  ): void {
    const { n, rows, G, loops } = this;
    loopErrors(this.poses.bodies, loops, this.errors);
    if (loops.every((l) => l.kind === 'point' || l.kind === 'weld')) this.pointJacobian();
    else {
      // A line's or a distance's rows turn with the line: their Jacobian by central differences.
      const shifted = this.shifted;
      for (let k = 0; k < n; k++) {
        for (let i = 0; i < n; i++) shifted[i] = q[i]!;
        shifted[k] = q[k]! + CONSTRAINT_STEP;
        this.expand(shifted, this.qa);
        loopErrors(solveTree(this.tree, this.qa).bodies, loops, this.errorsA);
        shifted[k] = q[k]! - CONSTRAINT_STEP;
        this.expand(shifted, this.qb);
        loopErrors(solveTree(this.tree, this.qb).bodies, loops, this.errorsB);
        for (let r = 0; r < rows; r++)
          G[r * n + k] = (this.errorsA[r]! - this.errorsB[r]!) / (2 * CONSTRAINT_STEP);
      }
    }
    const b = this.bias;
    if (ahead !== null && behind !== null) {
      loopErrors(ahead.bodies, loops, this.errorsA);
      loopErrors(behind.bodies, loops, this.errorsB);
    }
    const beta = this.beta;
    for (let r = 0; r < rows; r++) {
      let gu = 0;
      for (let k = 0; k < n; k++) gu += G[r * n + k]! * u[k]!;
      const along =
        ahead !== null ? (this.errorsA[r]! - 2 * this.errors[r]! + this.errorsB[r]!) / (h * h) : 0;
      b[r] = -along - 2 * beta * gu - beta * beta * this.errors[r]!;
    }
    this.removeAlong(G, rows, b, qdd);
  }
}

/** R I R^T (row-major). */
function rotateInertia(R: Mat3, I: Mat3): Mat3 {
  return m3.multiply(m3.multiply(R, I), m3.transpose(R));
}

function comOf(
  X: { rotation: ArrayLike<number>; translation: { x: number; y: number; z: number } },
  c: { x: number; y: number; z: number },
): [number, number, number] {
  const R = X.rotation;
  return [
    X.translation.x + R[0]! * c.x + R[1]! * c.y + R[2]! * c.z,
    X.translation.y + R[3]! * c.x + R[4]! * c.y + R[5]! * c.z,
    X.translation.z + R[6]! * c.x + R[7]! * c.y + R[8]! * c.z,
  ];
}

/** The angular velocity (in ground) that turns `from` into `to` over h: the axial vector of to from^T's antisymmetric part over h. */
function turnRate(to: ArrayLike<number>, from: ArrayLike<number>, h: number): [number, number, number] {
  // D = to * from^T; D[i][j] = sum_k to[i][k] from[j][k].
  const d = (i: number, j: number) =>
    to[i * 3]! * from[j * 3]! + to[i * 3 + 1]! * from[j * 3 + 1]! + to[i * 3 + 2]! * from[j * 3 + 2]!;
  return [(0.5 * (d(2, 1) - d(1, 2))) / h, (0.5 * (d(0, 2) - d(2, 0))) / h, (0.5 * (d(1, 0) - d(0, 1))) / h];
}

/**
 * L L^T = A (n x n, row-major, positive definite) into `lower`; the first row whose pivot is not positive
 * (relative to the largest diagonal: round-off of rows that should cancel), or -1.
 */
export function cholesky(A: Float64Array, lower: Float64Array, n: number): number {
  let largest = 0;
  for (let j = 0; j < n; j++) largest = Math.max(largest, A[j * n + j]!);
  lower.fill(0);
  for (let j = 0; j < n; j++) {
    let d = A[j * n + j]!;
    for (let k = 0; k < j; k++) d -= lower[j * n + k]! * lower[j * n + k]!;
    if (!(d > SINGULAR_PIVOT * largest)) return j;
    const s = Math.sqrt(d);
    lower[j * n + j] = s;
    for (let i = j + 1; i < n; i++) {
      let v = A[i * n + j]!;
      for (let k = 0; k < j; k++) v -= lower[i * n + k]! * lower[j * n + k]!;
      lower[i * n + j] = v / s;
    }
  }
  return -1;
}

/** x = A^-1 b from cholesky's factor (b and x may be one array). */
export function solveCholesky(lower: Float64Array, n: number, b: ArrayLike<number>, x: Float64Array): void {
  for (let i = 0; i < n; i++) {
    let s = b[i]!;
    for (let k = 0; k < i; k++) s -= lower[i * n + k]! * x[k]!;
    x[i] = s / lower[i * n + i]!;
  }
  for (let i = n - 1; i >= 0; i--) {
    let s = x[i]!;
    for (let k = i + 1; k < n; k++) s -= lower[k * n + i]! * x[k]!;
    x[i] = s / lower[i * n + i]!;
  }
}
