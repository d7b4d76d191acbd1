// Activation dynamics: OpenSim's first-order law, and stepActivation against a fine RK4 solution of it.
import { describe, expect, it } from 'vitest';
import {
  activationDerivative,
  clampActivation,
  createMuscleOutput,
  createMuscleState,
  DEFAULT_STEP_OPTIONS,
  muscleParams,
  stepActivation,
  stepMuscle,
} from '../../../src/model/muscle/index.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const p = muscleParams(model.muscles.find((m) => m.name === 'sar_r')!, 'opensim');

/** RK4 on da/dt over a time span with <= 10 us steps (the law's fastest time constant is 5 ms). */
function fineActivation(a0: number, u: number, span: number): number {
  const n = Math.ceil(span / 1e-5);
  const h = span / n;
  let a = a0;
  const f = (x: number) => activationDerivative(p, x, clampActivation(p, u));
  for (let i = 0; i < n; i++) {
    const k1 = f(a);
    const k2 = f(a + (h / 2) * k1);
    const k3 = f(a + (h / 2) * k2);
    const k4 = f(a + h * k3);
    a = clampActivation(p, a + (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4));
  }
  return a;
}

describe('activation dynamics', () => {
  it("OpenSim's derivative with gait2392's time constants (0.01 s up, 0.04 s down)", () => {
    expect(p.activationTimeConstant).toBe(0.01);
    expect(p.deactivationTimeConstant).toBe(0.04);
    // tau = 0.01 (0.5 + 1.5 a) rising, 0.04 / (0.5 + 1.5 a) falling.
    expect(activationDerivative(p, 0.5, 1)).toBeCloseTo(0.5 / (0.01 * 1.25), 12);
    expect(activationDerivative(p, 0.5, 0)).toBeCloseTo(-0.5 / (0.04 / 1.25), 12);
    // The activation is clamped to the minimum before use, the excitation is not.
    expect(activationDerivative(p, 0, 0)).toBeCloseTo(-0.01 / (0.04 / 0.515), 12);
    expect(activationDerivative(p, 0.3, 0.3)).toBe(0);
  });

  it('stepActivation: exact (closed form) at any dt: never overshoots, monotone, equal to the fine solution', () => {
    const worst: Record<string, number> = {};
    for (const dt of [1 / 240, 1 / 120, 1 / 60, 0.1]) {
      for (const [from, to] of [
        [0.01, 1],
        [1, 0.01],
        [0.2, 0.7],
        [0.7, 0.2],
        [0.01, 0.05],
      ] as const) {
        let a: number = from;
        let fine: number = from;
        let err = 0;
        const steps = Math.round(0.6 / dt);
        for (let i = 1; i <= steps; i++) {
          const next = stepActivation(p, a, to, dt);
          expect(Math.sign(next - a) * Math.sign(to - from)).toBeGreaterThanOrEqual(0);
          expect(Math.min(from, to) - 1e-15).toBeLessThanOrEqual(next);
          expect(next).toBeLessThanOrEqual(Math.max(from, to) + 1e-15);
          a = next;
          fine = fineActivation(fine, to, dt);
          err = Math.max(err, Math.abs(a - fine));
        }
        expect(Math.abs(a - to)).toBeLessThan(1e-3);
        worst[dt.toFixed(5)] = Math.max(worst[dt.toFixed(5)] ?? 0, err);
      }
    }
    // Measured: <= 7e-13 at every dt (the fine RK4's own error).
    for (const e of Object.values(worst)) expect(e).toBeLessThan(1e-10);
  });

  it('the switch: activation equals the excitation at once, as in the seed', () => {
    const s = createMuscleState(p, 0.01, p.restMtuLength);
    const out = createMuscleOutput();
    stepMuscle(
      p,
      s,
      0.8,
      p.restMtuLength,
      1 / 240,
      { ...DEFAULT_STEP_OPTIONS, activationDynamics: false },
      out,
    );
    expect(s.activation).toBe(0.8);
    stepMuscle(
      p,
      s,
      0,
      p.restMtuLength,
      1 / 240,
      { ...DEFAULT_STEP_OPTIONS, activationDynamics: false },
      out,
    );
    expect(s.activation).toBe(0.01);
    stepMuscle(p, s, 1, p.restMtuLength, 1 / 240, DEFAULT_STEP_OPTIONS, out);
    expect(s.activation).toBeGreaterThan(0.01);
    expect(s.activation).toBeLessThan(1);
  });
});
