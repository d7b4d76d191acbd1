// The whole-body balance QP: one quadratic programme per control tick over the muscle activations a (92) and
// the ground forces (a linearised friction cone at each sole corner of each supporting foot: 4 corners x 4
// pyramid edges, rho >= 0), subject to the whole body's equations of motion with its six pelvis rows
// (ragdollDynamics.ts):
//
//   M nu' + h = tau_passive + sum_i R_i (F_i^0 + a_i F_i^1) + sum_c J_c^T B_c rho_c
//
// (R_i: muscle i's moment arms on the controlled coordinates, zero on the pelvis's rows; F^0 + a F^1 its
// force linear in activation at its fiber state, muscleForce.ts; tau_passive the arms' and neck's springs
// and dampers). The accelerations are eliminated with the equality, nu' = M^-1 (...), which leaves a dense
// least-squares problem in (a, rho) with bounds only (Lee, Park & Lee 2014, Locomotion control for
// many-muscle humanoids, ACM TOG 33(6):218; de Lasa, Mordatch & Hertzmann 2010, Feature-based locomotion
// controllers, ACM TOG 29(4):131, for the weighted task terms), solved by the project's active-set solver
// (boxQP.ts, unbounded above for rho):
//
//   minimise  1/2 sum a_i^2 + 1/2 w_rho sum rho^2 + 1/2 sum_j W_j (c_j . nu' + beta_j - d_j)^2
//
// with the tasks j, each a row c_j of the accelerations, its velocity-product term beta_j and the wanted value
// d_j: the supporting feet not accelerating (angular and the sole centre's linear, damped by footDamping: heavily
// weighted), the centre of mass's horizontal acceleration toward its reference over the support (a PD law),
// pelvis and trunk orientation (PD toward their start), and every controlled coordinate's acceleration from
// jointFeedback.ts (targets: their weight; coordinates without a target: held with a low weight, so the
// balance chooses them). Row j of A is c_j^T M^-1 times each unknown's generalized force: the rows are
// solved through M once (G = C M^-1) and dotted with the few coordinates each muscle crosses. No array is
// allocated per tick (V8 still boxes some doubles: about 1.9 kB a tick with the statics and dynamics, measured by
// heapUsed over 2000 ticks; the stance's tick 6.4 kB the same way).
import { POSE_STRIDE } from '../model/kinematics/layout.ts';
import { soleOf } from '../model/ragdoll/colliders.ts';
import { type BoxQPResult, type FactoredBoxQPProblem, FactoredBoxQPSolver } from './boxQP.ts';
import type { LinearForces } from './muscleForce.ts';
import type { Plant } from './plant.ts';
import { PELVIS_DOFS, RagdollDynamics } from './ragdollDynamics.ts';
import type { RagdollStatics } from './ragdollStatics.ts';

export interface WholeBodyGains {
  /** Weights W_j of the tasks (per (m/s^2)^2 or (rad/s^2)^2; an activation squared costs 1). */
  readonly footWeight: number;
  readonly comWeight: number;
  readonly pelvisWeight: number;
  readonly trunkWeight: number;
  readonly targetWeight: number;
  readonly heldWeight: number;
  /** The supporting ankles' (the COM task positions them, as the stance leaves them free). */
  readonly freeWeight: number;
  /** Weight of the ground forces (in units of the body's weight over the contact points), squared. */
  readonly forceWeight: number;
  /**
   * How far a muscle's force goes from its tendon force now toward the activation's held-fiber force within one
   * tick (1: all the way; the activation and fiber dynamics make it a fraction).
   */
  readonly forceResponse: number;
  /** Weight of each activation's change from the last tick, squared (the muscles follow their excitations late). */
  readonly smoothWeight: number;
  /**
   * s: on one support the COM's reference moves by the integral of its error over this (0: no integral; the
   * pose controller's), at most comIntegralLimit (m).
   */
  readonly comIntegralTime: number;
  readonly comIntegralLimit: number;
  /** COM feedback: natural frequency (rad/s) and damping ratio. */
  readonly comFrequency: number;
  readonly comDamping: number;
  /** Pelvis and trunk orientation feedback: natural frequency (rad/s) and damping ratio. */
  readonly orientationFrequency: number;
  readonly orientationDamping: number;
  /**
   * The share of the pelvis and trunk weights on their pitch (about ground z): a squat or a lean pitches them
   * (the COM task positions them through the ankles), so pitch is held only loosely.
   */
  readonly pitchShare: number;
  /**
   * On one foot, the share of the pelvis and trunk orientation weights (measured, subtalar feet: at 1 the pelvis
   * dropped on the lifted side and opensim fell in 4 of 7 single-leg cases; at 0.3, 1 fell and 4 held within 5
   * deg; 0.1, 0.2, 0.5 and 10 worse).
   */
  readonly oneSupportOrientationShare: number;
  /** 1/s: a supporting foot's velocity is damped toward rest at this rate (0: measured, 20 chattered). */
  readonly footDamping: number;
  /** Friction coefficient of the pyramid. */
  readonly friction: number;
}

