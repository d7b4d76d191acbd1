// stepMuscle beyond the constant-length sweep: a moving MTU with switching excitations for every muscle,
// the step stiffness, the section 4.1 rules in the step, initial states and a zero-length step.

import { describe, expect, it } from 'vitest';
import {
  createMuscleOutput,
  createMuscleState,
  DEFAULT_STEP_OPTIONS,
  fiberLengthFromTendon,
  minimumFiberLength,
  muscleParams,
  OPENSIM_RULES,
  SIMULATION_RULES,
  type StepOptions,
  staticEquilibriumFiberLength,
  stepMuscle,
} from '../../../src/model/muscle/index.ts';
import type { Preset } from '../../../src/model/preset.ts';
import { loadRepoModel } from '../../helpers/model.ts';
import { distinctMuscles } from './support/sweep.ts';

const model = loadRepoModel();
const muscles = distinctMuscles(model.muscles);

describe('stepMuscle', () => {
  it('moving MTU (0.55..1.45 of rest at 1.5 Hz), excitation switching 0.01 <-> 1: finite, bounded, no zig-zag', () => {
    const out = createMuscleOutput();
    const problems: string[] = [];
    let steps = 0;
    for (const preset of ['seed', 'opensim'] as Preset[]) {
      for (const m of muscles) {
        const p = muscleParams(m, preset);
        for (const dt of [1 / 120, 1 / 240]) {
          for (const rules of [SIMULATION_RULES, OPENSIM_RULES]) {
            const options: StepOptions = { rules, activationDynamics: true, substeps: 1 };
            const lmin = minimumFiberLength(p, rules);
            const mtu = (t: number) => p.restMtuLength * (1 + 0.45 * Math.sin(2 * Math.PI * 1.5 * t));
            const state = createMuscleState(p, 0.01, mtu(0), 'equilibrium', rules);
            let zigzag = 0;
            let worstZigzag = 0;
            let last = 0;
            for (let i = 1, n = Math.round(2 / dt); i <= n; i++) {
              const u = Math.floor(i * dt * 5) % 2 === 0 ? 0.01 : 1;
              const m1 = mtu(i * dt);
              const before = state.fiberLength;
              stepMuscle(p, state, u, m1, dt, options, out);
              steps++;
              const l = state.fiberLength;
              const hi = Math.max(before, fiberLengthFromTendon(p, m1, p.tendonSlackLength), lmin);
              if (
                !(l >= lmin && l <= hi * (1 + 1e-12)) ||
                !Number.isFinite(out.tendonForce) ||
                out.tendonForce < 0
              ) {
                problems.push(`${p.name} ${preset} dt=${dt} step ${i}: L=${l} F=${out.tendonForce}`);
                break;
              }
              // Consecutive reversals of the fiber's motion would be a numerical oscillation.
              const d = l - before;
              if (Math.abs(d) > 1e-9 * p.optimalFiberLength) {
                zigzag = last !== 0 && Math.sign(d) !== last ? zigzag + 1 : 0;
                worstZigzag = Math.max(worstZigzag, zigzag);
                last = Math.sign(d);
              }
            }
            if (worstZigzag >= 2)
              problems.push(`${p.name} ${preset} dt=${dt}: ${worstZigzag} reversals in a row`);
          }
        }
      }
    }
    expect(problems).toEqual([]);
    expect(steps).toBe(muscles.length * 2 * 2 * (240 + 480));
  });

  it('stepStiffness is the step map d F_T / d L_MTU (finite differences)', () => {
    const out = createMuscleOutput();
    let worst = 0;
    let checked = 0;
    for (const m of muscles) {
      const p = muscleParams(m, 'opensim');
      for (const a of [0.05, 0.5, 1]) {
        for (const r of [0.9, 1.05, 1.2]) {
          const mtu = r * p.restMtuLength;
          const l0 = staticEquilibriumFiberLength(p, a, mtu * 0.99);
          const step = (mm: number) => {
            const s = { activation: a, fiberLength: l0, mtuLength: mtu * 0.99 };
            stepMuscle(p, s, a, mm, 1 / 240, { ...DEFAULT_STEP_OPTIONS, activationDynamics: false }, out);
            return out.tendonForce;
          };
          step(mtu);
          const k = out.stepStiffness;
          if (out.fiberClamped || out.tendonForce <= 0) continue;
          const d = 1e-7 * p.restMtuLength;
          const fd = (step(mtu + d) - step(mtu - d)) / (2 * d);
          worst = Math.max(
            worst,
            Math.abs(fd - k) / Math.max(Math.abs(k), (1e-3 * p.maxIsometricForce) / p.tendonSlackLength),
          );
          // Softer than the tendon alone: the fiber gives way within the step.
          expect(k).toBeLessThanOrEqual(out.tendonStiffness * (1 + 1e-9));
          checked++;
        }
      }
    }
    expect(checked).toBeGreaterThan(200);
    // Measured: 2.1e-5 relative.
    expect(worst).toBeLessThan(2e-4);
  });

  it('section 4.1 in the step: the fiber stops at 0.5 L_opt; outside 50..150% no force but the fiber moves on', () => {
    const out = createMuscleOutput();
    const p = muscleParams(model.muscles.find((m) => m.name === 'vas_int_r')!, 'seed');
    const options = { ...DEFAULT_STEP_OPTIONS, activationDynamics: false };
    // Slack tendon at full activation: the fiber shortens to its bound and stays there.
    const s = { activation: 1, fiberLength: p.optimalFiberLength, mtuLength: 0.6 * p.restMtuLength };
    for (let i = 0; i < 240; i++) stepMuscle(p, s, 1, 0.6 * p.restMtuLength, 1 / 240, options, out);
    expect(s.fiberLength).toBe(0.5 * p.optimalFiberLength);
    expect(out.fiberClamped).toBe(true);
    expect(out.fiberVelocity).toBe(0);
    // Beyond 150%: forces zero, the fiber still lengthens towards its (stretched) balance.
    const t = { activation: 1, fiberLength: p.optimalFiberLength, mtuLength: 1.6 * p.restMtuLength };
    stepMuscle(p, t, 1, 1.6 * p.restMtuLength, 1 / 240, options, out);
    expect(out.forceless).toBe(true);
    expect([out.tendonForce, out.activeFiberForce, out.passiveFiberForce, out.stepStiffness]).toEqual([
      0, 0, 0, 0,
    ]);
    expect(t.fiberLength).toBeGreaterThan(p.optimalFiberLength);
  });

  it("initial states: section 4.1's L_CE = L_opt, or the static equilibrium; a zero step only reports", () => {
    const p = muscleParams(model.muscles.find((m) => m.name === 'soleus_r')!, 'opensim');
    const rest = createMuscleState(p, 0.3, p.restMtuLength);
    expect(rest).toEqual({ activation: 0.3, fiberLength: p.optimalFiberLength, mtuLength: p.restMtuLength });
    const eq = createMuscleState(p, 0.3, p.restMtuLength, 'equilibrium');
    expect(eq.fiberLength).toBe(staticEquilibriumFiberLength(p, 0.3, p.restMtuLength));
    const out = createMuscleOutput();
    const before = { ...eq };
    stepMuscle(p, eq, 1, p.restMtuLength, 0, DEFAULT_STEP_OPTIONS, out);
    expect(eq).toEqual(before);
    expect(Math.abs(out.normFiberVelocity)).toBeLessThan(1e-7);
    expect(out.stepStiffness).toBe(out.tendonStiffness);
  });
});
