// The bounded least-squares solver against brute force: on small problems every unknown is at its lower bound,
// at its upper bound or free (3^n faces); on each face the free unknowns' unconstrained minimiser is a linear
// solve, and the best feasible one is the global minimum (the problem is strictly convex). Larger problems
// are checked by the KKT conditions. The factored form (A = H B, B sparse) against brute force and against the
// stored form on the same A.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  type BoxQPProblem,
  BoxQPSolver,
  boxQPObjective,
  choleskySolve,
  expandFactored,
  type FactoredBoxQPProblem,
  FactoredBoxQPSolver,
} from '../../src/control/boxQP.ts';

/** Gaussian elimination with partial pivoting (test-only reference). */
function solveDense(a: number[][], y: number[]): number[] {
  const n = y.length;
  const m = a.map((row, i) => [...row, y[i]!]);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(m[r]![c]!) > Math.abs(m[p]![c]!)) p = r;
    [m[c], m[p]] = [m[p]!, m[c]!];
    for (let r = c + 1; r < n; r++) {
      const f = m[r]![c]! / m[c]![c]!;
      for (let k = c; k <= n; k++) m[r]![k]! -= f * m[c]![k]!;
    }
  }
  const x = new Array<number>(n).fill(0);
  for (let r = n - 1; r >= 0; r--) {
    let s = m[r]![n]!;
    for (let k = r + 1; k < n; k++) s -= m[r]![k]! * x[k]!;
    x[r] = s / m[r]![r]!;
  }
  return x;
}

function bruteForce(p: BoxQPProblem): { x: number[]; f: number } {
  const { n, m, A } = p;
  let best: { x: number[]; f: number } = { x: [], f: Number.POSITIVE_INFINITY };
  const faces = 3 ** n;
  for (let code = 0; code < faces; code++) {
    const state: number[] = [];
    for (let i = 0, c = code; i < n; i++, c = Math.floor(c / 3)) state.push(c % 3); // 0 lo, 1 hi, 2 free
    // An infinite bound holds no unknown: faces that would hold one there are no candidates.
    if (
      state.some(
        (s, i) => (s === 0 && !Number.isFinite(p.lower[i]!)) || (s === 1 && !Number.isFinite(p.upper[i]!)),
      )
    )
      continue;
    const x = state.map((s, i) => (s === 0 ? p.lower[i]! : s === 1 ? p.upper[i]! : 0));
    const free = state.flatMap((s, i) => (s === 2 ? [i] : []));
    if (free.length > 0) {
      // (W_F + A_F^T D A_F) x_F = A_F^T D (b - A_B x_B)
      const rhsRow = Array.from({ length: m }, (_, j) => {
        let r = p.b[j]!;
        for (let i = 0; i < n; i++) if (state[i] !== 2) r -= A[i * m + j]! * x[i]!;
        return r;
      });
      const h = free.map((i) =>
        free.map((k) => {
          let s = i === k ? p.weights[i]! : 0;
          for (let j = 0; j < m; j++) s += A[i * m + j]! * p.rho[j]! * A[k * m + j]!;
          return s;
        }),
      );
      const y = free.map((i) => {
        let s = 0;
        for (let j = 0; j < m; j++) s += A[i * m + j]! * p.rho[j]! * rhsRow[j]!;
        return s;
      });
      const xf = solveDense(h, y);
      free.forEach((i, k) => {
        x[i] = xf[k]!;
      });
      if (free.some((i) => x[i]! < p.lower[i]! - 1e-12 || x[i]! > p.upper[i]! + 1e-12)) continue;
    }
    const f = boxQPObjective(p, x);
    if (f < best.f) best = { x, f };
  }
  return best;
}

