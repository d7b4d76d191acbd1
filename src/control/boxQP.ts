// A small bounded least-squares solver for static optimisation:
//
//   minimise  1/2 sum_i w_i x_i^2 + 1/2 sum_j rho_j ((A x)_j - b_j)^2   subject to  lo_i <= x_i <= hi_i
//
// with A m x n (m << n: 13 coordinates, 92 muscles). A bound may be infinite (a contact force's magnitude has
// no upper bound): an unknown is never held there. It is strictly convex, so it has one minimiser, found by
// the primal active-set method for bounds (Nocedal & Wright, Numerical Optimization, 2nd ed., Algorithm 16.3):
// every unknown is either held at one of its bounds or free; the free ones' minimiser with the others held
// (one m x m solve, below) is stepped to until a free unknown hits a bound, which then joins the held set;
// at a face's minimiser, the held unknown whose multiplier has the wrong sign is released; when none has, the
// point is optimal. The objective falls at every step that moves, so away from degenerate ties no face comes
// back and it ends in finitely many steps (an unknown released and blocked at once is not released again
// until the point moves, and an iteration cap guards the rest). The held set is kept between solves: the
// control loop's next problem is close to its last one, so a warm solve takes one or two iterations.
//
// The face minimiser: with F the free unknowns and r = b - A_held x_held, minimising
// 1/2 x_F^T W_F x_F + 1/2 (A_F x_F - r)^T D (A_F x_F - r), D = diag(rho), gives x_F = W_F^-1 A_F^T y with
// (D^-1 + A_F W_F^-1 A_F^T) y = r (y = D (r - A_F x_F), the equality rows' multipliers): an m x m symmetric
// positive definite system, solved by Cholesky. The penalty rho turns the equality sum r F(a) = tau
// into a least-squares fit that stays solvable when the muscles cannot reach tau; with a large rho and a
// reachable tau the residual is y / rho, i.e. negligible.
//
// Written here rather than taken from npm: the problem has this one small form, it runs every control tick
// and must not allocate arrays, and a few hundred lines with property tests against brute-force enumeration
// (tests/control/boxQP.test.ts) are easier to trust than a general-purpose QP package's dense n x n path and
// its pinned dependency tree.

export interface BoxQPProblem {
  /** Unknowns. */
  readonly n: number;
  /** Rows of A. */
  readonly m: number;
  /** A stored by columns: unknown i's coefficient in row j at A[i * m + j] (each unknown's m entries together). */
  readonly A: Float64Array;
  readonly b: Float64Array;
  readonly lower: Float64Array;
  readonly upper: Float64Array;
  /** Cost weight of each unknown (> 0). */
  readonly weights: Float64Array;
  /** Penalty of each row's residual (> 0). */
  readonly rho: Float64Array;
}

export interface BoxQPResult {
  iterations: number;
  converged: boolean;
  /** Unknowns free (strictly between their bounds or released) at the end. */
  free: number;
}

export interface BoxQPOptions {
  /** Default 20 n + 50. */
  readonly maxIterations?: number;
}

/** Relative size below which a held unknown's multiplier counts as zero (round-off of the face solve). */
const MULTIPLIER_TOLERANCE = 1e-10;

/** Held at the lower bound, free, held at the upper bound. */
const LOWER = -1;
const FREE = 0;
const UPPER = 1;

export class BoxQPSolver {
  /** The last face solve's row multipliers y = rho (b - A x) (m). */
  readonly multipliers: Float64Array;
  /** Per unknown: -1 held at its lower bound, 0 free, +1 held at its upper bound; kept as the next warm start. */
  readonly held: Int8Array;
  private readonly x: Float64Array;
  private readonly target: Float64Array;
  private readonly rhs: Float64Array;
  /** b - sum over held i of A_i x_i, kept up to date as unknowns are held and released (O(m) each). */
  private readonly heldRhs: Float64Array;
  private readonly h: Float64Array;
  private readonly hBase: Float64Array;
  /** Held unknowns not to release again until the point moves (see solve). */
  private readonly settled: Uint8Array;
  /** The free unknowns' indices (buildNormalMatrix). */
  private readonly freeList: Int32Array;
  private readonly result: BoxQPResult = { iterations: 0, converged: false, free: 0 };
  private warmN = -1;

