// PointToPointSpring's forces against OpenSim 4.6's (tests/fixtures/opensim/forces.json, written by
// scripts/reference/forces.py): at each state the bodies' poses OpenSim had, and the force on each body and its
// point in ground that the spring reports there (getRecordValues); the torque about each body's origin follows from
// them. opensim-core's bouncing_block_30000 (block to shank, rest length 0.8 m) and the generator's pendulum spring
// (ground to arm, both points off the origins).
import { describe, expect, it } from 'vitest';
import { addSpringWrenches, springOnBodies } from '../../../src/model/force/pointToPointSpring.ts';
import { POSE_STRIDE, WRENCH_STRIDE } from '../../../src/model/kinematics/layout.ts';
import { readForcesFixture, readForcesModel } from '../../helpers/forcesFixture.ts';
import { bodyStatesInto } from '../../helpers/opensimStates.ts';
import { pointForceError } from '../../helpers/wrenchError.ts';

const fixture = readForcesFixture();

/** The worst force and torque error over the states, relative to the largest force (torque) of each record. */
function compare(file: string): { worst: number; states: number } {
  const model = readForcesModel(file);
  const names = model.bodies.map((b) => b.name);
  const index = (b: string) => (b === 'ground' ? -1 : names.indexOf(b));
  const poses = new Float64Array(POSE_STRIDE * names.length);
  let worst = 0;
  const rows = fixture.states[file]!;
  for (const row of rows) {
    bodyStatesInto(names, row.bodies, poses);
    for (const s of model.springs!) {
      const w = new Float64Array(WRENCH_STRIDE * names.length);
      addSpringWrenches(springOnBodies(s, index), poses, w);
      const want = row.forces[s.name]!;
      for (const body of [s.body1, s.body2]) {
        const i = index(body);
        if (i < 0) continue;
        worst = Math.max(worst, pointForceError(w, i, want, `${s.name}.${body}`, row.bodies[body]!.p));
      }
    }
  }
  return { worst, states: rows.length };
}

describe('PointToPointSpring against OpenSim 4.6', () => {
  // Measured: 0 (both points at the bodies' origins) and 5.8e-15 of the largest component.
  it("gives bouncing_block_30000's spring force as Simbody's TwoPointLinearSpring", () => {
    const { worst, states } = compare('bouncing_block_30000.osim');
    expect(states).toBe(30);
    expect(worst).toBeLessThan(2e-14);
  });

  it("gives the synthetic pendulum's spring force (points off both origins, one on the ground)", () => {
    const { worst, states } = compare('forces_synthetic.osim');
    expect(states).toBe(60);
    expect(worst).toBeLessThan(2e-14);
  });
});