// Chosen by standing runs (scripts/bench-stance.ts --balance qp), not from literature. The friction stays below
// the plant's 1.0 (src/sim/world.ts FOOT_FRICTION): the pyramid's edges reach mu only along its axes.
export const DEFAULT_WHOLE_BODY_GAINS: WholeBodyGains = Object.freeze({
  footWeight: 1e4,
  // Above the joints' (measured: at 1e3 a squat's hips and knees, followed fast, carried the COM behind the heels).
  comWeight: 1e4,
  pelvisWeight: 30,
  trunkWeight: 30,
  targetWeight: 10,
  heldWeight: 10,
  // As held: with the supporting ankles nearly free (0.01) the body sank into a crouch in quiet standing.
  freeWeight: 3,
  forceWeight: 1e-3,
  smoothWeight: 10,
  forceResponse: 1,
  comIntegralTime: 1,
  comIntegralLimit: 0.05,
  comFrequency: 4,
  comDamping: 1,
  orientationFrequency: 8,
  orientationDamping: 1,
  pitchShare: 0.1,
  oneSupportOrientationShare: 0.3,
  footDamping: 0,
  friction: 0.8,
});

/** Contact points a foot: the sole's corners. */
const CORNERS = 4;
/** Friction pyramid edges a contact point. */
const EDGES = 4;
/** Task rows: 6 a supporting foot, 2 for the COM, 3 pelvis, 3 trunk, one a controlled coordinate. */
const FIXED_ROWS = 12 + 2 + 3 + 3;

export class WholeBodyQP {
  readonly dynamics: RagdollDynamics;
  /** Per foot (right, left) and corner: the ground force the last solve chose (3, N). */
  readonly cornerForces = new Float64Array(2 * CORNERS * 3);
  /** The generalized accelerations the last solve's activations and ground forces give (M^-1 (...), dof). */
  readonly accelerations: Float64Array;
  /** The largest acceleration residual of the supporting feet's rows in the last solve (m/s^2 or rad/s^2). */
  footResidual = 0;
  /**
   * Per foot (right, left): the largest normal force its corners may take together, N (Infinity: none); a foot
   * about to lift is unloaded through it before its contacts go.
   */
  readonly loadLimit = new Float64Array(2).fill(Number.POSITIVE_INFINITY);
  /** Per foot (right, left): whether it was a support (its contacts and no-acceleration rows in the QP). */
  readonly supporting = new Uint8Array(2);
  private readonly solver: FactoredBoxQPSolver;
  /**
   * The last solve's problem as the solver saw it: unknowns z = a - c (the muscles, shifted by the smoothness
   * centre c: see solve) then the pyramid edges' forces, rows the tasks.
   */
  readonly problem: FactoredBoxQPProblem;
  private readonly H: Float64Array;
  private readonly bStart: Int32Array;
  private readonly bIndex: Int32Array;
  private readonly bValue: Float64Array;
  /** Per foot: its first column of H this tick (a supporting foot's six). */
  private readonly footFactor = new Int32Array(2);
  /** A vector of the factors (B c, B z). */
  private readonly factorScratch: Float64Array;
  private readonly b: Float64Array;
  private readonly lower: Float64Array;
  private readonly upper: Float64Array;
  private readonly weights: Float64Array;
  private readonly rho: Float64Array;
  private readonly x: Float64Array;
  private readonly centre: Float64Array;
  private readonly muscles: number;
  private readonly m: number;
  /** Controlled coordinate k's generalized speed (dof index). */
  private readonly controlledDof: Int32Array;
  /** Per foot: its body and its sole (heel, toe, y, z centre, half width) in the body frame. */
  private readonly feet: readonly {
    body: number;
    x0: number;
    x1: number;
    y: number;
    zc: number;
    halfWidth: number;
  }[];
  /** Task rows c_j (dof each) and each row's non-zero speeds (rowNonZero from rowNonZeroStart[j]). */
  private readonly C: Float64Array;
  private readonly rowNonZero: Int32Array;
  private readonly rowNonZeroStart: Int32Array;
  /** G = C M^-1 by speeds (dof x m; the usedDofs' rows). */
  private readonly Gt: Float64Array;
  /** The speeds whose columns of G the columns of A use: the controlled coordinates' and the feet's. */
  private readonly usedDofs: Int32Array;
  /** Four rows of M^-1 (4 dof), or M^-1 tau0 (the first dof). */
  private readonly minvRow: Float64Array;
  /** One pyramid edge's (or a foot's) wrench at the foot's centre of mass: moment (3), force (3). */
  private readonly edgeForce = new Float64Array(6);
  private readonly beta: Float64Array;
  private readonly desired: Float64Array;
  private readonly rowWeight: Float64Array;
  private readonly tau0: Float64Array;
  private readonly tau: Float64Array;
  /** Per muscle this tick: its non-zero moment arms' coordinates (armIndex from armStart[i]), statics order. */
  private readonly armStart: Int32Array;
  private readonly armIndex: Int32Array;
  /** Per contact point: its Jacobian (3 x dof), its bias (3) and its foot, corner. */
  private readonly pointJ: Float64Array;
  private readonly pointBias = new Float64Array(3);
  private readonly corners = new Float64Array(3 * 2 * CORNERS);
  private readonly solePoint = new Float64Array(3);
  private readonly cornerFoot = new Int32Array(2 * CORNERS);
  private readonly pelvisReference = new Float64Array(9);
  private readonly trunkReference = new Float64Array(9);
  private readonly comScratch = new Float64Array(6);
  private readonly forceScale: number;
  private readonly trunk: number;

