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

/** What every form of the problem has: its sizes, b, the bounds, the weights and the penalties. */
export interface BoxQPBase {
  /** Unknowns. */
  readonly n: number;
  /** Rows of A. */
  readonly m: number;
  readonly b: Float64Array;
  readonly lower: Float64Array;
  readonly upper: Float64Array;
  /** Cost weight of each unknown (> 0). */
  readonly weights: Float64Array;
  /** Penalty of each row's residual (> 0). */
  readonly rho: Float64Array;
}

export interface BoxQPProblem extends BoxQPBase {
  /** A stored by columns: unknown i's coefficient in row j at A[i * m + j] (each unknown's m entries together). */
  readonly A: Float64Array;
}

/**
 * A = H B with H dense, m x p (p < m: few factors), and B sparse, p x n, a few entries an unknown: the
 * whole-body QP's columns are G = C M^-1 on the 13-15 controlled coordinates (a muscle's column its moment arms
 * times its force's gain) and on each supporting foot's six wrench components (a pyramid edge's column its
 * wrench at the foot's centre of mass).
 */
export interface FactoredBoxQPProblem extends BoxQPBase {
  /** Columns of H. */
  readonly p: number;
  /** H stored by columns: factor c's coefficient in row j at H[c * m + j]. */
  readonly H: Float64Array;
  /** Unknown i's entries of B: factors bIndex[q] and values bValue[q] for q from bStart[i] to bStart[i + 1]. */
  readonly bStart: Int32Array;
  readonly bIndex: Int32Array;
  readonly bValue: Float64Array;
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

/**
 * The active-set method (see the header), with the problem's columns reached only through the methods below:
 * BoxQPSolver for A stored whole, FactoredBoxQPSolver for A = H B.
 */
abstract class ActiveSetBoxQP<P extends BoxQPBase> {
  /** The last face solve's row multipliers y = rho (b - A x) (m). */
  readonly multipliers: Float64Array;
  /** Per unknown: -1 held at its lower bound, 0 free, +1 held at its upper bound; kept as the next warm start. */
  readonly held: Int8Array;
  protected readonly x: Float64Array;
  protected readonly target: Float64Array;
  protected readonly rhs: Float64Array;
  protected readonly h: Float64Array;
  protected readonly hBase: Float64Array;
  /** Held unknowns not to release again until the point moves (see solve). */
  private readonly settled: Uint8Array;
  private readonly result: BoxQPResult = { iterations: 0, converged: false, free: 0 };
  private warmN = -1;
  /** The sum of |terms| of the last gradient (its rounding's scale). */
  protected gradientSize = 0;

  constructor(
    readonly maxN: number,
    readonly maxM: number,
  ) {
    this.multipliers = new Float64Array(maxM);
    this.held = new Int8Array(maxN);
    this.x = new Float64Array(maxN);
    this.target = new Float64Array(maxN);
    this.rhs = new Float64Array(maxM);
    this.h = new Float64Array(maxM * maxM);
    this.hBase = new Float64Array(maxM * maxM);
    this.settled = new Uint8Array(maxN);
  }

  /** Forgets the warm start: the next solve starts with every unknown held at its lower bound. */
  reset(): void {
    this.warmN = -1;
  }

  /** hBase = diag(1/rho) + sum over free i of a_i a_i^T / w_i (lower triangle), from scratch. */
  protected abstract buildNormalMatrix(p: P): void;
  /** The held sum b - sum over held i of A_i x_i starts at b. */
  protected abstract startHeld(p: P): void;
  /** The held sum gains s A_i: unknown i held at x_i joins (s = -x_i) or leaves (s = +x_i) it. */
  protected abstract moveHeld(p: P, i: number, s: number): void;
  /** hBase += sign a_i a_i^T / w_i: unknown i joins (+1) or leaves (-1) the free set. */
  protected abstract rankOne(p: P, i: number, sign: number): void;
  /** The free unknowns' minimiser with the held ones at their bounds, into this.target (see the header). */
  protected abstract faceMinimiser(p: P): void;
  /** w_i x_i - A_i^T y with the last face solve's y; its terms' size into gradientSize. */
  protected abstract gradient(p: P, i: number): number;