  /**
   * `grouped`: the normal matrix built four free unknowns a pass (buildNormalMatrix; the same sum in another
   * order, so other roundings: the static optimisation keeps the one-at-a-time build its figures were taken
   * with).
   */
  constructor(
    readonly maxN: number,
    readonly maxM: number,
    readonly grouped = false,
  ) {
    this.multipliers = new Float64Array(maxM);
    this.held = new Int8Array(maxN);
    this.x = new Float64Array(maxN);
    this.target = new Float64Array(maxN);
    this.rhs = new Float64Array(maxM);
    this.heldRhs = new Float64Array(maxM);
    this.h = new Float64Array(maxM * maxM);
    this.hBase = new Float64Array(maxM * maxM);
    this.settled = new Uint8Array(maxN);
    this.freeList = new Int32Array(maxN);
  }

  /** Forgets the warm start: the next solve starts with every unknown held at its lower bound. */
  reset(): void {
    this.warmN = -1;
  }

  /**
   * Solves the problem into out (length >= n), starting from the previous solve's held set and point. The
   * returned object is this solver's, overwritten by the next solve (no garbage per control tick).
   */
  solve(p: BoxQPProblem, out: Float64Array, options: BoxQPOptions = {}): BoxQPResult {
    const { n, m } = p;
    if (n > this.maxN || m > this.maxM) {
      throw new Error(`BoxQPSolver: problem ${m}x${n} exceeds ${this.maxM}x${this.maxN}`);
    }
    for (let i = 0; i < n; i++) {
      if (!(p.lower[i]! <= p.upper[i]!)) throw new Error(`BoxQPSolver: bounds of unknown ${i} are empty`);
      if (!(p.weights[i]! > 0)) throw new Error(`BoxQPSolver: weight of unknown ${i} must be positive`);
    }
    for (let j = 0; j < m; j++) {
      if (!(p.rho[j]! > 0)) throw new Error(`BoxQPSolver: rho of row ${j} must be positive`);
    }
    const x = this.x;
    const held = this.held;
    if (this.warmN !== n) {
      held.fill(LOWER, 0, n);
      this.warmN = n;
    }
    // A feasible start consistent with the held set (the bounds may have moved since the last solve).
    for (let i = 0; i < n; i++) {
      const lo = p.lower[i]!;
      const hi = p.upper[i]!;
      if (lo === hi) held[i] = LOWER;
      // An infinite bound cannot hold an unknown: it is free there (from 0, or its last value, within bounds).
      if (
        (held[i] === LOWER && lo === Number.NEGATIVE_INFINITY) ||
        (held[i] === UPPER && hi === Number.POSITIVE_INFINITY)
      ) {
        held[i] = FREE;
        if (!Number.isFinite(x[i]!)) x[i] = 0;
      }
      x[i] = held[i] === LOWER ? lo : held[i] === UPPER ? hi : Math.min(hi, Math.max(lo, x[i]!));
    }
    const maxIterations = options.maxIterations ?? 20 * n + 50;
    let iterations = 0;
    let converged = false;
    let released = -1;
    this.settled.fill(0, 0, n);
    this.buildNormalMatrix(p);
    const hr = this.heldRhs;
    for (let j = 0; j < m; j++) hr[j] = p.b[j]!;
    for (let i = 0; i < n; i++) if (held[i] !== FREE) this.moveHeld(p, i, -x[i]!);
    while (iterations < maxIterations) {
      iterations++;
      this.faceMinimiser(p);
      // Step toward the face minimiser until a free unknown meets a bound.
      let alpha = 1;
      let block = -1;
      let side = FREE;
      for (let i = 0; i < n; i++) {
        if (held[i] !== FREE) continue;
        const t = this.target[i]!;
        if (t < p.lower[i]!) {
          const a = (x[i]! - p.lower[i]!) / (x[i]! - t);
          if (a < alpha) {
            alpha = a;
            block = i;
            side = LOWER;
          }
        } else if (t > p.upper[i]!) {
          const a = (p.upper[i]! - x[i]!) / (t - x[i]!);
          if (a < alpha) {
            alpha = a;
            block = i;
            side = UPPER;
          }
        }
      }
      // Clamped: a free unknown tied with the blocking one may round a hair past its bound.
      for (let i = 0; i < n; i++) {
        if (held[i] !== FREE) continue;
        x[i] = Math.min(p.upper[i]!, Math.max(p.lower[i]!, x[i]! + alpha * (this.target[i]! - x[i]!)));
      }
      if (block >= 0) {
        held[block] = side;
        this.rankOne(p, block, -1);
        x[block] = side === LOWER ? p.lower[block]! : p.upper[block]!;
        this.moveHeld(p, block, -x[block]!);
        // Released and blocked at once, without moving: its multiplier was zero within the face solve's
        // accuracy (an ill-conditioned face), so it stays held until something else moves (no 2-cycles).
        if (block === released && alpha === 0) this.settled[block] = 1;
        else if (alpha > 0) this.settled.fill(0, 0, n);
        continue;
      }
      // At the face's minimiser: release the held unknown whose multiplier most wants it inside. The gradient
      // there is w x - A^T y with the face solve's y (not rho (A x - b): the residual is tiny and cancels).
      const y = this.multipliers;
      let worst = 0;
      let release = -1;
      for (let i = 0; i < n; i++) {
        const h = held[i]!;
        if (h === FREE || p.lower[i] === p.upper[i] || this.settled[i] === 1) continue;
        let g = p.weights[i]! * x[i]!;
        let size = Math.abs(g);
        for (let j = 0; j < m; j++) {
          const t = p.A[i * m + j]! * y[j]!;
          g -= t;
          size += Math.abs(t);
        }
        // Held at lower: optimal while the gradient points outward (g >= 0); at upper while g <= 0.
        const violation = (h === LOWER ? -g : g) - MULTIPLIER_TOLERANCE * size;
        if (violation > worst) {
          worst = violation;
          release = i;
        }
      }
      if (release < 0) {
        converged = true;
        break;
      }
      held[release] = FREE;
      this.rankOne(p, release, 1);
      this.moveHeld(p, release, x[release]!);
      released = release;
    }
    let free = 0;
    for (let i = 0; i < n; i++) {
      out[i] = x[i]!;
      if (held[i] === FREE) free++;
    }
    if (!converged) this.faceMinimiser(p);
    const result = this.result;
    result.iterations = iterations;
    result.converged = converged;
    result.free = free;
    return result;
  }

