// Stability of stepMuscle, 'opensim' preset: the sweep of sweep.ts (every muscle x activations 0.01..1 x MTU
// 0.5..1.5 of rest x starts at 0.5 L_opt, 1.5 L_opt and equilibrium x dt 1/120 and 1/240 s), section 4.1 rules
// on: never a NaN, bounded, never reversing, and at the static equilibrium after 1 s.
import { describe, expect, it } from 'vitest';
import { OPENSIM_RULES, SIMULATION_RULES } from '../../../src/model/muscle/index.ts';
import { loadRepoModel } from '../../helpers/model.ts';
import { distinctMuscles, sweep } from './support/sweep.ts';

const model = loadRepoModel();

describe('stepMuscle stability (opensim)', () => {
  it('every muscle, every activation, MTU length and start: bounded, monotone, converged', () => {
    const muscles = distinctMuscles(model.muscles);
    // Every _l muscle is an exact twin of its _r muscle, so each distinct parameter set is swept once.
    expect(muscles.length).toBe(model.muscles.length / 2);
    const s = sweep(muscles, 'opensim', SIMULATION_RULES);
    expect(s.runs).toBe(muscles.length * 2 * 4 * 11 * 3);
    expect(s.invalid).toEqual([]);
    expect(s.reversals).toEqual([]);
    // Measured after 1 s: <= 5.3e-5 L_opt and 7.6e-5 F_max (opensim), 3.7e-5 and 4.2e-5 (seed), both flex_dig at
    // a = 0.1 from 0.5 L_opt: its long, soft tendon makes the last approach slow (as in the exact ODE).
    expect(s.worstLength).toBeLessThan(1e-4);
    expect(s.worstForce).toBeLessThan(1e-4);
  });

  it('the same with no section 4.1 rule (plain OpenSim: unpennated fibers may shorten to 0)', () => {
    const s = sweep(distinctMuscles(model.muscles), 'opensim', OPENSIM_RULES);
    expect(s.invalid).toEqual([]);
    expect(s.reversals).toEqual([]);
    // Measured: the same worst case as with the rules (flex_dig_r), 5.3e-5 L_opt and 7.6e-5 F_max.
    expect(s.worstLength).toBeLessThan(1e-4);
    expect(s.worstForce).toBeLessThan(1e-4);
  });
});