  constructor(
    private readonly plant: Plant,
    private readonly statics: RagdollStatics,
    readonly gains: WholeBodyGains = DEFAULT_WHOLE_BODY_GAINS,
  ) {
    this.dynamics = new RagdollDynamics(plant, statics);
    const dof = this.dynamics.dof;
    this.muscles = plant.muscleNames.length;
    const controlled = statics.coordinates;
    this.controlledDof = Int32Array.from(controlled, (c) => plant.coordinateNames.indexOf(c));
    this.m = FIXED_ROWS + controlled.length;
    const nMax = this.muscles + 2 * CORNERS * EDGES;
    const pMax = controlled.length + 2 * 6;
    this.solver = new FactoredBoxQPSolver(nMax, this.m, pMax);
    this.H = new Float64Array(pMax * this.m);
    this.bStart = new Int32Array(nMax + 1);
    this.bIndex = new Int32Array(this.muscles * controlled.length + 2 * CORNERS * EDGES * 6);
    this.bValue = new Float64Array(this.bIndex.length);
    this.factorScratch = new Float64Array(pMax);
    this.b = new Float64Array(this.m);
    this.lower = new Float64Array(nMax);
    this.upper = new Float64Array(nMax);
    this.weights = new Float64Array(nMax);
    this.rho = new Float64Array(this.m);
    this.x = new Float64Array(nMax);
    this.centre = new Float64Array(nMax);
    this.problem = {
      n: nMax,
      m: this.m,
      p: pMax,
      H: this.H,
      bStart: this.bStart,
      bIndex: this.bIndex,
      bValue: this.bValue,
      b: this.b,
      lower: this.lower,
      upper: this.upper,
      weights: this.weights,
      rho: this.rho,
    };
    this.C = new Float64Array(this.m * dof);
    this.rowNonZero = new Int32Array(this.m * dof);
    this.rowNonZeroStart = new Int32Array(this.m + 1);
    this.Gt = new Float64Array(this.m * dof);
    this.minvRow = new Float64Array(4 * dof);
    this.beta = new Float64Array(this.m);
    this.desired = new Float64Array(this.m);
    this.rowWeight = new Float64Array(this.m);
    this.tau0 = new Float64Array(dof);
    this.pointJ = new Float64Array(3 * dof);
    this.accelerations = new Float64Array(dof);
    this.tau = new Float64Array(dof);
    this.armStart = new Int32Array(this.muscles + 1);
    this.armIndex = new Int32Array(this.muscles * controlled.length);
    this.feet = (['r', 'l'] as const).map((side) => {
      const s = soleOf(plant.spec, side);
      return { body: s.body, x0: s.heel, x1: s.toe, y: s.y, zc: s.z, halfWidth: s.halfWidth };
    });
    const used = new Set<number>(this.controlledDof);
    for (const foot of this.feet) for (const k of this.dynamics.bodyDofs[foot.body]!) used.add(k);
    this.usedDofs = Int32Array.from([...used].sort((x, y) => x - y));
    this.forceScale = (plant.spec.totalMass * plant.gravity) / (2 * CORNERS);
    this.trunk = plant.spec.bodies.findIndex((b) => b.name === 'torso');
  }