  /**
   * hBase = diag(1/rho) + sum over free i of a_i a_i^T / w_i (lower triangle), from scratch; grouped, four free
   * unknowns a pass over it (the build is most of a warm solve's time: a warm one-iteration solve of the
   * whole-body QP's 124 x 33 took 80 us against 144 one at a time, measured by the same problem solved 3000 times).
   */
  private buildNormalMatrix(p: BoxQPProblem): void {
    const { n, m, A } = p;
    const hb = this.hBase;
    hb.fill(0, 0, m * m);
    for (let j = 0; j < m; j++) hb[j * m + j] = 1 / p.rho[j]!;
    const list = this.freeList;
    let count = 0;
    for (let i = 0; i < n; i++) if (this.held[i] === FREE) list[count++] = i;
    let t = 0;
    for (; this.grouped && t + 4 <= count; t += 4) {
      const i0 = list[t]! * m;
      const i1 = list[t + 1]! * m;
      const i2 = list[t + 2]! * m;
      const i3 = list[t + 3]! * m;
      const w0 = 1 / p.weights[list[t]!]!;
      const w1 = 1 / p.weights[list[t + 1]!]!;
      const w2 = 1 / p.weights[list[t + 2]!]!;
      const w3 = 1 / p.weights[list[t + 3]!]!;
      for (let a = 0; a < m; a++) {
        const f0 = w0 * A[i0 + a]!;
        const f1 = w1 * A[i1 + a]!;
        const f2 = w2 * A[i2 + a]!;
        const f3 = w3 * A[i3 + a]!;
        const row = a * m;
        for (let c = 0; c <= a; c++) {
          hb[row + c] = hb[row + c]! + f0 * A[i0 + c]! + f1 * A[i1 + c]! + f2 * A[i2 + c]! + f3 * A[i3 + c]!;
        }
      }
    }
    for (; t < count; t++) this.rankOne(p, list[t]!, 1);
  }

