// stepMuscle against a fine reference solution (reference.ts: error-controlled Dormand-Prince) at the
// simulation's time steps, for the stiffest and the most unusual muscles: tendon-force error over time.
import { describe, expect, it } from 'vitest';
import {
  computeMuscleState,
  createMuscleOutput,
  type MuscleParams,
  muscleParams,
  SIMULATION_RULES,
  staticEquilibriumFiberLength,
  stepMuscle,
} from '../../../src/model/muscle/index.ts';
import { loadRepoModel } from '../../helpers/model.ts';
import { type ReferenceResult, referenceSolution } from './support/reference.ts';

const model = loadRepoModel();
const rules = SIMULATION_RULES;
// add_brev_r: the stiffest fiber (notes: d v_CE / d L_CE to -1239 /s); sar_r: the longest fiber; glut_med1_r,
// soleus_r: pennated; lat_gas_r, flex_dig_r: long soft tendons; vas_int_r: the seed's knee muscle; ercspn_r: trunk.
const NAMES = [
  'add_brev_r',
  'sar_r',
  'glut_med1_r',
  'soleus_r',
  'lat_gas_r',
  'flex_dig_r',
  'vas_int_r',
  'ercspn_r',
];
const BASE_DT = 1 / 240;
const DURATION = 0.5;
const LATE = 0.2;

interface Errors {
  /** Equilibrium start, MTU moving (3% at 1 Hz, from rest at t = 0): the first 50 ms. */
  startUp: number;
  /** The same, t >= 50 ms: the steady tracking error. */
  tracking: number;
  /** Every case, t >= 0.2 s (after the start-up transients). */
  late: number;
  /** Every case, the last step. */
  final: number;
  /** Every case, whole run (far-off starts: the first steps). */
  transient: number;
}

/** Reference solutions on the 1/240 s grid, shared by the measurements. */
const references = new Map<string, ReferenceResult>();
const measured = new Map<string, Errors>();

function measure(dtMultiple: 1 | 2, substeps = 1): Errors {
  const cached = measured.get(`${dtMultiple} ${substeps}`);
  if (cached) return cached;
  const dt = BASE_DT * dtMultiple;
  const e: Errors = { startUp: 0, tracking: 0, late: 0, final: 0, transient: 0 };
  const o1 = createMuscleOutput();
  const o2 = createMuscleOutput();
  const n = Math.round(DURATION / BASE_DT);
  const times = Array.from({ length: n }, (_, i) => (i + 1) * BASE_DT);
  for (const name of NAMES) {
    const p: MuscleParams = muscleParams(model.muscles.find((m) => m.name === name)!, 'opensim');
    for (const a of [0.01, 0.1, 0.5, 1]) {
      for (const r of [0.8, 1, 1.2]) {
        for (const moving of [false, true]) {
          const m0 = r * p.restMtuLength;
          const mtu = (t: number) => (moving ? m0 * (1 + 0.03 * Math.sin(2 * Math.PI * t)) : m0);
          const leq = staticEquilibriumFiberLength(p, a, m0, rules);
          for (const l0 of [0.5 * p.optimalFiberLength, 1.5 * p.optimalFiberLength, leq]) {
            const key = `${name} ${a} ${r} ${moving} ${l0}`;
            let ref = references.get(key);
            if (!ref) {
              ref = referenceSolution(
                {
                  p,
                  rules,
                  excitation: () => a,
                  mtuLength: mtu,
                  activationDynamics: false,
                  activation0: a,
                  fiberLength0: l0,
                },
                times,
              );
              references.set(key, ref);
            }
            const state = { activation: a, fiberLength: l0, mtuLength: m0 };
            for (let i = dtMultiple - 1; i < n; i += dtMultiple) {
              const t = times[i]!;
              stepMuscle(p, state, a, mtu(t), dt, { rules, activationDynamics: false, substeps }, o1);
              computeMuscleState(p, a, ref.fiberLength[i]!, mtu(t), o2, rules);
              const err = Math.abs(o1.tendonForce - o2.tendonForce) / p.maxIsometricForce;
              e.transient = Math.max(e.transient, err);
              if (t >= LATE - 1e-12) e.late = Math.max(e.late, err);
              if (i >= n - dtMultiple) e.final = Math.max(e.final, err);
              if (moving && l0 === leq) {
                if (t < 0.05) e.startUp = Math.max(e.startUp, err);
                else e.tracking = Math.max(e.tracking, err);
              }
            }
          }
        }
      }
    }
  }
  measured.set(`${dtMultiple} ${substeps}`, e);
  return e;
}

