// staticEquilibriumFiberLength: v_CE = 0 there (the seed check), (a f_L + f_PE) cos(phi) = f_SE, or the fiber
// sits at its lower bound and would shorten; for every muscle, both presets, with and without the rules.

import { describe, expect, it } from 'vitest';
import {
  computeMuscleState,
  createMuscleOutput,
  minimumFiberLength,
  muscleParams,
  OPENSIM_RULES,
  SIMULATION_RULES,
  staticEquilibriumFiberLength,
} from '../../../src/model/muscle/index.ts';
import type { Preset } from '../../../src/model/preset.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const ratios = [0.5, 0.6, 0.7, 0.8, 0.9, 1, 1.1, 1.2, 1.3, 1.4, 1.5];

describe('staticEquilibriumFiberLength', () => {
  for (const preset of ['seed', 'opensim'] as Preset[]) {
    for (const [label, rules] of [
      ['simulation rules', SIMULATION_RULES],
      ['OpenSim rules', OPENSIM_RULES],
    ] as const) {
      it(`${preset}, ${label}: zero fiber velocity and force balance, or at the lower bound`, () => {
        const out = createMuscleOutput();
        let worstVelocity = 0;
        let worstBalance = 0;
        let atBound = 0;
        let total = 0;
        for (const m of model.muscles) {
          const p = muscleParams(m, preset);
          const lmin = minimumFiberLength(p, rules);
          for (const a of [0.01, 0.1, 0.5, 1]) {
            for (const r of ratios) {
              const mtu = r * p.restMtuLength;
              const l = staticEquilibriumFiberLength(p, a, mtu, rules);
              expect(Number.isFinite(l)).toBe(true);
              expect(l).toBeGreaterThanOrEqual(lmin);
              computeMuscleState(p, a, l, mtu, out, rules);
              total++;
              if (l === lmin && out.fiberClamped) {
                atBound++;
                continue;
              }
              worstVelocity = Math.max(worstVelocity, Math.abs(out.normFiberVelocity));
              // Balance (a muscle switched off by the MTU rule reports no forces, so it is skipped).
              if (!out.forceless) {
                const fiber = out.activation * out.activeForceLength + out.passiveForceLength;
                const balance = fiber * Math.cos(out.pennationAngle) - out.tendonForce / p.maxIsometricForce;
                worstBalance = Math.max(worstBalance, Math.abs(balance));
              }
            }
          }
        }
        // Newton converges to 1e-12 L_opt: measured |v| <= 8e-9 v_max, balance <= 4e-10 F_max.
        expect(worstVelocity).toBeLessThan(1e-7);
        expect(worstBalance).toBeLessThan(1e-8);
        expect(atBound).toBeLessThan(total);
      });
    }
  }
});