  /** heldRhs += s A_i: unknown i held at x_i joins (s = -x_i) or leaves (s = +x_i) the held sum. */
  private moveHeld(p: BoxQPProblem, i: number, s: number): void {
    const { m, A } = p;
    const hr = this.heldRhs;
    for (let j = 0; j < m; j++) hr[j] = hr[j]! + s * A[i * m + j]!;
  }

  /** hBase += sign a_i a_i^T / w_i: unknown i joins (+1) or leaves (-1) the free set. */
  private rankOne(p: BoxQPProblem, i: number, sign: number): void {
    const { m, A } = p;
    const hb = this.hBase;
    const s = sign / p.weights[i]!;
    for (let a = 0; a < m; a++) {
      const va = A[i * m + a]!;
      if (va === 0) continue;
      const f = s * va;
      for (let c = 0; c <= a; c++) hb[a * m + c] = hb[a * m + c]! + f * A[i * m + c]!;
    }
  }

  /** The free unknowns' minimiser with the held ones at their bounds, into this.target (see the header). */
  private faceMinimiser(p: BoxQPProblem): void {
    const { n, m, A } = p;
    const held = this.held;
    const r = this.rhs;
    r.set(this.heldRhs.subarray(0, m));
    this.h.set(this.hBase.subarray(0, m * m));
    const y = this.multipliers;
    choleskySolve(this.h, m, r, y);
    for (let i = 0; i < n; i++) {
      if (held[i] !== FREE) {
        this.target[i] = this.x[i]!;
        continue;
      }
      let s = 0;
      for (let j = 0; j < m; j++) s += A[i * m + j]! * y[j]!;
      this.target[i] = s / p.weights[i]!;
    }
  }
}

/**
 * Solves H d = g for a symmetric positive definite m x m H whose lower triangle is in h (row-major, stride m);
 * overwrites that lower triangle with the Cholesky factor.
 */
export function choleskySolve(h: Float64Array, m: number, g: Float64Array, d: Float64Array): void {
  for (let j = 0; j < m; j++) {
    let s = h[j * m + j]!;
    for (let k = 0; k < j; k++) s -= h[j * m + k]! * h[j * m + k]!;
    // Positive definite by construction (>= 1/rho on the diagonal); guard round-off all the same.
    const l = Math.sqrt(Math.max(s, Number.MIN_VALUE));
    h[j * m + j] = l;
    for (let i = j + 1; i < m; i++) {
      let t = h[i * m + j]!;
      for (let k = 0; k < j; k++) t -= h[i * m + k]! * h[j * m + k]!;
      h[i * m + j] = t / l;
    }
  }
  for (let i = 0; i < m; i++) {
    let s = g[i]!;
    for (let k = 0; k < i; k++) s -= h[i * m + k]! * d[k]!;
    d[i] = s / h[i * m + i]!;
  }
  for (let i = m - 1; i >= 0; i--) {
    let s = d[i]!;
    for (let k = i + 1; k < m; k++) s -= h[k * m + i]! * d[k]!;
    d[i] = s / h[i * m + i]!;
  }
}

/** The primal objective 1/2 sum w x^2 + 1/2 sum rho (A x - b)^2 (for tests and reports). */
export function boxQPObjective(p: BoxQPProblem, x: ArrayLike<number>): number {
  let f = 0;
  for (let i = 0; i < p.n; i++) f += 0.5 * p.weights[i]! * x[i]! * x[i]!;
  for (let j = 0; j < p.m; j++) {
    let r = -p.b[j]!;
    for (let i = 0; i < p.n; i++) r += p.A[i * p.m + j]! * x[i]!;
    f += 0.5 * p.rho[j]! * r * r;
  }
  return f;
}
