// Static optimisation: the activations a (one per muscle) that produce generalized forces tau on the controlled
// coordinates with the least sum of squared activations,
//
//   minimise sum_i a_i^2  subject to  sum_i r_ij F_i(a_i) = tau_j,  lower_i <= a_i <= upper_i,
//
// with moment arms r_ij (m per rad) and the linear force model F_i(a) = passive_i + a gain_i (muscleForce.ts).
// The equality becomes a stiff penalty rho (boxQP.ts): exact to ~y / rho when reachable, the least-squares best
// when not. No array is allocated per solve; each solve starts from the previous one's active set.
import { type BoxQPOptions, type BoxQPProblem, type BoxQPResult, BoxQPSolver } from './boxQP.ts';
import type { LinearForces } from './muscleForce.ts';

/**
 * Penalty on the generalized-force residual, per (N m)^2 (an activation squared costs 1): a reachable torque
 * is met to within 3e-8 N m at the OpenSim fixture's poses (tests/opensim/staticOptimization.test.ts), and an
 * unreachable one costs far more than any activation pattern, so the fit comes first.
 */
export const DEFAULT_RHO = 1e6;

export interface StaticOptimizationResult extends BoxQPResult {
  /** Largest |sum_i r_ij F_i(a_i) - tau_j| over the coordinates, N m. */
  maxResidual: number;
  /** sum_i a_i^2. */
  sumSquares: number;
}

export class StaticOptimizer {
  /** Muscle i's moment arm about coordinate j at momentArms[i * m + j] (fill before solve). */
  readonly momentArms: Float64Array;
  /** Desired generalized force per coordinate (fill before solve), N m. */
  readonly torques: Float64Array;
  /** Bounds per muscle (default [0, 1]). */
  readonly lower: Float64Array;
  readonly upper: Float64Array;
  /** Residual penalty per coordinate (default DEFAULT_RHO). */
  readonly rho: Float64Array;
  /** The generalized forces the solution produces, N m. */
  readonly achieved: Float64Array;
  private readonly problem: BoxQPProblem;
  private readonly solver: BoxQPSolver;
  private readonly result: StaticOptimizationResult = {
    iterations: 0,
    converged: false,
    free: 0,
    maxResidual: 0,
    sumSquares: 0,
  };

  constructor(
    readonly muscles: number,
    readonly coordinates: number,
  ) {
    const n = muscles;
    const m = coordinates;
    this.momentArms = new Float64Array(n * m);
    this.torques = new Float64Array(m);
    this.lower = new Float64Array(n);
    this.upper = new Float64Array(n).fill(1);
    this.rho = new Float64Array(m).fill(DEFAULT_RHO);
    this.achieved = new Float64Array(m);
    this.problem = {
      n,
      m,
      A: new Float64Array(n * m),
      b: new Float64Array(m),
      lower: this.lower,
      upper: this.upper,
      weights: new Float64Array(n).fill(1),
      rho: this.rho,
    };
    this.solver = new BoxQPSolver(n, m);
  }

  /** Forgets the warm start. */
  reset(): void {
    this.solver.reset();
  }

  /**
   * Activations into `activations` (length >= muscles) for the forces' current state. With a
   * `maxIterations` bound the solver may stop short (converged false): the activations are then its last
   * iterate, within the bounds and better than the warm start, and the next solve goes on from there.
   * The returned object is this optimizer's, overwritten by the next solve (no garbage per control tick).
   */
  solve(
    forces: LinearForces,
    activations: Float64Array,
    options: BoxQPOptions = {},
  ): StaticOptimizationResult {
    const n = this.muscles;
    const m = this.coordinates;
    const r = this.momentArms;
    const A = this.problem.A as Float64Array;
    const b = this.problem.b as Float64Array;
    for (let j = 0; j < m; j++) b[j] = this.torques[j]!;
    for (let i = 0; i < n; i++) {
      const g = forces.gain[i]!;
      const p = forces.passive[i]!;
      const col = i * m;
      for (let j = 0; j < m; j++) {
        const arm = r[col + j]!;
        A[col + j] = arm * g;
        b[j] = b[j]! - arm * p;
      }
    }
    const solved = this.solver.solve(this.problem, activations, options);
    let maxResidual = 0;
    let sumSquares = 0;
    for (let i = 0; i < n; i++) sumSquares += activations[i]! * activations[i]!;
    for (let j = 0; j < m; j++) {
      let t = 0;
      for (let i = 0; i < n; i++) {
        t += r[i * m + j]! * (forces.passive[i]! + activations[i]! * forces.gain[i]!);
      }
      this.achieved[j] = t;
      maxResidual = Math.max(maxResidual, Math.abs(t - this.torques[j]!));
    }
    const result = this.result;
    result.iterations = solved.iterations;
    result.converged = solved.converged;
    result.free = solved.free;
    result.maxResidual = maxResidual;
    result.sumSquares = sumSquares;
    return result;
  }
}
