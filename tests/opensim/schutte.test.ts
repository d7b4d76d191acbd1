// Schutte 1993's muscle against OpenSim 4.6's Schutte1993Muscle_Deprecated (tests/fixtures/opensim/schutte.json,
// written by scripts/reference/schutte.py) on two models of opensim-core: BothLegs (its 93 muscles with the file's
// curves) and futureTaskSpace (7 muscles at the class's defaults, its exponential passive force): 560 states near
// equilibrium, uniform, slack tendon and at the fiber's width (90 deg pennation). The properties as read; forces,
// pennation, fiber velocity and both state derivatives; computeIsometricForce's equilibrium.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { createMuscleModelOutput } from '../../src/model/muscle/model.ts';
import { SchutteModel } from '../../src/model/muscle/schutte/model.ts';
import type { SchutteMuscle } from '../../src/model/schema.ts';
import { loadFixtureModel } from '../helpers/model.ts';
import { itEachWithin, type Worst, worstErrors } from '../helpers/worstErrors.ts';

interface State {
  model: string;
  group: string;
  muscle: string;
  activation: number;
  excitation: number;
  fiber_length: number;
  mtu_length: number;
  mtu_speed: number;
  equilibrium_fiber_length?: number;
  tendon_force: number;
  active_fiber_force: number;
  passive_fiber_force: number;
  pennation_angle: number;
  fiber_velocity: number;
  normalized_fiber_velocity: number;
  tendon_length: number;
  active_force_length_multiplier: number;
  passive_force_multiplier: number;
  activation_derivative?: number;
  fiber_length_derivative?: number;
}
interface Properties {
  class: string;
  max_isometric_force: number;
  optimal_fiber_length: number;
  tendon_slack_length: number;
  pennation_angle_at_optimal: number;
  max_contraction_velocity: number;
  min_control: number;
  max_control: number;
  time_scale: number;
  activation1: number;
  activation2: number;
  damping: number;
  passive_force_length_curve_is_default: boolean;
}
const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/schutte.json', import.meta.url)), 'utf8'),
) as {
  opensim_version: string;
  models: Record<string, { source: string; muscles: Record<string, Properties> }>;
  states: State[];
};

const muscles = new Map<string, SchutteMuscle>();
const models = new Map<string, SchutteModel>();
function muscleOf(model: string, name: string): SchutteMuscle {
  const key = `${model}/${name}`;
  let m = muscles.get(key);
  if (!m) {
    const found = loadFixtureModel(model).muscles.find((x) => x.name === name);
    if (found?.model !== 'Schutte1993Muscle_Deprecated') throw new Error(`${key}: no Schutte muscle`);
    m = found;
    muscles.set(key, m);
  }
  return m;
}
function modelOf(model: string, name: string): SchutteModel {
  const key = `${model}/${name}`;
  let m = models.get(key);
  if (!m) {
    m = new SchutteModel(muscleOf(model, name));
    models.set(key, m);
  }
  return m;
}