const small = fc
  .record({ n: fc.integer({ min: 1, max: 5 }), m: fc.integer({ min: 1, max: 3 }) })
  .chain(({ n, m }) => {
    const real = (lo: number, hi: number) => fc.double({ min: lo, max: hi, noNaN: true });
    return fc.record({
      n: fc.constant(n),
      m: fc.constant(m),
      A: fc.array(real(-50, 50), { minLength: m * n, maxLength: m * n }),
      b: fc.array(real(-100, 100), { minLength: m, maxLength: m }),
      lo: fc.array(real(-1, 0.5), { minLength: n, maxLength: n }),
      width: fc.array(real(0, 1.5), { minLength: n, maxLength: n }),
      weights: fc.array(real(0.1, 10), { minLength: n, maxLength: n }),
      rho: fc.array(real(1e-3, 1e3), { minLength: m, maxLength: m }),
    });
  })
  .map(
    (r): BoxQPProblem => ({
      n: r.n,
      m: r.m,
      A: Float64Array.from(r.A),
      b: Float64Array.from(r.b),
      lower: Float64Array.from(r.lo),
      upper: Float64Array.from(r.lo, (l, i) => l + r.width[i]!),
      weights: Float64Array.from(r.weights),
      rho: Float64Array.from(r.rho),
    }),
  );

