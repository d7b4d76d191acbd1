// RigidTendonMuscle's step (src/model/muscle/rigidTendon/model.ts): no state of its own, the activation the
// excitation, the MTU speed from the step's length change. Its agreement with OpenSim is
// tests/opensim/rigidTendon.test.ts.
import { describe, expect, it } from 'vitest';
import { createMuscleModelOutput } from '../../../../src/model/muscle/model.ts';
import { RigidTendonModel } from '../../../../src/model/muscle/rigidTendon/model.ts';
import { loadFixtureModel } from '../../../helpers/model.ts';

const muscle = loadFixtureModel('block_hanging_RigidTendonMuscle').muscles[0]!;

describe('RigidTendonModel', () => {
  it('steps to the force evaluate gives at the step’s MTU speed, the activation the excitation', () => {
    if (muscle.model !== 'RigidTendonMuscle') throw new Error('not a RigidTendonMuscle');
    const m = new RigidTendonModel(muscle);
    const stepped = createMuscleModelOutput();
    const direct = createMuscleModelOutput();
    const s = m.createState(0.2, 0.25);
    m.step(s, 0.7, 0.252, 0.002, stepped);
    m.evaluate(0.7, 0, 0.252, 1, direct);
    expect(s.activation).toBe(0.7);
    expect(stepped.fiberVelocity).toBeCloseTo(1, 12);
    expect(stepped.tendonForce).toBeCloseTo(direct.tendonForce, 9);
    // Lengthening raises the force above the isometric one (f_V > 1). An MTU shorter than the tendon leaves the
    // fiber at length 0, where OpenSim's default active curve still gives 0.092 (so does the fixture's state).
    m.evaluate(0.7, 0, 0.252, 0, direct);
    expect(stepped.tendonForce).toBeGreaterThan(direct.tendonForce);
    m.evaluate(0.7, 0, 0.09, 0, direct);
    expect(direct.fiberLength).toBe(0);
    expect(direct.tendonForce).toBeCloseTo(0.7 * direct.activeForceLength * muscle.maxIsometricForce, 12);
    expect(m.rigidTendon).toBe(true);
    expect(m.activationDerivative()).toBe(0);
  });
});
