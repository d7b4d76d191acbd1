// PrescribedForce's forces against OpenSim 4.6's (tests/fixtures/opensim/body_forces.json, written by
// scripts/reference/body_forces.py on its prescribed_force.osim): at 30 seeded states (time in 0..2 s, random
// coordinates, speeds 0, no gravity) each force alone, its generalized forces M udot by coordinate and its record
// (the force in ground); the bodies' poses OpenSim had. Four forces: on an offset frame of the forearm (force and
// torque in that frame, the point in it, six kinds of function of time), on the arm (force and point in ground),
// on the cart at its origin (no point functions, force in its frame) and a torque alone.
import { describe, expect, it } from 'vitest';
import { addPrescribedWrenches, prescribedForceOnBody } from '../../../src/model/force/prescribedForce.ts';
import { WRENCH_STRIDE } from '../../../src/model/kinematics/layout.ts';
import {
  GeneralizedForcesAt,
  readBodyForcesFixture,
  readBodyForcesModel,
} from '../../helpers/bodyForcesFixture.ts';

const FILE = 'prescribed_force.osim';
const fixture = readBodyForcesFixture();
const model = readBodyForcesModel(FILE);

describe('PrescribedForce against OpenSim 4.6', () => {
  for (const f of model.prescribedForces!) {
    it(`gives ${f.name}'s generalized forces and force as OpenSim's at every state`, () => {
      const g = new GeneralizedForcesAt(model);
      const on = prescribedForceOnBody(f, g.index);
      let worst = 0;
      let worstForce = 0;
      const rows = fixture.states[FILE]!;
      for (const row of rows) {
        g.at(row);
        addPrescribedWrenches(on, row.t, g.poses, g.wrenches);
        const alone = row.forces[f.name]!;
        worst = Math.max(worst, g.error(row, alone.generalized));
        const record = alone.record!;
        const force = ['fx', 'fy', 'fz'].map(
          (k) => Object.entries(record).find(([label]) => label.endsWith(`_${f.name}_${k}`))?.[1],
        );
        if (force[0] === undefined) continue;
        const scale = Math.max(...force.map((x) => Math.abs(x!)));
        const at = WRENCH_STRIDE * on.body;
        for (let k = 0; k < 3; k++)
          worstForce = Math.max(worstForce, Math.abs(g.wrenches[at + k]! - force[k]!) / scale);
      }
      expect(rows.length).toBe(30);
      // Measured: within 9.9e-16 of the largest generalized force, the force within 7.3e-16 of its largest
      // component (on_frame; the others 2.9e-16 to 9.6e-16 and 0 to 3.0e-16).
      expect(worst).toBeLessThan(5e-15);
      expect(worstForce).toBeLessThan(3e-15);
    });
  }
});