/** Worst error per output over all states: forces relative to F_max, velocities to max(v_max L_opt, |v|). */
function compare(): Record<string, Worst> {
  const { worst, note: keep } = worstErrors();
  const note = (key: string, error: number, s: State, i: number) =>
    keep(key, error, `${i} ${s.model}/${s.muscle} ${s.group}`);
  const out = createMuscleModelOutput();
  fixture.states.forEach((s, i) => {
    const p = muscleOf(s.model, s.muscle);
    const m = modelOf(s.model, s.muscle);
    m.evaluate(s.activation, s.fiber_length, s.mtu_length, s.mtu_speed, out);
    const f = p.maxIsometricForce;
    const vScale = (v: number) => Math.max(p.maxContractionVelocity * p.optimalFiberLength, Math.abs(v));
    note('tendonForce', Math.abs(out.tendonForce - s.tendon_force) / f, s, i);
    note('passiveFiberForce', Math.abs(out.passiveFiberForce - s.passive_fiber_force) / f, s, i);
    // At 90 deg pennation the fiber force is F_T / cos(phi) with cos(phi) = 6e-17: compared relatively.
    note(
      'activeFiberForce',
      Math.abs(out.activeFiberForce - s.active_fiber_force) / Math.max(f, Math.abs(s.active_fiber_force)),
      s,
      i,
    );
    note('pennationAngle', Math.abs(out.pennationAngle - s.pennation_angle), s, i);
    note('tendonLength', Math.abs(out.tendonLength - s.tendon_length) / p.tendonSlackLength, s, i);
    note('activeForceLength', Math.abs(out.activeForceLength - s.active_force_length_multiplier), s, i);
    note('passiveForceLength', Math.abs(out.passiveForceLength - s.passive_force_multiplier), s, i);
    note('fiberVelocity', Math.abs(out.fiberVelocity - s.fiber_velocity) / vScale(s.fiber_velocity), s, i);
    note(
      'normFiberVelocity',
      Math.abs(out.normFiberVelocity - s.normalized_fiber_velocity) /
        Math.max(1, Math.abs(s.normalized_fiber_velocity)),
      s,
      i,
    );
    if (s.fiber_length_derivative !== undefined) {
      note(
        'fiberLengthDerivative',
        Math.abs(out.fiberStateDerivative - s.fiber_length_derivative) / vScale(s.fiber_length_derivative),
        s,
        i,
      );
    }
    if (s.activation_derivative !== undefined) {
      const d = m.activationDerivative(s.activation, s.excitation);
      note(
        'activationDerivative',
        Math.abs(d - s.activation_derivative) / Math.max(1, Math.abs(s.activation_derivative)),
        s,
        i,
      );
    }
    if (s.equilibrium_fiber_length !== undefined) {
      note(
        'equilibriumFiberLength',
        Math.abs(m.equilibrium(s.activation, s.mtu_length) - s.equilibrium_fiber_length) /
          p.optimalFiberLength,
        s,
        i,
      );
    }
  });
  return worst;
}

describe('Schutte1993Muscle_Deprecated against OpenSim 4.6', () => {
  it('is OpenSim 4.6, on both models, every group', () => {
    expect(fixture.opensim_version.startsWith('4.6')).toBe(true);
    const groups = new Set(fixture.states.map((s) => `${s.model} ${s.group}`));
    for (const model of ['BothLegs', 'futureTaskSpace'])
      for (const g of ['equilibrium', 'uniform', 'slack', 'at_width'])
        expect(groups).toContain(`${model} ${g}`);
  });

  it('reads every property as OpenSim does (the defaults where the file is silent)', () => {
    for (const [model, { muscles: props }] of Object.entries(fixture.models)) {
      for (const [name, q] of Object.entries(props)) {
        const m = muscleOf(model, name);
        expect(q.class).toBe('Schutte1993Muscle_Deprecated');
        expect([m.maxIsometricForce, m.optimalFiberLength, m.tendonSlackLength]).toEqual([
          q.max_isometric_force,
          q.optimal_fiber_length,
          q.tendon_slack_length,
        ]);
        expect([m.pennationAngleAtOptimal, m.maxContractionVelocity]).toEqual([
          q.pennation_angle_at_optimal,
          q.max_contraction_velocity,
        ]);
        expect([m.timeScale, m.activation1, m.activation2, m.damping]).toEqual([
          q.time_scale,
          q.activation1,
          q.activation2,
          q.damping,
        ]);
        expect([m.minControl, m.maxControl]).toEqual([q.min_control, q.max_control]);
        expect(m.passiveForceLengthCurve === undefined).toBe(q.passive_force_length_curve_is_default);
      }
    }
  });

  // Measured worst (forces in F_max, velocities in v_max L_opt, lengths in L_slack, rad): tendon force 1.2e-14,
  // passive 4.0e-15, active 4.2e-16 (of F_max or itself), pennation 2.2e-16, tendon length 3.7e-16, f_L 0, f_PE
  // 3.6e-15, fiber velocity and its state derivative 1.6e-15, activation derivative 2.2e-16 (1/s), the
  // equilibrium's fiber length 0 (the same iteration, step for step).
  const BOUNDS: Readonly<Record<string, number>> = {
    tendonForce: 5e-14,
    passiveFiberForce: 2e-14,
    activeFiberForce: 2e-15,
    pennationAngle: 1e-15,
    tendonLength: 2e-15,
    activeForceLength: 1e-15,
    passiveForceLength: 2e-14,
    fiberVelocity: 1e-14,
    normFiberVelocity: 1e-14,
    fiberLengthDerivative: 1e-14,
    activationDerivative: 1e-15,
    equilibriumFiberLength: 1e-15,
  };
  itEachWithin(compare(), BOUNDS);
});