  /** The orientation references from the current state (statics updated): the pelvis and the trunk as they are. */
  start(): void {
    this.pelvisReference.set(this.statics.rotations.subarray(0, 9));
    this.trunkReference.set(this.statics.rotations.subarray(9 * this.trunk, 9 * this.trunk + 9));
    this.solver.reset();
  }

  /**
   * One solve at the current state (statics updated): `support` says which feet bear the body (1 right, 2 left,
   * 3 both), `comReference` (x, z) where the COM is steered, `accelerations` the wanted accelerations of the
   * controlled coordinates (statics order), `targeted` which of them have a target (the others are held with
   * the low weight) and `free` which of them the balance positions alone (the supporting ankles). Muscle bounds
   * in `lower` / `upper`; activations into `out`.
   */
  solve(
    forces: LinearForces,
    tendonForces: Float64Array,
    lower: Float64Array,
    upper: Float64Array,
    support: number,
    comReference: Float64Array,
    accelerations: Float64Array,
    targeted: Uint8Array,
    free: Uint8Array,
    out: Float64Array,
    maxIterations: number,
  ): BoxQPResult {
    const dyn = this.dynamics;
    const st = this.statics;
    const g = this.gains;
    dyn.update();
    dyn.factor();
    const dof = dyn.dof;
    const nm = this.muscles;
    const C = this.C;
    C.fill(0);
    let row = 0;
    const J = dyn.bodyJacobians;
    // Supporting feet: angular acceleration and the sole centre's linear acceleration damped toward rest.
    let contacts = 0;
    for (let f = 0; f < 2; f++) {
      this.supporting[f] = (support >> f) & 1;
      if (this.supporting[f] === 0) continue;
      const foot = this.feet[f]!;
      const b = foot.body;
      for (let a = 0; a < 3; a++) {
        copyRow(J, 6 * dof * b + a * dof, C, row * dof, dof);
        this.beta[row] = dyn.bias[6 * b + a]!;
        this.desired[row] = -g.footDamping * dyn.omega[3 * b + a]!;
        this.rowWeight[row] = g.footWeight;
        row++;
      }
      this.footPoint(f, 0.5 * (foot.x0 + foot.x1), foot.zc);
      for (let a = 0; a < 3; a++) {
        copyRow(this.pointJ, a * dof, C, row * dof, dof);
        let v = 0;
        for (let k = 0; k < dof; k++) v += this.pointJ[a * dof + k]! * dyn.nu[k]!;
        this.beta[row] = this.pointBias[a]!;
        this.desired[row] = -g.footDamping * v;
        this.rowWeight[row] = g.footWeight;
        row++;
      }
      for (let i = 0; i < CORNERS; i++) {
        const x = i === 0 || i === 3 ? foot.x0 : foot.x1;
        const z = i < 2 ? foot.zc + foot.halfWidth : foot.zc - foot.halfWidth;
        this.cornerInGround(f, x, z, 3 * contacts);
        this.cornerFoot[contacts] = f * CORNERS + i;
        contacts++;
      }
    }
    // The centre of mass, horizontally.
    const com = this.plant.centreOfMass(this.comScratch);
    const mass = this.plant.spec.totalMass;
    const wc = g.comFrequency;
    for (let a = 0; a < 3; a += 2) {
      let bias = 0;
      for (let b = 0; b < this.plant.spec.bodies.length; b++) {
        const mb = this.plant.spec.bodies[b]!.mass.mass / mass;
        const o = 6 * dof * b + (3 + a) * dof;
        const list = dyn.bodyDofs[b]!;
        for (let t = 0; t < list.length; t++) {
          const k = list[t]!;
          C[row * dof + k] = C[row * dof + k]! + mb * J[o + k]!;
        }
        bias += mb * dyn.bias[6 * b + 3 + a]!;
      }
      const ref = comReference[a === 0 ? 0 : 1]!;
      this.beta[row] = bias;
      this.desired[row] = wc * wc * (ref - com[a]!) - 2 * g.comDamping * wc * com[3 + a]!;
      this.rowWeight[row] = g.comWeight;
      row++;
    }
    // Pelvis and trunk orientation.
    const wo = g.orientationFrequency;
    for (let which = 0; which < 2; which++) {
      const body = which === 0 ? 0 : this.trunk;
      const reference = which === 0 ? this.pelvisReference : this.trunkReference;
      const one = support !== 3 ? g.oneSupportOrientationShare : 1;
      const weight = (which === 0 ? g.pelvisWeight : g.trunkWeight) * one;
      const R = st.rotations;
      const r = 9 * body;
      for (let a = 0; a < 3; a++) {
        copyRow(J, 6 * dof * body + a * dof, C, row * dof, dof);
        // Orientation error: 1/2 sum over columns of R_i x Rref_i (small-angle rotation vector, ground).
        const a1 = (a + 1) % 3;
        const a2 = (a + 2) % 3;
        let e = 0;
        for (let col = 0; col < 3; col++) {
          e +=
            R[r + 3 * a1 + col]! * reference[3 * a2 + col]! - R[r + 3 * a2 + col]! * reference[3 * a1 + col]!;
        }
        this.beta[row] = dyn.bias[6 * body + a]!;
        this.desired[row] = wo * wo * 0.5 * e - 2 * g.orientationDamping * wo * dyn.omega[3 * body + a]!;
        this.rowWeight[row] = a === 2 ? g.pitchShare * weight : weight;
        row++;
      }
    }
    // The controlled coordinates.
    for (let k = 0; k < this.controlledDof.length; k++) {
      C[row * dof + this.controlledDof[k]!] = 1;
      this.beta[row] = 0;
      this.desired[row] = accelerations[k]!;
      this.rowWeight[row] = free[k] === 1 ? g.freeWeight : targeted[k] === 1 ? g.targetWeight : g.heldWeight;
      row++;
    }
    const m = row;
    // G = C M^-1 by speeds (Gt[k m + j] = G[j dof + k]), on the speeds the columns use (the controlled
    // coordinates' and the feet's): row k of M^-1 (M symmetric, one solve of e_k) dotted with each task row's
    // non-zero entries. A generalized force's column of A is then a sum of contiguous columns of Gt.
    const Gt = this.Gt;
    const nz = this.rowNonZero;
    const nzStart = this.rowNonZeroStart;
    listNonZero(C, m, dof, nzStart, nz);
    const minv = this.minvRow;
    const used = this.usedDofs;
    // Four rows of M^-1 at a time (RagdollDynamics.solveFour; each the doubles of its own solve), the last group
    // padded with zero rows (their lanes cost a few operations and are not stored).
    for (let t = 0; t < used.length; t += 4) {
      const count = Math.min(4, used.length - t);
      minv.fill(0);
      for (let r = 0; r < count; r++) minv[r * dof + used[t + r]!] = 1;
      dyn.solveFour(minv, 0, 4);
      const k0 = used[t]! * m;
      const k1 = count > 1 ? used[t + 1]! * m : -1;
      const k2 = count > 2 ? used[t + 2]! * m : -1;
      const k3 = count > 3 ? used[t + 3]! * m : -1;
      for (let j = 0; j < m; j++) {
        let s0 = 0;
        let s1 = 0;
        let s2 = 0;
        let s3 = 0;
        for (let q = nzStart[j]!, qe = nzStart[j + 1]!; q < qe; q++) {
          const k = nz[q]!;
          const c = C[j * dof + k]!;
          s0 += c * minv[k]!;
          s1 += c * minv[dof + k]!;
          s2 += c * minv[2 * dof + k]!;
          s3 += c * minv[3 * dof + k]!;
        }
        Gt[k0 + j] = s0;
        if (k1 >= 0) Gt[k1 + j] = s1;
        if (k2 >= 0) Gt[k2 + j] = s2;
        if (k3 >= 0) Gt[k3 + j] = s3;
      }
    }
    // The known generalized forces: passive joints, the muscles' passive force, less h.
    const tau0 = this.tau0;
    const nc = st.coordinates.length;
    for (let k = 0; k < dof; k++) tau0[k] = dyn.passive[k]! - dyn.h[k]!;
    const arms = st.momentArms;
    const kappa = g.forceResponse;
    // Each muscle's non-zero moment arms, listed once for the three passes over them below.
    const armStart = this.armStart;
    const armIndex = this.armIndex;
    const cdof = this.controlledDof;
    listNonZero(arms, nm, nc, armStart, armIndex);
    for (let i = 0; i < nm; i++) {
      const p = (1 - kappa) * tendonForces[i]! + kappa * forces.passive[i]!;
      if (p === 0) continue;
      for (let q = armStart[i]!, qe = armStart[i + 1]!; q < qe; q++) {
        const k = armIndex[q]!;
        tau0[cdof[k]!] = tau0[cdof[k]!]! + arms[i * nc + k]! * p;
      }
    }
    // b = d - beta - C M^-1 tau0.
    const b = this.b;
    dyn.solve(tau0, 0, minv, 0);
    for (let j = 0; j < m; j++) {
      let s = 0;
      for (let q = nzStart[j]!, qe = nzStart[j + 1]!; q < qe; q++) s += C[j * dof + nz[q]!]! * minv[nz[q]!]!;
      b[j] = this.desired[j]! - this.beta[j]! - s;
      this.rho[j] = this.rowWeight[j]!;
    }
    // A = H B (boxQP.ts FactoredBoxQPProblem): H's first nc columns are G's on the controlled coordinates, then
    // six a supporting foot (G J_b^T); a muscle's column of B is its moment arms times its force's gain, F_i^1.
    const H = this.H;
    for (let k = 0; k < nc; k++) {
      const d = this.controlledDof[k]! * m;
      for (let j = 0; j < m; j++) H[k * m + j] = Gt[d + j]!;
    }
    const bStart = this.bStart;
    const bIndex = this.bIndex;
    const bValue = this.bValue;
    let entries = 0;
    for (let i = 0; i < nm; i++) {
      bStart[i] = entries;
      const gain = kappa * forces.gain[i]!;
      if (gain !== 0) {
        for (let q = armStart[i]!, qe = armStart[i + 1]!; q < qe; q++) {
          const k = armIndex[q]!;
          const r = arms[i * nc + k]! * gain;
          if (r === 0) continue;
          bIndex[entries] = k;
          bValue[entries] = r;
          entries++;
        }
      }
      this.lower[i] = lower[i]!;
      this.upper[i] = upper[i]!;
      this.weights[i] = 1;
    }
    // Contacts: column (point, edge) = G J_p^T (n + mu t_e) times the force scale. A force f at a point P of
    // body b is the wrench (f, r x f) at its centre of mass (r = P - c_b), so J_P^T f = J_lin^T f + J_ang^T (r x f)
    // with b's rows: G J_b^T (m x 6), H's columns, once a supporting foot, and each edge's column of B that wrench.
    const mu = g.friction;
    let factors = nc;
    for (let f = 0; f < 2; f++) {
      if (this.supporting[f] === 0) continue;
      const body = this.feet[f]!.body;
      const list = dyn.bodyDofs[body]!;
      this.footFactor[f] = factors;
      const o = factors * m;
      H.fill(0, o, o + 6 * m);
      // Each entry's terms in the list's order, zero rows of J_b skipped; one load of G's column for the six.
      const jb = 6 * dof * body;
      for (let q = 0; q < list.length; q++) {
        const k = list[q]!;
        const gk = k * m;
        const j0 = J[jb + k]!;
        const j1 = J[jb + dof + k]!;
        const j2 = J[jb + 2 * dof + k]!;
        const j3 = J[jb + 3 * dof + k]!;
        const j4 = J[jb + 4 * dof + k]!;
        const j5 = J[jb + 5 * dof + k]!;
        if (j0 !== 0 && j1 !== 0 && j2 !== 0 && j3 !== 0 && j4 !== 0 && j5 !== 0) {
          for (let j = 0; j < m; j++) {
            const gj = Gt[gk + j]!;
            H[o + j] = H[o + j]! + j0 * gj;
            H[o + m + j] = H[o + m + j]! + j1 * gj;
            H[o + 2 * m + j] = H[o + 2 * m + j]! + j2 * gj;
            H[o + 3 * m + j] = H[o + 3 * m + j]! + j3 * gj;
            H[o + 4 * m + j] = H[o + 4 * m + j]! + j4 * gj;
            H[o + 5 * m + j] = H[o + 5 * m + j]! + j5 * gj;
          }
          continue;
        }
        for (let a = 0; a < 6; a++) {
          const jk = J[jb + a * dof + k]!;
          if (jk === 0) continue;
          const go = o + a * m;
          for (let j = 0; j < m; j++) H[go + j] = H[go + j]! + jk * Gt[gk + j]!;
        }
      }
      factors += 6;
    }
    const coms = st.coms;
    const fe = this.edgeForce;
    for (let c = 0; c < contacts; c++) {
      const f = (this.cornerFoot[c]! / CORNERS) | 0;
      const body = this.feet[f]!.body;
      const rx = this.corners[3 * c]! - coms[3 * body]!;
      const ry = this.corners[3 * c + 1]! - coms[3 * body + 1]!;
      const rz = this.corners[3 * c + 2]! - coms[3 * body + 2]!;
      const o = this.footFactor[f]!;
      for (let e = 0; e < EDGES; e++) {
        const bx = e === 0 ? mu : e === 1 ? -mu : 0;
        const bz = e === 2 ? mu : e === 3 ? -mu : 0;
        // (moment r x f, force f) in the order of J_b's rows (angular, then linear), times the force scale.
        const sc = this.forceScale;
        fe[0] = sc * (ry * bz - rz);
        fe[1] = sc * (rz * bx - rx * bz);
        fe[2] = sc * (rx - ry * bx);
        fe[3] = sc * bx;
        fe[4] = sc;
        fe[5] = sc * bz;
        const v = nm + EDGES * c + e;
        bStart[v] = entries;
        for (let a = 0; a < 6; a++) {
          bIndex[entries] = o + a;
          bValue[entries] = fe[a]!;
          entries++;
        }
        this.lower[v] = 0;
        // Each edge carries its share of the foot's limit (the edges' normal components add up to the load).
        this.upper[v] = this.loadLimit[f]! / (CORNERS * EDGES * this.forceScale);
        this.weights[v] = g.forceWeight;
      }
    }
    const n = nm + EDGES * contacts;
    bStart[n] = entries;
    // Effort and smoothness, a^2 + w_s (a - a_last)^2 = (1 + w_s) (a - c)^2 + const with c = w_s a_last / (1 + w_s):
    // the solver's form in z = a - c (b less A c = H (B c), the bounds shifted by c).
    const ws = g.smoothWeight;
    const centre = this.centre;
    const u = this.factorScratch;
    u.fill(0, 0, factors);
    for (let i = 0; i < nm; i++) {
      const c = (ws * out[i]!) / (1 + ws);
      centre[i] = c;
      this.weights[i] = 1 + ws;
      this.lower[i] = this.lower[i]! - c;
      this.upper[i] = this.upper[i]! - c;
      if (c === 0) continue;
      for (let q = bStart[i]!, qe = bStart[i + 1]!; q < qe; q++) {
        const k = bIndex[q]!;
        u[k] = u[k]! + bValue[q]! * c;
      }
    }
    for (let k = 0; k < factors; k++) {
      const uk = u[k]!;
      if (uk === 0) continue;
      for (let j = 0; j < m; j++) b[j] = b[j]! - H[k * m + j]! * uk;
    }
    // H is stored by factors with stride m, the rows used this tick (fewer while one foot is lifted).
    const problem = this.problem as { n: number; m: number; p: number };
    problem.n = n;
    problem.m = m;
    problem.p = factors;
    const x = this.x;
    const result = this.solver.solve(this.problem, x, { maxIterations });
    // The feet's rows come first (6 a supporting foot); x still holds z = a - c here: A z = H (B z).
    u.fill(0, 0, factors);
    for (let i = 0; i < n; i++) {
      const xi = x[i]!;
      for (let q = bStart[i]!, qe = bStart[i + 1]!; q < qe; q++) {
        const k = bIndex[q]!;
        u[k] = u[k]! + bValue[q]! * xi;
      }
    }
    let footResidual = 0;
    for (let j = 0; j < (6 * contacts) / CORNERS; j++) {
      let r = -b[j]!;
      for (let k = 0; k < factors; k++) r += H[k * m + j]! * u[k]!;
      footResidual = Math.max(footResidual, Math.abs(r));
    }
    this.footResidual = footResidual;
    for (let i = 0; i < nm; i++) {
      x[i] = x[i]! + centre[i]!;
      out[i] = x[i]!;
    }
    // The ground forces chosen, per corner, and the accelerations: M^-1 (tau0 + sum_i R_i F_i^1 a_i + J^T f).
    this.cornerForces.fill(0);
    const tau = this.tau;
    tau.set(tau0);
    for (let i = 0; i < nm; i++) {
      const t = kappa * forces.gain[i]! * x[i]!;
      if (t === 0) continue;
      for (let q = armStart[i]!, qe = armStart[i + 1]!; q < qe; q++) {
        const k = armIndex[q]!;
        tau[cdof[k]!] = tau[cdof[k]!]! + arms[i * nc + k]! * t;
      }
    }
    for (let c = 0; c < contacts; c++) {
      const o = 3 * this.cornerFoot[c]!;
      for (let e = 0; e < EDGES; e++) {
        const r = x[nm + EDGES * c + e]! * this.forceScale;
        this.cornerForces[o] = this.cornerForces[o]! + r * (e === 0 ? mu : e === 1 ? -mu : 0);
        this.cornerForces[o + 1] = this.cornerForces[o + 1]! + r;
        this.cornerForces[o + 2] = this.cornerForces[o + 2]! + r * (e === 2 ? mu : e === 3 ? -mu : 0);
      }
    }
    // Each supporting foot's corner forces as one wrench at its centre of mass (moment, force), through J_b^T.
    const cf = this.cornerForces;
    for (let f = 0; f < 2; f++) {
      if (this.supporting[f] === 0) continue;
      const body = this.feet[f]!.body;
      fe.fill(0);
      for (let c = 0; c < contacts; c++) {
        if (((this.cornerFoot[c]! / CORNERS) | 0) !== f) continue;
        const o = 3 * this.cornerFoot[c]!;
        const rx = this.corners[3 * c]! - coms[3 * body]!;
        const ry = this.corners[3 * c + 1]! - coms[3 * body + 1]!;
        const rz = this.corners[3 * c + 2]! - coms[3 * body + 2]!;
        fe[0] = fe[0]! + ry * cf[o + 2]! - rz * cf[o + 1]!;
        fe[1] = fe[1]! + rz * cf[o]! - rx * cf[o + 2]!;
        fe[2] = fe[2]! + rx * cf[o + 1]! - ry * cf[o]!;
        fe[3] = fe[3]! + cf[o]!;
        fe[4] = fe[4]! + cf[o + 1]!;
        fe[5] = fe[5]! + cf[o + 2]!;
      }
      const list = dyn.bodyDofs[body]!;
      for (let q = 0; q < list.length; q++) {
        const k = list[q]!;
        let s = 0;
        for (let a = 0; a < 6; a++) s += J[6 * dof * body + a * dof + k]! * fe[a]!;
        tau[k] = tau[k]! + s;
      }
    }
    dyn.solve(tau, 0, this.accelerations, 0);
    return result;
  }