describe('BoxQPSolver', () => {
  it('finds the brute-force minimum of small problems (objective and minimiser)', () => {
    const solver = new BoxQPSolver(5, 3);
    const x = new Float64Array(5);
    fc.assert(
      fc.property(small, (p) => {
        solver.reset();
        const result = solver.solve(p, x);
        expect(result.converged).toBe(true);
        const ref = bruteForce(p);
        const f = boxQPObjective(p, x);
        expect(Math.abs(f - ref.f)).toBeLessThanOrEqual(1e-9 * (1 + Math.abs(ref.f)));
        for (let i = 0; i < p.n; i++) {
          expect(x[i]!).toBeGreaterThanOrEqual(p.lower[i]!);
          expect(x[i]!).toBeLessThanOrEqual(p.upper[i]!);
          expect(Math.abs(x[i]! - ref.x[i]!)).toBeLessThan(1e-6);
        }
      }),
      { numRuns: 400, seed: 5 },
    );
  });

  it('finds the brute-force minimum with unbounded unknowns (upper bound +Infinity, as contact forces have)', () => {
    // Uniform draws (fast-check's doubles favour tiny magnitudes, whose minimisers stay near 0).
    let seed = 17;
    const random = () => {
      seed = (seed * 16807) % 2147483647;
      return seed / 2147483647;
    };
    const uniform = (lo: number, hi: number) => lo + (hi - lo) * random();
    const solver = new BoxQPSolver(5, 3);
    const x = new Float64Array(5);
    let opened = 0;
    for (let run = 0; run < 400; run++) {
      const n = 1 + Math.floor(5 * random());
      const m = 1 + Math.floor(3 * random());
      const lower = Float64Array.from({ length: n }, () => uniform(-1, 0.5));
      const p: BoxQPProblem = {
        n,
        m,
        A: Float64Array.from({ length: n * m }, () => uniform(-5, 5)),
        b: Float64Array.from({ length: m }, () => uniform(-50, 50)),
        lower,
        upper: Float64Array.from(lower, (l) =>
          random() < 0.5 ? Number.POSITIVE_INFINITY : l + uniform(0, 1.5),
        ),
        weights: Float64Array.from({ length: n }, () => uniform(0.1, 10)),
        rho: Float64Array.from({ length: m }, () => 10 ** uniform(-3, 3)),
      };
      // Warm from the previous problem: its held set may hold an unknown at a bound that is now infinite.
      const result = solver.solve(p, x);
      expect(result.converged).toBe(true);
      const ref = bruteForce(p);
      expect(Math.abs(boxQPObjective(p, x) - ref.f)).toBeLessThanOrEqual(1e-9 * (1 + Math.abs(ref.f)));
      for (let i = 0; i < n; i++) {
        expect(x[i]!).toBeGreaterThanOrEqual(p.lower[i]!);
        expect(x[i]!).toBeLessThanOrEqual(p.upper[i]!);
        expect(Math.abs(x[i]! - ref.x[i]!)).toBeLessThan(1e-6 * (1 + Math.abs(ref.x[i]!)));
        // Beyond any finite upper bound drawn here (<= 2).
        if (!Number.isFinite(p.upper[i]!) && x[i]! > 2) opened++;
      }
    }
    expect(opened).toBeGreaterThan(20);
  });

  it("gives the same answer from any warm start (the previous problem's held set)", () => {
    const solver = new BoxQPSolver(5, 3);
    const x = new Float64Array(5);
    const y = new Float64Array(5);
    fc.assert(
      fc.property(small, small, (p, q) => {
        solver.reset();
        solver.solve(p, x);
        solver.reset();
        solver.solve(q, x);
        solver.reset();
        solver.solve(p, y);
        solver.solve(q, y); // warm-started from p's held set when the sizes agree
        for (let i = 0; i < q.n; i++) expect(Math.abs(x[i]! - y[i]!)).toBeLessThan(1e-7);
      }),
      { numRuns: 200, seed: 7 },
    );
  });

  it('factored (A = H B): finds the brute-force minimum of small problems, some unknowns unbounded above', () => {
    let seed = 29;
    const random = () => {
      seed = (seed * 16807) % 2147483647;
      return seed / 2147483647;
    };
    const uniform = (lo: number, hi: number) => lo + (hi - lo) * random();
    const solver = new FactoredBoxQPSolver(5, 4, 3);
    const x = new Float64Array(5);
    let opened = 0;
    for (let run = 0; run < 400; run++) {
      const n = 1 + Math.floor(5 * random());
      const m = 1 + Math.floor(4 * random());
      const np = 1 + Math.floor(3 * random());
      const start = [0];
      const index: number[] = [];
      const value: number[] = [];
      for (let i = 0; i < n; i++) {
        // One to all of the factors, each once.
        for (let c = 0; c < np; c++) {
          if (c === 0 || random() < 0.5) {
            index.push((c + i) % np);
            value.push(uniform(-5, 5));
          }
        }
        start.push(index.length);
      }
      const lower = Float64Array.from({ length: n }, () => uniform(-1, 0.5));
      const p: FactoredBoxQPProblem = {
        n,
        m,
        p: np,
        H: Float64Array.from({ length: np * m }, () => uniform(-3, 3)),
        bStart: Int32Array.from(start),
        bIndex: Int32Array.from(index),
        bValue: Float64Array.from(value),
        b: Float64Array.from({ length: m }, () => uniform(-50, 50)),
        lower,
        upper: Float64Array.from(lower, (l) =>
          random() < 0.3 ? Number.POSITIVE_INFINITY : l + uniform(0, 1.5),
        ),
        weights: Float64Array.from({ length: n }, () => uniform(0.1, 10)),
        rho: Float64Array.from({ length: m }, () => 10 ** uniform(-3, 3)),
      };
      const result = solver.solve(p, x);
      expect(result.converged).toBe(true);
      const dense = expandFactored(p);
      const ref = bruteForce(dense);
      expect(Math.abs(boxQPObjective(dense, x) - ref.f)).toBeLessThanOrEqual(1e-9 * (1 + Math.abs(ref.f)));
      for (let i = 0; i < n; i++) {
        expect(x[i]!).toBeGreaterThanOrEqual(p.lower[i]!);
        expect(x[i]!).toBeLessThanOrEqual(p.upper[i]!);
        expect(Math.abs(x[i]! - ref.x[i]!)).toBeLessThan(1e-6 * (1 + Math.abs(ref.x[i]!)));
        if (!Number.isFinite(p.upper[i]!) && x[i]! > 2) opened++;
      }
    }
    expect(opened).toBeGreaterThan(10);
  });

  it('factored gives the optimum of the stored form on the same A, whole-body-QP-sized, cold and warm', () => {
    // 92 muscle-like unknowns on 1-4 of 15 factors, 32 contact-like ones (unbounded above) on 6 of 12; 35 rows.
    const n = 124;
    const m = 35;
    const np = 27;
    const stored = new BoxQPSolver(n, m);
    const factored = new FactoredBoxQPSolver(n, m, np);
    const x = new Float64Array(n);
    const y = new Float64Array(n);
    const start = [0];
    const index: number[] = [];
    for (let i = 0; i < n; i++) {
      if (i < 92) for (let c = 0; c < 1 + (i % 4); c++) index.push((3 * i + 5 * c) % 15);
      else for (let c = 0; c < 6; c++) index.push(15 + 6 * ((i - 92) >> 4) + c);
      start.push(index.length);
    }
    const problems = fc.record({
      H: fc.array(fc.double({ min: -3, max: 3, noNaN: true }), { minLength: np * m, maxLength: np * m }),
      B: fc.array(fc.double({ min: -20, max: 20, noNaN: true }), {
        minLength: index.length,
        maxLength: index.length,
      }),
      b: fc.array(fc.double({ min: -300, max: 300, noNaN: true }), { minLength: m, maxLength: m }),
      shift: fc.array(fc.double({ min: -1, max: 1, noNaN: true }), { minLength: m, maxLength: m }),
    });
    let worstResidual = 0;
    let worstGradient = 0;
    fc.assert(
      fc.property(problems, (r) => {
        const p: FactoredBoxQPProblem = {
          n,
          m,
          p: np,
          H: Float64Array.from(r.H),
          bStart: Int32Array.from(start),
          bIndex: Int32Array.from(index),
          bValue: Float64Array.from(r.B),
          b: Float64Array.from(r.b),
          lower: Float64Array.from({ length: n }, (_, i) => (i < 92 ? 0.01 : 0)),
          upper: Float64Array.from({ length: n }, (_, i) => (i < 92 ? 1 : Number.POSITIVE_INFINITY)),
          weights: Float64Array.from({ length: n }, (_, i) => (i < 92 ? 11 : 1e-3)),
          rho: Float64Array.from({ length: m }, (_, j) => (j < 12 ? 1e4 : 10)),
        };
        for (const warm of [false, true]) {
          if (warm) for (let j = 0; j < m; j++) p.b[j] = p.b[j]! + 10 * r.shift[j]!;
          else {
            stored.reset();
            factored.reset();
          }
          const dense = expandFactored(p);
          expect(stored.solve(dense, x, { maxIterations: 10000 }).converged).toBe(true);
          expect(factored.solve(p, y, { maxIterations: 10000 }).converged).toBe(true);
          // The same objective (the contact-like unknowns, 16 a foot on its 6 factors at a weight of 1e-3, are
          // nearly free along 10 directions, so they differ in the roundings: measured up to 1.3 apart, the
          // objectives within 3e-9, either lower), and the KKT conditions on the factored solver's multipliers.
          const fx = boxQPObjective(dense, x);
          expect(Math.abs(boxQPObjective(dense, y) - fx)).toBeLessThan(1e-8 * fx);
          const A = dense.A;
          const mult = factored.multipliers;
          for (let j = 0; j < m; j++) {
            let res = -p.b[j]!;
            let size = Math.abs(p.b[j]!);
            for (let i = 0; i < n; i++) {
              res += A[i * m + j]! * y[i]!;
              size += Math.abs(A[i * m + j]! * y[i]!);
            }
            worstResidual = Math.max(worstResidual, Math.abs(res + mult[j]! / p.rho[j]!) / size);
          }
          for (let i = 0; i < n; i++) {
            let g = p.weights[i]! * y[i]!;
            let size = Math.abs(g);
            for (let j = 0; j < m; j++) {
              g -= A[i * m + j]! * mult[j]!;
              size += Math.abs(A[i * m + j]! * mult[j]!);
            }
            const v = y[i]! > p.lower[i]! && y[i]! < p.upper[i]! ? Math.abs(g) : y[i] === p.lower[i] ? -g : g;
            worstGradient = Math.max(worstGradient, v / (1 + size));
          }
        }
      }),
      { numRuns: 20, seed: 19, endOnFailure: true },
    );
    // Measured: the rows' residual b - A x against y / rho within 6.8e-5 of its terms' size (the stored form's
    // multipliers 9.5e-5: at rho 1e4 the residual is the cancelled remainder), the gradient within 9.8e-16.
    expect(worstResidual).toBeLessThan(3e-4);
    expect(worstGradient).toBeLessThan(1e-13);
  });

  it('choleskySolve gives the doubles of the one-column-at-a-time factor (odd and even sizes)', () => {
    // The reference: L_ij = (H_ij - sum over k < j of L_ik L_jk) / L_jj, one entry at a time.
    const reference = (h: Float64Array, m: number, g: Float64Array, d: Float64Array) => {
      for (let j = 0; j < m; j++) {
        let s = h[j * m + j]!;
        for (let k = 0; k < j; k++) s -= h[j * m + k]! * h[j * m + k]!;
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
    };
    let seed = 41;
    const random = () => {
      seed = (seed * 16807) % 2147483647;
      return seed / 2147483647 - 0.5;
    };
    for (let m = 1; m <= 12; m++) {
      const x = Array.from({ length: m * (m + 3) }, random);
      const h = new Float64Array(m * m);
      for (let i = 0; i < m; i++) {
        for (let j = 0; j <= i; j++) {
          let s = i === j ? 1e-3 : 0;
          for (let k = 0; k < m + 3; k++) s += x[i * (m + 3) + k]! * x[j * (m + 3) + k]!;
          h[i * m + j] = s;
        }
      }
      const g = Float64Array.from({ length: m }, random);
      const h2 = Float64Array.from(h);
      const d = new Float64Array(m);
      const d2 = new Float64Array(m);
      choleskySolve(h, m, g, d);
      reference(h2, m, g, d2);
      expect(Array.from(h)).toEqual(Array.from(h2));
      expect(Array.from(d)).toEqual(Array.from(d2));
    }
  });

  it('meets the KKT conditions on static-optimisation-sized problems (92 x 13)', () => {
    const n = 92;
    const m = 13;
    const solver = new BoxQPSolver(n, m);
    const x = new Float64Array(n);
    const problems = fc.record({
      A: fc.array(fc.double({ min: -60, max: 60, noNaN: true }), { minLength: m * n, maxLength: m * n }),
      b: fc.array(fc.double({ min: -300, max: 300, noNaN: true }), { minLength: m, maxLength: m }),
      sparse: fc.array(fc.boolean(), { minLength: m * n, maxLength: m * n }),
    });
    fc.assert(
      fc.property(problems, (r) => {
        // Each muscle crosses only a few coordinates, as in the model.
        const A = Float64Array.from(r.A, (a, k) => (r.sparse[k] ? a : 0));
        const p: BoxQPProblem = {
          n,
          m,
          A,
          b: Float64Array.from(r.b),
          lower: new Float64Array(n).fill(0.01),
          upper: new Float64Array(n).fill(1),
          weights: new Float64Array(n).fill(1),
          rho: new Float64Array(m).fill(1e4),
        };
        const result = solver.solve(p, x);
        expect(result.converged).toBe(true);
        expect(result.iterations).toBeLessThan(300);
        // The multipliers y are the rows' rho (b - A x): check that, then the gradient of the primal objective,
        // w x - A^T y, is zero where free and points outward at a bound (computing it as A^T rho (A x - b)
        // instead would lose the tiny residual to cancellation).
        const y = solver.multipliers;
        for (let j = 0; j < m; j++) {
          let r = -p.b[j]!;
          let size = Math.abs(p.b[j]!);
          for (let i = 0; i < n; i++) {
            r += A[i * m + j]! * x[i]!;
            size += Math.abs(A[i * m + j]! * x[i]!);
          }
          expect(Math.abs(r + y[j]! / p.rho[j]!)).toBeLessThan(1e-7 * size);
        }
        for (let i = 0; i < n; i++) {
          let g = x[i]!;
          let size = Math.abs(x[i]!);
          for (let j = 0; j < m; j++) {
            g -= A[i * m + j]! * y[j]!;
            size += Math.abs(A[i * m + j]! * y[j]!);
          }
          const scale = 1e-9 * (1 + size);
          if (x[i]! > 0.01 && x[i]! < 1) expect(Math.abs(g)).toBeLessThan(scale);
          else if (x[i] === 0.01) expect(g).toBeGreaterThan(-scale);
          else expect(g).toBeLessThan(scale);
        }
      }),
      { numRuns: 30, seed: 11, endOnFailure: true },
    );
  });

  it('stopped by maxIterations: a feasible point, each stop lower, and solves resumed from it end at the optimum', () => {
    // The pose controller bounds each tick's iterations; the next tick resumes from the last held set.
    const n = 92;
    const m = 13;
    let seed = 7;
    const random = () => {
      seed = (seed * 16807) % 2147483647;
      return seed / 2147483647;
    };
    const A = Float64Array.from({ length: n * m }, () => (random() < 0.3 ? (random() - 0.5) * 120 : 0));
    const p: BoxQPProblem = {
      n,
      m,
      A,
      b: Float64Array.from({ length: m }, () => (random() - 0.5) * 400),
      lower: new Float64Array(n).fill(0.01),
      upper: new Float64Array(n).fill(1),
      weights: new Float64Array(n).fill(1),
      rho: new Float64Array(m).fill(1e4),
    };
    const reference = new Float64Array(n);
    const full = new BoxQPSolver(n, m).solve(p, reference);
    expect(full.converged).toBe(true);
    expect(full.iterations).toBeGreaterThan(20);
    const bounded = new BoxQPSolver(n, m);
    const x = new Float64Array(n);
    let previous = boxQPObjective(p, x.fill(0.01));
    let stops = 0;
    for (;;) {
      const r = bounded.solve(p, x, { maxIterations: 5 });
      for (let i = 0; i < n; i++) {
        expect(x[i]).toBeGreaterThanOrEqual(0.01);
        expect(x[i]).toBeLessThanOrEqual(1);
      }
      const f = boxQPObjective(p, x);
      expect(f).toBeLessThanOrEqual(previous * (1 + 1e-12));
      previous = f;
      if (r.converged) break;
      expect(r.iterations).toBe(5);
      stops++;
      expect(stops).toBeLessThan(100);
    }
    expect(stops).toBeGreaterThan(2);
    for (let i = 0; i < n; i++) expect(Math.abs(x[i]! - reference[i]!)).toBeLessThan(1e-9);
  });

  it('meets a reachable equality almost exactly with a large rho', () => {
    // Two unknowns, one row: x0 + 2 x1 = 1, minimum-norm solution (0.2, 0.4), residual lambda / rho.
    const solver = new BoxQPSolver(2, 1);
    const x = new Float64Array(2);
    const p: BoxQPProblem = {
      n: 2,
      m: 1,
      A: Float64Array.of(1, 2),
      b: Float64Array.of(1),
      lower: Float64Array.of(0, 0),
      upper: Float64Array.of(1, 1),
      weights: Float64Array.of(1, 1),
      rho: Float64Array.of(1e8),
    };
    expect(solver.solve(p, x).converged).toBe(true);
    expect(x[0]).toBeCloseTo(0.2, 7);
    expect(x[1]).toBeCloseTo(0.4, 7);
    // With x1 capped at 0.3, x0 takes the rest: 1 - 0.6 = 0.4.
    const capped = { ...p, upper: Float64Array.of(1, 0.3) };
    solver.reset();
    solver.solve(capped, x);
    expect(x[0]).toBeCloseTo(0.4, 7);
    expect(x[1]).toBeCloseTo(0.3, 12);
  });

  it('rejects empty bounds and non-positive weights', () => {
    const solver = new BoxQPSolver(1, 1);
    const base: BoxQPProblem = {
      n: 1,
      m: 1,
      A: Float64Array.of(1),
      b: Float64Array.of(1),
      lower: Float64Array.of(0),
      upper: Float64Array.of(1),
      weights: Float64Array.of(1),
      rho: Float64Array.of(1),
    };
    const x = new Float64Array(1);
    expect(() => solver.solve({ ...base, lower: Float64Array.of(2) }, x)).toThrow(/empty/);
    expect(() => solver.solve({ ...base, weights: Float64Array.of(0) }, x)).toThrow(/weight/);
    expect(() => solver.solve({ ...base, rho: Float64Array.of(-1) }, x)).toThrow(/rho/);
    expect(() => new BoxQPSolver(1, 1).solve({ ...base, n: 2 }, x)).toThrow(/exceeds/);
  });
});