  /**
   * Solves the problem into out (length >= n), starting from the previous solve's held set and point. The
   * returned object is this solver's, overwritten by the next solve (no garbage per control tick).
   */
  solve(p: P, out: Float64Array, options: BoxQPOptions = {}): BoxQPResult {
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
    this.startHeld(p);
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
      let worst = 0;
      let release = -1;
      for (let i = 0; i < n; i++) {
        const h = held[i]!;
        if (h === FREE || p.lower[i] === p.upper[i] || this.settled[i] === 1) continue;
        const g = this.gradient(p, i);
        // Held at lower: optimal while the gradient points outward (g >= 0); at upper while g <= 0.
        const violation = (h === LOWER ? -g : g) - MULTIPLIER_TOLERANCE * this.gradientSize;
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
}

/** The problem's A stored whole (the static optimisation's, 92 x 13). */
export class BoxQPSolver extends ActiveSetBoxQP<BoxQPProblem> {
  /** b - sum over held i of A_i x_i, kept up to date as unknowns are held and released (O(m) each). */
  private readonly heldRhs: Float64Array;

  constructor(maxN: number, maxM: number) {
    super(maxN, maxM);
    this.heldRhs = new Float64Array(maxM);
  }

  /** hBase = diag(1/rho) + sum over free i of a_i a_i^T / w_i (lower triangle), from scratch, one unknown at a time. */
  protected buildNormalMatrix(p: BoxQPProblem): void {
    const { n, m } = p;
    const hb = this.hBase;
    hb.fill(0, 0, m * m);
    for (let j = 0; j < m; j++) hb[j * m + j] = 1 / p.rho[j]!;
    for (let i = 0; i < n; i++) if (this.held[i] === FREE) this.rankOne(p, i, 1);
  }

  protected startHeld(p: BoxQPProblem): void {
    for (let j = 0; j < p.m; j++) this.heldRhs[j] = p.b[j]!;
  }

  /** heldRhs += s A_i: unknown i held at x_i joins (s = -x_i) or leaves (s = +x_i) the held sum. */
  protected moveHeld(p: BoxQPProblem, i: number, s: number): void {
    const { m, A } = p;
    const hr = this.heldRhs;
    for (let j = 0; j < m; j++) hr[j] = hr[j]! + s * A[i * m + j]!;
  }

  /** hBase += sign a_i a_i^T / w_i: unknown i joins (+1) or leaves (-1) the free set. */
  protected rankOne(p: BoxQPProblem, i: number, sign: number): void {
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

  protected gradient(p: BoxQPProblem, i: number): number {
    const { m, A } = p;
    const y = this.multipliers;
    let g = p.weights[i]! * this.x[i]!;
    let size = Math.abs(g);
    for (let j = 0; j < m; j++) {
      const t = A[i * m + j]! * y[j]!;
      g -= t;
      size += Math.abs(t);
    }
    this.gradientSize = size;
    return g;
  }

  protected faceMinimiser(p: BoxQPProblem): void {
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
 * A = H B (FactoredBoxQPProblem): no column of A is stored. The normal matrix is diag(1/rho) + H S H^T with S
 * = sum over free i of b_i b_i^T / w_i (p x p, from B's few entries), H S built on S's non-zero entries and
 * its product with H^T four factors a pass: for the whole-body QP's 35 rows, 27 factors and about 60 free
 * unknowns, some 28 000 multiply-adds against 38 000 a column at a time, and the 124 columns (m each) never
 * formed. A_i^T y = b_i^T (H^T y), H^T y once a face; the held sum is kept as B x_held (p) and taken through H
 * once a face. The same optimum as BoxQPSolver on A = H B, in other roundings (tests/control/boxQP.test.ts).
 */
export class FactoredBoxQPSolver extends ActiveSetBoxQP<FactoredBoxQPProblem> {
  /** sum over held i of b_i x_i (p): the held sum is b - H heldFactors. */
  private readonly heldFactors: Float64Array;
  /** S (p x p, full), H^T y (p), a column a_i = H b_i (m). */
  private readonly S: Float64Array;
  private readonly Hy: Float64Array;
  private readonly column: Float64Array;
  /** The factors whose column of H S is non-zero (buildNormalMatrix). */
  private readonly factorList: Int32Array;
  /** H S and H by rows, the listed factors' entries of each row together (m x count). */
  private readonly rowsHS: Float64Array;
  private readonly rowsH: Float64Array;

  constructor(
    maxN: number,
    maxM: number,
    readonly maxP: number,
  ) {
    super(maxN, maxM);
    this.heldFactors = new Float64Array(maxP);
    this.S = new Float64Array(maxP * maxP);
    this.Hy = new Float64Array(maxP);
    this.column = new Float64Array(maxM);
    this.factorList = new Int32Array(maxP);
    this.rowsHS = new Float64Array(maxM * maxP);
    this.rowsH = new Float64Array(maxM * maxP);
  }

  override solve(p: FactoredBoxQPProblem, out: Float64Array, options: BoxQPOptions = {}): BoxQPResult {
    if (p.p > this.maxP) throw new Error(`BoxQPSolver: ${p.p} factors exceed ${this.maxP}`);
    return super.solve(p, out, options);
  }

  protected buildNormalMatrix(p: FactoredBoxQPProblem): void {
    const { n, m, H, bStart, bIndex, bValue } = p;
    const np = p.p;
    const S = this.S;
    S.fill(0, 0, np * np);
    for (let i = 0; i < n; i++) {
      if (this.held[i] !== FREE) continue;
      const w = 1 / p.weights[i]!;
      const q0 = bStart[i]!;
      const q1 = bStart[i + 1]!;
      const o = bIndex[q0]!;
      if (
        q1 - q0 === 6 &&
        bIndex[q0 + 1] === o + 1 &&
        bIndex[q0 + 2] === o + 2 &&
        bIndex[q0 + 3] === o + 3 &&
        bIndex[q0 + 4] === o + 4 &&
        bIndex[q0 + 5] === o + 5
      ) {
        // Six consecutive factors (a contact edge's wrench): the 6 x 6 block written out.
        const b0 = bValue[q0]!;
        const b1 = bValue[q0 + 1]!;
        const b2 = bValue[q0 + 2]!;
        const b3 = bValue[q0 + 3]!;
        const b4 = bValue[q0 + 4]!;
        const b5 = bValue[q0 + 5]!;
        for (let r = 0; r < 6; r++) {
          const f = w * bValue[q0 + r]!;
          const at = (o + r) * np + o;
          S[at] = S[at]! + f * b0;
          S[at + 1] = S[at + 1]! + f * b1;
          S[at + 2] = S[at + 2]! + f * b2;
          S[at + 3] = S[at + 3]! + f * b3;
          S[at + 4] = S[at + 4]! + f * b4;
          S[at + 5] = S[at + 5]! + f * b5;
        }
        continue;
      }
      for (let q = q0; q < q1; q++) {
        const f = w * bValue[q]!;
        const row = bIndex[q]! * np;
        for (let r = q0; r < q1; r++) S[row + bIndex[r]!] = S[row + bIndex[r]!]! + f * bValue[r]!;
      }
    }
    // The factors whose column of S (so of H S) has a non-zero entry, in order.
    const list = this.factorList;
    let count = 0;
    for (let c = 0; c < np; c++) {
      for (let d = 0; d < np; d++) {
        if (S[d * np + c] !== 0) {
          list[count++] = c;
          break;
        }
      }
    }
    // hBase = diag(1/rho) + (H S) H^T, lower triangle: each entry its terms added factor by factor in list order,
    // over rows of H S and H laid out by factor (row a's entry t at a count + t; H S's listed columns summed over
    // S's non-zero entries straight into that layout), several entries at a time sharing their loads: the same
    // doubles as one entry at a time.
    const RS = this.rowsHS;
    const RH = this.rowsH;
    const col = this.column;
    for (let t = 0; t < count; t++) {
      const c = list[t]!;
      let any = false;
      for (let d = 0; d < np; d++) {
        const s = S[d * np + c]!;
        if (s === 0) continue;
        const hd = d * m;
        if (!any) {
          for (let a = 0; a < m; a++) col[a] = s * H[hd + a]!;
          any = true;
        } else for (let a = 0; a < m; a++) col[a] = col[a]! + s * H[hd + a]!;
      }
      const hc = c * m;
      for (let a = 0; a < m; a++) {
        RS[a * count + t] = col[a]!;
        RH[a * count + t] = H[hc + a]!;
      }
    }
    // Four rows by two columns at a time below the diagonal blocks (six loads for eight products), then each
    // 4 x 4 diagonal block's lower triangle, and the rows past the last block one entry at a time.
    const hb = this.hBase;
    let a = 0;
    for (; a + 4 <= m; a += 4) {
      const a0 = a * count;
      const a1 = a0 + count;
      const a2 = a1 + count;
      const a3 = a2 + count;
      for (let c = 0; c < a; c += 2) {
        const c0 = c * count;
        const c1 = c0 + count;
        let s00 = 0;
        let s01 = 0;
        let s10 = 0;
        let s11 = 0;
        let s20 = 0;
        let s21 = 0;
        let s30 = 0;
        let s31 = 0;
        for (let t = 0; t < count; t++) {
          const y0 = RH[c0 + t]!;
          const y1 = RH[c1 + t]!;
          const x0 = RS[a0 + t]!;
          const x1 = RS[a1 + t]!;
          const x2 = RS[a2 + t]!;
          const x3 = RS[a3 + t]!;
          s00 += x0 * y0;
          s01 += x0 * y1;
          s10 += x1 * y0;
          s11 += x1 * y1;
          s20 += x2 * y0;
          s21 += x2 * y1;
          s30 += x3 * y0;
          s31 += x3 * y1;
        }
        hb[a * m + c] = s00;
        hb[a * m + c + 1] = s01;
        hb[(a + 1) * m + c] = s10;
        hb[(a + 1) * m + c + 1] = s11;
        hb[(a + 2) * m + c] = s20;
        hb[(a + 2) * m + c + 1] = s21;
        hb[(a + 3) * m + c] = s30;
        hb[(a + 3) * m + c + 1] = s31;
      }
      // The diagonal block: (a + i, a + j) for j <= i, the diagonal starting at 1/rho.
      let d00 = 1 / p.rho[a]!;
      let d10 = 0;
      let d11 = 1 / p.rho[a + 1]!;
      let d20 = 0;
      let d21 = 0;
      let d22 = 1 / p.rho[a + 2]!;
      let d30 = 0;
      let d31 = 0;
      let d32 = 0;
      let d33 = 1 / p.rho[a + 3]!;
      for (let t = 0; t < count; t++) {
        const x0 = RS[a0 + t]!;
        const x1 = RS[a1 + t]!;
        const x2 = RS[a2 + t]!;
        const x3 = RS[a3 + t]!;
        const y0 = RH[a0 + t]!;
        const y1 = RH[a1 + t]!;
        d00 += x0 * y0;
        d10 += x1 * y0;
        d11 += x1 * y1;
        d20 += x2 * y0;
        d21 += x2 * y1;
        d30 += x3 * y0;
        d31 += x3 * y1;
        const y2 = RH[a2 + t]!;
        const y3 = RH[a3 + t]!;
        d22 += x2 * y2;
        d32 += x3 * y2;
        d33 += x3 * y3;
      }
      hb[a * m + a] = d00;
      hb[(a + 1) * m + a] = d10;
      hb[(a + 1) * m + a + 1] = d11;
      hb[(a + 2) * m + a] = d20;
      hb[(a + 2) * m + a + 1] = d21;
      hb[(a + 2) * m + a + 2] = d22;
      hb[(a + 3) * m + a] = d30;
      hb[(a + 3) * m + a + 1] = d31;
      hb[(a + 3) * m + a + 2] = d32;
      hb[(a + 3) * m + a + 3] = d33;
    }
    for (; a < m; a++) {
      const a0 = a * count;
      let c = 0;
      for (; c + 1 < a; c += 2) {
        const c0 = c * count;
        const c1 = c0 + count;
        let s0 = 0;
        let s1 = 0;
        for (let t = 0; t < count; t++) {
          const x = RS[a0 + t]!;
          s0 += x * RH[c0 + t]!;
          s1 += x * RH[c1 + t]!;
        }
        hb[a * m + c] = s0;
        hb[a * m + c + 1] = s1;
      }
      for (; c <= a; c++) {
        const c0 = c * count;
        let s = c === a ? 1 / p.rho[a]! : 0;
        for (let t = 0; t < count; t++) s += RS[a0 + t]! * RH[c0 + t]!;
        hb[a * m + c] = s;
      }
    }
  }

  protected startHeld(p: FactoredBoxQPProblem): void {
    this.heldFactors.fill(0, 0, p.p);
  }

  protected moveHeld(p: FactoredBoxQPProblem, i: number, s: number): void {
    const u = this.heldFactors;
    for (let q = p.bStart[i]!, qe = p.bStart[i + 1]!; q < qe; q++) {
      u[p.bIndex[q]!] = u[p.bIndex[q]!]! - s * p.bValue[q]!;
    }
  }

  protected rankOne(p: FactoredBoxQPProblem, i: number, sign: number): void {
    const { m, H } = p;
    const a = this.column;
    a.fill(0, 0, m);
    for (let q = p.bStart[i]!, qe = p.bStart[i + 1]!; q < qe; q++) {
      const v = p.bValue[q]!;
      const o = p.bIndex[q]! * m;
      for (let j = 0; j < m; j++) a[j] = a[j]! + v * H[o + j]!;
    }
    const hb = this.hBase;
    const s = sign / p.weights[i]!;
    for (let r = 0; r < m; r++) {
      const va = a[r]!;
      if (va === 0) continue;
      const f = s * va;
      for (let c = 0; c <= r; c++) hb[r * m + c] = hb[r * m + c]! + f * a[c]!;
    }
  }

  protected gradient(p: FactoredBoxQPProblem, i: number): number {
    const Hy = this.Hy;
    let g = p.weights[i]! * this.x[i]!;
    let size = Math.abs(g);
    for (let q = p.bStart[i]!, qe = p.bStart[i + 1]!; q < qe; q++) {
      const t = p.bValue[q]! * Hy[p.bIndex[q]!]!;
      g -= t;
      size += Math.abs(t);
    }
    this.gradientSize = size;
    return g;
  }

  protected faceMinimiser(p: FactoredBoxQPProblem): void {
    const { n, m, H } = p;
    const np = p.p;
    const held = this.held;
    const r = this.rhs;
    const u = this.heldFactors;
    for (let j = 0; j < m; j++) r[j] = p.b[j]!;
    for (let c = 0; c < np; c++) {
      const uc = u[c]!;
      if (uc === 0) continue;
      for (let j = 0; j < m; j++) r[j] = r[j]! - uc * H[c * m + j]!;
    }
    // Whole: the same length, no view allocated a face (the entries past m x m are never read).
    this.h.set(this.hBase);
    const y = this.multipliers;
    choleskySolve(this.h, m, r, y);
    // H^T y, four factors at a time (each sum in the same order).
    const Hy = this.Hy;
    let c = 0;
    for (; c + 4 <= np; c += 4) {
      const h0 = c * m;
      const h1 = h0 + m;
      const h2 = h1 + m;
      const h3 = h2 + m;
      let s0 = 0;
      let s1 = 0;
      let s2 = 0;
      let s3 = 0;
      for (let j = 0; j < m; j++) {
        const yj = y[j]!;
        s0 += H[h0 + j]! * yj;
        s1 += H[h1 + j]! * yj;
        s2 += H[h2 + j]! * yj;
        s3 += H[h3 + j]! * yj;
      }
      Hy[c] = s0;
      Hy[c + 1] = s1;
      Hy[c + 2] = s2;
      Hy[c + 3] = s3;
    }
    for (; c < np; c++) {
      let s = 0;
      for (let j = 0; j < m; j++) s += H[c * m + j]! * y[j]!;
      Hy[c] = s;
    }
    for (let i = 0; i < n; i++) {
      if (held[i] !== FREE) {
        this.target[i] = this.x[i]!;
        continue;
      }
      let s = 0;
      for (let q = p.bStart[i]!, qe = p.bStart[i + 1]!; q < qe; q++) s += p.bValue[q]! * Hy[p.bIndex[q]!]!;
      this.target[i] = s / p.weights[i]!;
    }
  }
}

/** A = H B of a factored problem, stored by columns as BoxQPProblem's (for tests and reports). */
export function expandFactored(p: FactoredBoxQPProblem): BoxQPProblem {
  const { n, m, H } = p;
  const A = new Float64Array(n * m);
  for (let i = 0; i < n; i++) {
    for (let q = p.bStart[i]!, qe = p.bStart[i + 1]!; q < qe; q++) {
      const v = p.bValue[q]!;
      const o = p.bIndex[q]! * m;
      for (let j = 0; j < m; j++) A[i * m + j] = A[i * m + j]! + v * H[o + j]!;
    }
  }
  return {
    n,
    m,
    A,
    b: p.b.slice(0, m),
    lower: p.lower.slice(0, n),
    upper: p.upper.slice(0, n),
    weights: p.weights.slice(0, n),
    rho: p.rho.slice(0, m),
  };
}

/**
 * Solves H d = g for a symmetric positive definite m x m H whose lower triangle is in h (row-major, stride m);
 * overwrites that lower triangle with the Cholesky factor.
 */
export function choleskySolve(h: Float64Array, m: number, g: Float64Array, d: Float64Array): void {
  choleskyFactor(h, m);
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

/**
 * The Cholesky factor L (H = L L^T) of the lower triangle in h, in place, column by column: L_ij = (H_ij - sum
 * over k < j of L_ik L_jk) / L_jj, each sum taken in increasing k. Two columns and two rows at a time (four
 * sums share their loads), each entry's terms in the same order as one at a time: the same doubles.
 */
function choleskyFactor(h: Float64Array, m: number): void {
  let j = 0;
  for (; j + 1 < m; j += 2) {
    const rj = j * m;
    const rk = rj + m;
    let s = h[rj + j]!;
    for (let k = 0; k < j; k++) s -= h[rj + k]! * h[rj + k]!;
    // Positive definite by construction (>= 1/rho on the diagonal); guard round-off all the same.
    const l0 = Math.sqrt(Math.max(s, Number.MIN_VALUE));
    h[rj + j] = l0;
    let t = h[rk + j]!;
    for (let k = 0; k < j; k++) t -= h[rk + k]! * h[rj + k]!;
    const below = t / l0;
    h[rk + j] = below;
    let s1 = h[rk + j + 1]!;
    for (let k = 0; k <= j; k++) s1 -= h[rk + k]! * h[rk + k]!;
    const l1 = Math.sqrt(Math.max(s1, Number.MIN_VALUE));
    h[rk + j + 1] = l1;
    let i = j + 2;
    // Four rows at a time (six loads for eight products), then two.
    for (; i + 3 < m; i += 4) {
      const r0 = i * m;
      const r1 = r0 + m;
      const r2 = r1 + m;
      const r3 = r2 + m;
      let t00 = h[r0 + j]!;
      let t01 = h[r0 + j + 1]!;
      let t10 = h[r1 + j]!;
      let t11 = h[r1 + j + 1]!;
      let t20 = h[r2 + j]!;
      let t21 = h[r2 + j + 1]!;
      let t30 = h[r3 + j]!;
      let t31 = h[r3 + j + 1]!;
      for (let k = 0; k < j; k++) {
        const b0 = h[rj + k]!;
        const b1 = h[rk + k]!;
        const a0 = h[r0 + k]!;
        const a1 = h[r1 + k]!;
        const a2 = h[r2 + k]!;
        const a3 = h[r3 + k]!;
        t00 -= a0 * b0;
        t01 -= a0 * b1;
        t10 -= a1 * b0;
        t11 -= a1 * b1;
        t20 -= a2 * b0;
        t21 -= a2 * b1;
        t30 -= a3 * b0;
        t31 -= a3 * b1;
      }
      const x0 = t00 / l0;
      h[r0 + j] = x0;
      t01 -= x0 * below;
      h[r0 + j + 1] = t01 / l1;
      const x1 = t10 / l0;
      h[r1 + j] = x1;
      t11 -= x1 * below;
      h[r1 + j + 1] = t11 / l1;
      const x2 = t20 / l0;
      h[r2 + j] = x2;
      t21 -= x2 * below;
      h[r2 + j + 1] = t21 / l1;
      const x3 = t30 / l0;
      h[r3 + j] = x3;
      t31 -= x3 * below;
      h[r3 + j + 1] = t31 / l1;
    }
    for (; i + 1 < m; i += 2) {
      const ri = i * m;
      const rn = ri + m;
      let t00 = h[ri + j]!;
      let t01 = h[ri + j + 1]!;
      let t10 = h[rn + j]!;
      let t11 = h[rn + j + 1]!;
      for (let k = 0; k < j; k++) {
        const a0 = h[ri + k]!;
        const a1 = h[rn + k]!;
        const b0 = h[rj + k]!;
        const b1 = h[rk + k]!;
        t00 -= a0 * b0;
        t01 -= a0 * b1;
        t10 -= a1 * b0;
        t11 -= a1 * b1;
      }
      const x0 = t00 / l0;
      h[ri + j] = x0;
      t01 -= x0 * below;
      h[ri + j + 1] = t01 / l1;
      const x1 = t10 / l0;
      h[rn + j] = x1;
      t11 -= x1 * below;
      h[rn + j + 1] = t11 / l1;
    }
    if (i < m) {
      const ri = i * m;
      let t0 = h[ri + j]!;
      let t1 = h[ri + j + 1]!;
      for (let k = 0; k < j; k++) {
        const a0 = h[ri + k]!;
        t0 -= a0 * h[rj + k]!;
        t1 -= a0 * h[rk + k]!;
      }
      const x0 = t0 / l0;
      h[ri + j] = x0;
      t1 -= x0 * below;
      h[ri + j + 1] = t1 / l1;
    }
  }
  if (j < m) {
    // The last column alone (m odd): its diagonal only.
    const rj = j * m;
    let s = h[rj + j]!;
    for (let k = 0; k < j; k++) s -= h[rj + k]! * h[rj + k]!;
    h[rj + j] = Math.sqrt(Math.max(s, Number.MIN_VALUE));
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
