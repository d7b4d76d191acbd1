// RigidTendonMuscle against OpenSim 4.6 (tests/fixtures/opensim/rigid_tendon.json, written by
// scripts/reference/rigid_tendon.py) on opensim-core's block hung from one RigidTendonMuscle (the class's
// default curves), as the file is and pennated (0.3 rad): 120 states over the MTU's slack and stretched lengths
// and lengthening speeds past the force-velocity curve's ends; the activation is the control.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { createMuscleModelOutput } from '../../src/model/muscle/model.ts';
import { RigidTendonModel } from '../../src/model/muscle/rigidTendon/model.ts';
import type { RigidTendonMuscle } from '../../src/model/schema.ts';
import { loadFixtureModel } from '../helpers/model.ts';
import { itEachWithin, type Worst, worstErrors } from '../helpers/worstErrors.ts';

interface State {
  variant: string;
  pennation_angle_at_optimal: number;
  control: number;
  mtu_length: number;
  mtu_speed: number;
  activation: number;
  tendon_force: number;
  active_fiber_force: number;
  passive_fiber_force: number;
  fiber_length: number;
  pennation_angle: number;
  fiber_velocity: number;
  active_force_length_multiplier: number;
  passive_force_multiplier: number;
  force_velocity_multiplier: number;
}
const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/rigid_tendon.json', import.meta.url)), 'utf8'),
) as { opensim_version: string; states: State[] };

const base = loadFixtureModel('block_hanging_RigidTendonMuscle').muscles[0]!;

function worst(): Record<string, Worst> {
  const out = createMuscleModelOutput();
  const { worst: w, note: keep } = worstErrors();
  const note = (k: string, e: number, i: number) => keep(k, e, String(i));
  fixture.states.forEach((s, i) => {
    if (base.model !== 'RigidTendonMuscle') throw new Error('not a RigidTendonMuscle');
    const p: RigidTendonMuscle = { ...base, pennationAngleAtOptimal: s.pennation_angle_at_optimal };
    new RigidTendonModel(p).evaluate(s.control, 0, s.mtu_length, s.mtu_speed, out);
    const f = p.maxIsometricForce;
    note('tendonForce', Math.abs(out.tendonForce - s.tendon_force) / f, i);
    note('activeFiberForce', Math.abs(out.activeFiberForce - s.active_fiber_force) / f, i);
    note('passiveFiberForce', Math.abs(out.passiveFiberForce - s.passive_fiber_force) / f, i);
    note('fiberLength', Math.abs(out.fiberLength - s.fiber_length) / p.optimalFiberLength, i);
    note('pennationAngle', Math.abs(out.pennationAngle - s.pennation_angle), i);
    note('fiberVelocity', Math.abs(out.fiberVelocity - s.fiber_velocity), i);
    note('activeForceLength', Math.abs(out.activeForceLength - s.active_force_length_multiplier), i);
    note('passiveForceLength', Math.abs(out.passiveForceLength - s.passive_force_multiplier), i);
    note('forceVelocity', Math.abs(out.forceVelocity - s.force_velocity_multiplier), i);
    note('activation', Math.abs(out.activation - s.activation), i);
  });
  return w;
}

describe('RigidTendonMuscle against OpenSim 4.6', () => {
  it('is OpenSim 4.6, the muscle as the file gives it and pennated', () => {
    expect(fixture.opensim_version.startsWith('4.6')).toBe(true);
    expect(base.model).toBe('RigidTendonMuscle');
    expect(new Set(fixture.states.map((s) => s.variant))).toEqual(new Set(['as_file', 'pennated']));
  });

  // Measured worst: tendon and active forces 2.8e-16 F_max, pennation 5.6e-17 rad, every other output exactly.
  const BOUNDS: Readonly<Record<string, number>> = {
    tendonForce: 1e-15,
    activeFiberForce: 1e-15,
    passiveFiberForce: 1e-15,
    fiberLength: 1e-15,
    pennationAngle: 1e-15,
    fiberVelocity: 1e-15,
    activeForceLength: 1e-15,
    passiveForceLength: 1e-15,
    forceVelocity: 1e-15,
    activation: 1e-15,
  };
  itEachWithin(worst(), BOUNDS);
});