/** Excitation 0.01, then 1 from 0.1 s, then 0.2 from 0.3 s; MTU moving; activation dynamics on. */
function measureWithActivation(dtMultiple: 1 | 2): { force: number; activation: number } {
  const dt = BASE_DT * dtMultiple;
  const excitation = (t: number) => (t < 0.1 ? 0.01 : t < 0.3 ? 1 : 0.2);
  const worst = { force: 0, activation: 0 };
  const o1 = createMuscleOutput();
  const o2 = createMuscleOutput();
  const n = Math.round(DURATION / dt);
  const times = Array.from({ length: n }, (_, i) => (i + 1) * dt);
  for (const name of NAMES) {
    const p = muscleParams(model.muscles.find((m) => m.name === name)!, 'opensim');
    for (const r of [0.9, 1.1]) {
      const m0 = r * p.restMtuLength;
      const mtu = (t: number) => m0 * (1 + 0.03 * Math.sin(2 * Math.PI * t));
      const l0 = staticEquilibriumFiberLength(p, 0.01, m0, rules);
      // The step from t to t + dt sees the excitation set at t, so the reference's changes fall on steps.
      const ref = referenceSolution(
        {
          p,
          rules,
          excitation,
          mtuLength: mtu,
          activationDynamics: true,
          activation0: 0.01,
          fiberLength0: l0,
        },
        times,
      );
      const state = { activation: 0.01, fiberLength: l0, mtuLength: m0 };
      for (let i = 0; i < n; i++) {
        const t = times[i]!;
        stepMuscle(
          p,
          state,
          excitation(t - dt),
          mtu(t),
          dt,
          { rules, activationDynamics: true, substeps: 1 },
          o1,
        );
        computeMuscleState(p, ref.activation[i]!, ref.fiberLength[i]!, mtu(t), o2, rules);
        worst.force = Math.max(worst.force, Math.abs(o1.tendonForce - o2.tendonForce) / p.maxIsometricForce);
        worst.activation = Math.max(worst.activation, Math.abs(state.activation - ref.activation[i]!));
      }
    }
  }
  return worst;
}

// Backward Euler is first order: errors halve with the step. Measured (F_max):
//            start-up  tracking  late    final   transient (first steps from 0.5 / 1.5 L_opt)
// 1/240 s    0.032     0.0076    0.029   0.0025  2.24
// 1/120 s    0.032     0.0150    0.046   0.0051  1.43
// 1/240 x2   0.018     0.0039    0.015   0.0012  0.74
// "late" is worst where a far-off start's fiber is still moving fast at 0.2 s; at equilibrium starts the steady
// tracking error applies.
describe('stepMuscle accuracy against a fine reference (opensim preset, rules on)', () => {
  it('dt = 1/240 s', () => {
    const e = measure(1);
    expect(e.startUp).toBeLessThan(0.04);
    expect(e.tracking).toBeLessThan(0.01);
    expect(e.late).toBeLessThan(0.04);
    expect(e.final).toBeLessThan(0.0035);
    expect(e.transient).toBeLessThan(3);
  });

  it('dt = 1/120 s', () => {
    const e = measure(2);
    expect(e.startUp).toBeLessThan(0.04);
    expect(e.tracking).toBeLessThan(0.02);
    expect(e.late).toBeLessThan(0.06);
    expect(e.final).toBeLessThan(0.007);
    expect(e.transient).toBeLessThan(2);
  });

  it('2 sub-steps halve the error (first order)', () => {
    const one = measure(1, 1);
    const two = measure(1, 2);
    expect(two.tracking / one.tracking).toBeLessThan(0.6);
    expect(two.late / one.late).toBeLessThan(0.6);
    expect(two.final / one.final).toBeLessThan(0.6);
  });

  // Measured: 0.086 F_max at 1/240 s and 0.108 at 1/120 s, both on the first step after the 0.01 -> 1 jump
  // (the fiber relaxes to the new activation within ~1 ms, one backward-Euler step gets 80% of the way);
  // 0.002..0.012 F_max once past the jumps. Activation itself is exact (closed form): <= 8e-10.
  it('activation dynamics with excitation jumps: 0.01 -> 1 -> 0.2', () => {
    const a240 = measureWithActivation(1);
    const a120 = measureWithActivation(2);
    expect(a240.force).toBeLessThan(0.11);
    expect(a120.force).toBeLessThan(0.14);
    expect(a240.activation).toBeLessThan(1e-8);
    expect(a120.activation).toBeLessThan(1e-8);
  });
});
