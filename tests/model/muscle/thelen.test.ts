// computeMuscleState: the seed report's isometric check, eq. 1 with pennation, the fixed-width pennation
// model, OpenSim's clamped fiber, and the section 4.1 rules.

import { describe, expect, it } from 'vitest';
import {
  computeMuscleState,
  createMuscleOutput,
  type MuscleParams,
  muscleParams,
  OPENSIM_RULES,
  SIMULATION_RULES,
  TENDON_F_TOE,
  TENDON_K_TOE,
} from '../../../src/model/muscle/index.ts';
import type { Preset } from '../../../src/model/preset.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const presets: Preset[] = ['seed', 'opensim'];

/** Tendon strain at which f_SE = f (inverse of eq. 3). */
function strainFor(p: MuscleParams, f: number): number {
  if (f <= TENDON_F_TOE) return (p.eToe / TENDON_K_TOE) * Math.log(1 + f / p.toeScale);
  return p.eToe + (f - TENDON_F_TOE) / p.kLin;
}

describe('computeMuscleState', () => {
  it('isometric force is a F_max at L_opt, with zero fiber velocity (every muscle, both presets)', () => {
    const out = createMuscleOutput();
    let worstForce = 0;
    let worstVelocity = 0;
    for (const m of model.muscles) {
      for (const preset of presets) {
        const p = muscleParams(m, preset);
        const cos0 = Math.cos(p.pennationAngleAtOptimal);
        for (const a of [0.01, 0.3, 1]) {
          const mtu = p.optimalFiberLength * cos0 + p.tendonSlackLength * (1 + strainFor(p, a * cos0));
          computeMuscleState(p, a, p.optimalFiberLength, mtu, out, SIMULATION_RULES);
          worstForce = Math.max(
            worstForce,
            Math.abs(out.activeFiberForce - a * p.maxIsometricForce) / p.maxIsometricForce,
          );
          worstVelocity = Math.max(worstVelocity, Math.abs(out.normFiberVelocity));
          expect(out.passiveFiberForce).toBe(0);
          expect(out.forceVelocity).toBeCloseTo(1, 9);
          expect(out.tendonForce).toBeCloseTo(a * p.maxIsometricForce * cos0, 6);
        }
      }
    }
    expect(worstForce).toBeLessThan(1e-9);
    expect(worstVelocity).toBeLessThan(1e-9);
  });

  it('F_SEE = (F_CE + F_PEE) cos(pennation) wherever the fiber is free (eq. 1)', () => {
    const out = createMuscleOutput();
    let checked = 0;
    for (const m of model.muscles) {
      const p = muscleParams(m, 'opensim');
      for (const lceN of [0.6, 0.9, 1.2, 1.5]) {
        for (const r of [0.7, 1, 1.3]) {
          computeMuscleState(p, 0.4, lceN * p.optimalFiberLength, r * p.restMtuLength, out, SIMULATION_RULES);
          if (out.fiberClamped || out.forceless) continue;
          const along = (out.activeFiberForce + out.passiveFiberForce) * Math.cos(out.pennationAngle);
          expect(Math.abs(out.tendonForce - along)).toBeLessThan(1e-9 * p.maxIsometricForce);
          expect(out.fiberForce).toBeCloseTo(out.activeFiberForce + out.passiveFiberForce, 9);
          checked++;
        }
      }
    }
    expect(checked).toBeGreaterThan(500);
  });

  it('fixed-width pennation: L sin(phi) = L_opt sin(phi_opt), capped at the maximum angle', () => {
    const out = createMuscleOutput();
    const pennated = model.muscles.filter((m) => m.pennationAngleAtOptimal > 0);
    for (const m of pennated) {
      const p = muscleParams(m, 'opensim');
      for (const lceN of [0.6, 1, 1.4]) {
        const l = lceN * p.optimalFiberLength;
        computeMuscleState(p, 0.5, l, p.restMtuLength, out, OPENSIM_RULES);
        expect(l * Math.sin(out.pennationAngle)).toBeCloseTo(p.parallelogramHeight, 14);
        expect(out.tendonLength).toBeCloseTo(p.restMtuLength - l * Math.cos(out.pennationAngle), 14);
      }
      computeMuscleState(p, 0.5, 0.5 * p.minimumFiberLength, p.restMtuLength, out, OPENSIM_RULES);
      expect(out.pennationAngle).toBe(p.maximumPennationAngle);
      expect(out.fiberLength).toBe(p.minimumFiberLength);
    }
    // The seed preset has no pennation at all.
    computeMuscleState(muscleParams(pennated[0]!, 'seed'), 0.5, 0.1, 0.3, out);
    expect(out.pennationAngle).toBe(0);
  });

  it('a fiber at its lower bound that would shorten is clamped: no velocity, no active force (OpenSim)', () => {
    const out = createMuscleOutput();
    const p = muscleParams(model.muscles.find((m) => m.name === 'glut_med1_r')!, 'opensim');
    // Slack tendon: the fiber would shorten.
    computeMuscleState(p, 0.5, p.minimumFiberLength, p.tendonSlackLength, out, OPENSIM_RULES);
    expect(out.fiberClamped).toBe(true);
    expect([out.fiberVelocity, out.activeFiberForce, out.fiberForce, out.forceVelocity]).toEqual([
      0, 0, 0, 1,
    ]);
    // Stretched tendon: the fiber lengthens off the bound.
    computeMuscleState(p, 0.5, p.minimumFiberLength, p.restMtuLength * 1.2, out, OPENSIM_RULES);
    expect(out.fiberClamped).toBe(false);
    expect(out.fiberVelocity).toBeGreaterThan(0);
  });

  it('section 4.1: no force outside 50..150% of L_opt + L_slack, L_CE >= 0.5 L_opt, f_L >= 0.01', () => {
    const out = createMuscleOutput();
    for (const preset of presets) {
      const p = muscleParams(model.muscles.find((m) => m.name === 'vas_int_r')!, preset);
      const rest = p.optimalFiberLength + p.tendonSlackLength;
      for (const [r, forceless] of [
        [0.49, true],
        [0.5, false],
        [1.0, false],
        [1.5, false],
        [1.51, true],
      ] as const) {
        computeMuscleState(p, 1, p.optimalFiberLength, r * rest, out, SIMULATION_RULES);
        expect(out.forceless).toBe(forceless);
        if (forceless) {
          expect([out.tendonForce, out.activeFiberForce, out.passiveFiberForce, out.fiberForce]).toEqual([
            0, 0, 0, 0,
          ]);
        }
        computeMuscleState(p, 1, p.optimalFiberLength, r * rest, out, OPENSIM_RULES);
        expect(out.forceless).toBe(false);
      }
      // Beyond 1.5 rest the tendon is far stretched; without the rule that is a large force.
      computeMuscleState(p, 1, p.optimalFiberLength, 1.51 * rest, out, OPENSIM_RULES);
      expect(out.tendonForce).toBeGreaterThan(p.maxIsometricForce);

      computeMuscleState(p, 1, 0.4 * p.optimalFiberLength, rest, out, SIMULATION_RULES);
      expect(out.fiberLength).toBe(0.5 * p.optimalFiberLength);
      computeMuscleState(p, 1, 0.4 * p.optimalFiberLength, rest, out, OPENSIM_RULES);
      expect(out.fiberLength).toBe(0.4 * p.optimalFiberLength);

      computeMuscleState(
        p,
        1,
        3 * p.optimalFiberLength,
        4 * p.optimalFiberLength + p.tendonSlackLength,
        out,
        SIMULATION_RULES,
      );
      expect(out.activeForceLength).toBe(0.01);
      computeMuscleState(
        p,
        1,
        3 * p.optimalFiberLength,
        4 * p.optimalFiberLength + p.tendonSlackLength,
        out,
        OPENSIM_RULES,
      );
      expect(out.activeForceLength).toBeCloseTo(Math.exp(-4 / p.kShapeActive), 15);
    }
  });

  it('activation is clamped to [minimum activation, 1] as OpenSim uses it', () => {
    const out = createMuscleOutput();
    const p = muscleParams(model.muscles[0]!, 'opensim');
    computeMuscleState(p, 0, p.optimalFiberLength, p.restMtuLength, out);
    expect(out.activation).toBe(0.01);
    computeMuscleState(p, 2, p.optimalFiberLength, p.restMtuLength, out);
    expect(out.activation).toBe(1);
  });
});
