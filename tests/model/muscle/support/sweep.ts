// The stability sweep shared by the stability-*.test.ts files: every distinct muscle parameter set x
// activations {0.01, 0.1, 0.5, 1} x MTU lengths 0.5..1.5 of rest x starts {0.5 L_opt, 1.5 L_opt, static
// equilibrium} x dt {1/120, 1/240}, each held for 1 s at constant activation and MTU length.

import {
  computeMuscleState,
  createMuscleOutput,
  fiberLengthFromTendon,
  type MuscleParams,
  type MuscleRules,
  minimumFiberLength,
  muscleParams,
  staticEquilibriumFiberLength,
  stepMuscle,
} from '../../../../src/model/muscle/index.ts';
import type { Preset } from '../../../../src/model/preset.ts';
import type { Muscle } from '../../../../src/model/schema.ts';

export const SWEEP_ACTIVATIONS = [0.01, 0.1, 0.5, 1];
export const SWEEP_MTU_RATIOS = [0.5, 0.6, 0.7, 0.8, 0.9, 1, 1.1, 1.2, 1.3, 1.4, 1.5];
export const SWEEP_STEPS = [1 / 120, 1 / 240];
export const SWEEP_DURATION = 1;
/** Fiber moves smaller than this (1e-9 L_opt) do not count as a change of direction (Newton converges to 1e-10). */
const STILL = 1e-9;

export interface SweepSummary {
  runs: number;
  /** Runs with a non-finite value, or a fiber outside [lower bound, max(start, slack-tendon length)]. */
  invalid: string[];
  /** Runs whose fiber changed direction at least once. */
  reversals: string[];
  /** Largest |L_end - L_eq| / L_opt and |F_T,end - F_T,eq| / F_max after SWEEP_DURATION. */
  worstLength: number;
  worstForce: number;
  worstCase: string;
}

/** The muscles with distinct Thelen parameters (the _l muscles repeat their _r twins). */
export function distinctMuscles(muscles: readonly Muscle[]): Muscle[] {
  const seen = new Map<string, Muscle>();
  for (const m of muscles) {
    const { name: _n, label: _l, side: _s, groups: _g, path: _p, ...shape } = m;
    const key = JSON.stringify(shape);
    if (!seen.has(key)) seen.set(key, m);
  }
  return [...seen.values()];
}

export function sweep(muscles: readonly Muscle[], preset: Preset, rules: MuscleRules): SweepSummary {
  const out = createMuscleOutput();
  const eq = createMuscleOutput();
  const summary: SweepSummary = {
    runs: 0,
    invalid: [],
    reversals: [],
    worstLength: 0,
    worstForce: 0,
    worstCase: '',
  };
  for (const m of muscles) {
    const p: MuscleParams = muscleParams(m, preset);
    const lmin = minimumFiberLength(p, rules);
    for (const dt of SWEEP_STEPS) {
      const options = { rules, activationDynamics: false, substeps: 1 };
      for (const a of SWEEP_ACTIVATIONS) {
        for (const r of SWEEP_MTU_RATIOS) {
          const mtu = r * p.restMtuLength;
          const leq = staticEquilibriumFiberLength(p, a, mtu, rules);
          computeMuscleState(p, a, leq, mtu, eq, rules);
          // The fiber cannot end a step above this: beyond the slack-tendon length it always shortens.
          const slack = fiberLengthFromTendon(p, mtu, p.tendonSlackLength);
          for (const l0 of [0.5 * p.optimalFiberLength, 1.5 * p.optimalFiberLength, leq]) {
            summary.runs++;
            const label = `${p.name} ${preset} dt=${dt.toFixed(5)} a=${a} mtu=${r} start=${(l0 / p.optimalFiberLength).toFixed(3)}`;
            const hi = Math.max(l0, slack, lmin) * (1 + 1e-12);
            const state = { activation: a, fiberLength: l0, mtuLength: mtu };
            let direction = 0;
            let reversed = false;
            let valid = true;
            for (let i = 0, n = Math.round(SWEEP_DURATION / dt); i < n; i++) {
              const before = state.fiberLength;
              stepMuscle(p, state, a, mtu, dt, options, out);
              const l = state.fiberLength;
              if (
                !(l >= lmin && l <= hi) ||
                !Number.isFinite(out.tendonForce) ||
                !Number.isFinite(out.fiberVelocity)
              ) {
                valid = false;
                break;
              }
              const d = l - before;
              if (Math.abs(d) > STILL * p.optimalFiberLength) {
                if (direction !== 0 && Math.sign(d) !== direction) reversed = true;
                direction = Math.sign(d);
              }
            }
            if (!valid) summary.invalid.push(label);
            if (reversed) summary.reversals.push(label);
            const el = Math.abs(state.fiberLength - leq) / p.optimalFiberLength;
            const ef = Math.abs(out.tendonForce - eq.tendonForce) / p.maxIsometricForce;
            if (el > summary.worstLength || ef > summary.worstForce) summary.worstCase = label;
            summary.worstLength = Math.max(summary.worstLength, el);
            summary.worstForce = Math.max(summary.worstForce, ef);
          }
        }
      }
    }
  }
  return summary;
}
