// A fine reference solution of the muscle's ODEs (fiber length and activation) for judging stepMuscle:
// Dormand-Prince 5(4) with error control (absolute 1e-10 L_opt on the fiber, 1e-10 on activation), which
// shrinks its steps to microseconds where the fiber equation is stiff instead of going unstable as a fixed-step
// RK4 does there (measured: RK4 at 2 us diverges on add_brev_r at a = 0.01, |dv/dL| reaches ~1e6 /s).
import { activationDerivative, clampActivation } from '../../../../src/model/muscle/activation.ts';
import type { MuscleParams } from '../../../../src/model/muscle/params.ts';
import type { MuscleRules } from '../../../../src/model/muscle/rules.ts';
import { evaluateFiber, FiberEval, minimumFiberLength } from '../../../../src/model/muscle/thelen.ts';

export interface ReferenceCase {
  p: MuscleParams;
  rules: MuscleRules;
  /** Excitation at time t. */
  excitation: (t: number) => number;
  /** MTU length at time t, m. */
  mtuLength: (t: number) => number;
  /** false: activation = clamp(excitation), as the seed. */
  activationDynamics: boolean;
  activation0: number;
  fiberLength0: number;
}

export interface ReferenceResult {
  fiberLength: Float64Array;
  activation: Float64Array;
  /** Accepted steps taken, for reporting. */
  steps: number;
}

const ev = new FiberEval();

// Dormand-Prince 5(4) tableau.
const C = [0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1, 1];
const A = [
  [],
  [1 / 5],
  [3 / 40, 9 / 40],
  [44 / 45, -56 / 15, 32 / 9],
  [19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729],
  [9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656],
  [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84],
];
const B5 = [35 / 384, 0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84, 0];
const B4 = [5179 / 57600, 0, 7571 / 16695, 393 / 640, -92097 / 339200, 187 / 2100, 1 / 40];

/** States at times[i] (increasing, > 0) from t = 0. */
export function referenceSolution(c: ReferenceCase, times: readonly number[]): ReferenceResult {
  const { p, rules } = c;
  const lmin = minimumFiberLength(p, rules);
  const act = (t: number, a: number) => (c.activationDynamics ? a : clampActivation(p, c.excitation(t)));
  // Right-hand side at (t, [a, L]) into k.
  const rhs = (t: number, a: number, l: number, k: number[], i: number) => {
    const aa = clampActivation(p, act(t, a));
    evaluateFiber(p, aa, Math.max(lmin, l), c.mtuLength(t), rules, false, ev);
    k[2 * i] = c.activationDynamics ? activationDerivative(p, aa, clampActivation(p, c.excitation(t))) : 0;
    k[2 * i + 1] = ev.velocity;
  };
  const tolL = 1e-10 * p.optimalFiberLength;
  const tolA = 1e-10;
  const k: number[] = new Array(14).fill(0);
  const fiberLength = new Float64Array(times.length);
  const activation = new Float64Array(times.length);
  let t = 0;
  let a = c.activationDynamics ? clampActivation(p, c.activation0) : clampActivation(p, c.excitation(0));
  let l = Math.max(lmin, c.fiberLength0);
  let h = 1e-6;
  let steps = 0;
  for (let j = 0; j < times.length; j++) {
    const tEnd = times[j]!;
    while (t < tEnd) {
      const last = t + h >= tEnd;
      if (last) h = tEnd - t;
      for (let s = 0; s < 7; s++) {
        let da = 0;
        let dl = 0;
        const row = A[s]!;
        for (let q = 0; q < row.length; q++) {
          da += row[q]! * k[2 * q]!;
          dl += row[q]! * k[2 * q + 1]!;
        }
        rhs(t + C[s]! * h, a + h * da, l + h * dl, k, s);
      }
      let a5 = a;
      let l5 = l;
      let ea = 0;
      let el = 0;
      for (let s = 0; s < 7; s++) {
        a5 += h * B5[s]! * k[2 * s]!;
        l5 += h * B5[s]! * k[2 * s + 1]!;
        ea += h * (B5[s]! - B4[s]!) * k[2 * s]!;
        el += h * (B5[s]! - B4[s]!) * k[2 * s + 1]!;
      }
      const err = Math.max(Math.abs(ea) / tolA, Math.abs(el) / tolL);
      if (err <= 1 || h < 1e-12) {
        t = last ? tEnd : t + h;
        a = a5;
        l = Math.max(lmin, l5);
        steps++;
      }
      const factor = err === 0 ? 5 : Math.min(5, Math.max(0.2, 0.9 * err ** -0.2));
      h = Math.min(1e-3, h * factor);
    }
    fiberLength[j] = l;
    activation[j] = clampActivation(p, act(t, a));
  }
  return { fiberLength, activation, steps };
}
