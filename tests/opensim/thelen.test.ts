// computeMuscleState with the 'opensim' preset against OpenSim 4.6's Thelen2003Muscle at the fixture's states
// (tests/fixtures/opensim/thelen.json, written by scripts/reference/thelen.py): activation, fiber length and
// MTU length from random poses, a third of them on the extrapolated force-velocity lines.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import {
  ACTIVE_FORCE_LENGTH_FLOOR,
  computeMuscleState,
  createMuscleOutput,
  isForceless,
  MIN_NORM_FIBER_LENGTH,
  type MuscleOutput,
  type MuscleParams,
  type MuscleRules,
  muscleParams,
  OPENSIM_RULES,
  SIMULATION_RULES,
} from '../../src/model/muscle/index.ts';
import { loadRepoModel } from '../helpers/model.ts';

interface State {
  muscle: string;
  activation: number;
  fiber_length: number;
  mtu_length: number;
}
interface Result {
  fiber_velocity: number;
  tendon_force: number;
  active_fiber_force: number;
  passive_fiber_force: number;
  pennation_angle: number;
  activation_used: number;
  tendon_length: number;
  fiber_length_used: number;
  normalized_fiber_velocity: number;
  fiber_force: number;
  active_force_length_multiplier: number;
  passive_force_multiplier: number;
  force_velocity_multiplier: number;
}
interface Region {
  tendon_slack: boolean;
  fce_negative: boolean;
  concentric_extrapolated: boolean;
  eccentric_extrapolated: boolean;
}
interface Fixture {
  opensim_version: string;
  states: State[];
  results: Result[];
  regions: Region[];
}

const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/thelen.json', import.meta.url)), 'utf8'),
) as Fixture;
const model = loadRepoModel();
const params = new Map(model.muscles.map((m) => [m.name, muscleParams(m, 'opensim')]));

// Issue: fiber velocity within 1% of v_max L_opt (or of OpenSim's value where that is larger), tendon force
// within 0.5% of F_max.
const VELOCITY_TOLERANCE = 0.01;
const FORCE_TOLERANCE = 0.005;

interface Errors {
  velocity: number;
  tendonForce: number;
  activeForce: number;
  passiveForce: number;
  pennation: number;
  tendonLength: number;
  multipliers: number;
}

function compareAll(rules: MuscleRules): { errors: Errors; outputs: MuscleOutput[] } {
  const errors: Errors = {
    velocity: 0,
    tendonForce: 0,
    activeForce: 0,
    passiveForce: 0,
    pennation: 0,
    tendonLength: 0,
    multipliers: 0,
  };
  const outputs: MuscleOutput[] = [];
  fixture.states.forEach((s, i) => {
    const p = params.get(s.muscle)!;
    const r = fixture.results[i]!;
    const out = computeMuscleState(
      p,
      s.activation,
      s.fiber_length,
      s.mtu_length,
      createMuscleOutput(),
      rules,
    );
    outputs.push(out);
    const fiso = p.maxIsometricForce;
    const max = (key: keyof Errors, value: number) => {
      errors[key] = Math.max(errors[key], value);
    };
    max(
      'velocity',
      Math.abs(out.fiberVelocity - r.fiber_velocity) /
        Math.max(p.maxFiberVelocity, Math.abs(r.fiber_velocity)),
    );
    max('tendonForce', Math.abs(out.tendonForce - r.tendon_force) / fiso);
    max('activeForce', Math.abs(out.activeFiberForce - r.active_fiber_force) / fiso);
    max('passiveForce', Math.abs(out.passiveFiberForce - r.passive_fiber_force) / fiso);
    max('pennation', Math.abs(out.pennationAngle - r.pennation_angle));
    max('tendonLength', Math.abs(out.tendonLength - r.tendon_length) / p.tendonSlackLength);
    max(
      'multipliers',
      Math.max(
        Math.abs(out.activeForceLength - r.active_force_length_multiplier),
        Math.abs(out.passiveForceLength - r.passive_force_multiplier),
        Math.abs(out.forceVelocity - r.force_velocity_multiplier) /
          Math.max(1, Math.abs(r.force_velocity_multiplier)),
        Math.abs(out.activation - r.activation_used),
        Math.abs(out.fiberLength - r.fiber_length_used) / p.optimalFiberLength,
      ),
    );
  });
  return { errors, outputs };
}

/** Whether a section 4.1 rule would change this state's result. */
function ruleBites(p: MuscleParams, s: State, r: Result): string[] {
  const bites: string[] = [];
  if (isForceless(p, s.mtu_length, SIMULATION_RULES)) bites.push('mtuRange');
  if (s.fiber_length <= MIN_NORM_FIBER_LENGTH * p.optimalFiberLength) bites.push('minFiberLength');
  if (r.active_force_length_multiplier < ACTIVE_FORCE_LENGTH_FLOOR) bites.push('activeForceLengthFloor');
  return bites;
}

describe('Thelen2003Muscle against OpenSim 4.6', () => {
  it('the fixture is OpenSim 4.6, >= 200 states, every muscle, and covers the extrapolated regions', () => {
    expect(fixture.opensim_version.startsWith('4.6')).toBe(true);
    expect(fixture.states.length).toBeGreaterThanOrEqual(200);
    expect(fixture.results.length).toBe(fixture.states.length);
    expect(new Set(fixture.states.map((s) => s.muscle)).size).toBe(model.muscles.length);
    const count = (key: keyof Region) => fixture.regions.filter((r) => r[key]).length;
    expect(count('tendon_slack')).toBeGreaterThan(30);
    expect(count('fce_negative')).toBeGreaterThan(30);
    expect(count('concentric_extrapolated')).toBeGreaterThan(30);
    expect(count('eccentric_extrapolated')).toBeGreaterThan(30);
  });

  // The comparison runs with every section 4.1 rule on, because none of them bites at these states (the
  // fixture generator rejected states outside 0.5..1.5 rest MTU length or below 0.5 L_opt, and no f_L there
  // is under 0.01); this test proves that, state by state.
  it('no section 4.1 rule bites at any fixture state', () => {
    const bitten = fixture.states.flatMap((s, i) => {
      const b = ruleBites(params.get(s.muscle)!, s, fixture.results[i]!);
      return b.length > 0 ? [`${i} ${s.muscle}: ${b.join(', ')}`] : [];
    });
    expect(bitten).toEqual([]);
  });

  it('fiber velocity within 1% and tendon force within 0.5% of F_max, with the simulation rules on', () => {
    const { errors } = compareAll(SIMULATION_RULES);
    expect(errors.velocity).toBeLessThan(VELOCITY_TOLERANCE);
    expect(errors.tendonForce).toBeLessThan(FORCE_TOLERANCE);
    // The other outputs agree as closely (measured: all <= 2e-12 relative; same equations as OpenSim).
    expect(errors.activeForce).toBeLessThan(1e-9);
    expect(errors.passiveForce).toBeLessThan(1e-9);
    expect(errors.pennation).toBeLessThan(1e-12);
    expect(errors.tendonLength).toBeLessThan(1e-12);
    expect(errors.multipliers).toBeLessThan(1e-9);
    expect(errors.velocity).toBeLessThan(1e-9);
    expect(errors.tendonForce).toBeLessThan(1e-12);
  });

  it('the same results with no rule at all (plain OpenSim)', () => {
    const on = compareAll(SIMULATION_RULES).outputs;
    const off = compareAll(OPENSIM_RULES).outputs;
    expect(off).toEqual(on);
  });
});