  /** The point (x, y_sole, z) of foot f's body frame in ground, with its Jacobian and bias (pointJ, pointBias). */
  private footPoint(f: number, x: number, z: number): void {
    const p = this.solePoint;
    this.cornerInGround(f, x, z, 0, p);
    this.pointJ.fill(0);
    this.dynamics.pointJacobian(this.feet[f]!.body, p, 0, this.pointJ, this.pointBias, 0);
  }

  /** The sole point (x, z) of foot f in ground into out[at..at+2] (default: the corners array). */
  private cornerInGround(f: number, x: number, z: number, at: number, out = this.corners): void {
    const foot = this.feet[f]!;
    const poses = this.statics.bodyPoses;
    const R = this.statics.rotations;
    const k = POSE_STRIDE * foot.body;
    const r = 9 * foot.body;
    const y = foot.y;
    out[at] = poses[k]! + R[r]! * x + R[r + 1]! * y + R[r + 2]! * z;
    out[at + 1] = poses[k + 1]! + R[r + 3]! * x + R[r + 4]! * y + R[r + 5]! * z;
    out[at + 2] = poses[k + 2]! + R[r + 6]! * x + R[r + 7]! * y + R[r + 8]! * z;
  }
}

export { PELVIS_DOFS };

function copyRow(src: Float64Array, from: number, dst: Float64Array, to: number, n: number): void {
  for (let k = 0; k < n; k++) dst[to + k] = src[from + k]!;
}

/**
 * Per row r of the row-major rows x cols matrix a, the columns of its non-zero entries, in order:
 * index[start[r] .. start[r + 1]).
 */
function listNonZero(
  a: ArrayLike<number>,
  rows: number,
  cols: number,
  start: Int32Array,
  index: Int32Array,
): void {
  let count = 0;
  for (let r = 0; r < rows; r++) {
    start[r] = count;
    for (let k = 0; k < cols; k++) if (a[r * cols + k] !== 0) index[count++] = k;
  }
  start[rows] = count;
}
