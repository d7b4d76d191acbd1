// The body actuators' forces against OpenSim 4.6's (tests/fixtures/opensim/body_forces.json, written by
// scripts/reference/body_forces.py on its body_actuators.osim): at 30 seeded states (random coordinates, speeds
// 0, no gravity) each actuator alone at a random control, its generalized forces M udot by coordinate and its
// actuation; the bodies' poses OpenSim had. Two PointActuators (direction and point in the body; both in ground),
// two PointToPointActuators (points in the bodies; in ground), two TorqueActuators (axis in body A against body
// B; in ground against the ground); and the PointToPointActuators read as PistonActuators (OpenSim 4.6 has none:
// opensim-core's CustomActuatorExample defines it with the same law), on their bodies' sockets; and the example's
// ControllableSpring (neither in OpenSim 4.6: its law is a PointToPointSpring's of stiffness optimalForce *
// control) against OpenSim's records of the PointToPointSprings of forces.json (scripts/reference/forces.py).
import { describe, expect, it } from 'vitest';
import { addBodyActuatorWrenches, bodyActuatorOnBodies } from '../../../src/model/force/bodyActuator.ts';
import { POSE_STRIDE, WRENCH_STRIDE } from '../../../src/model/kinematics/layout.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import type { AnyModel, BodyActuator } from '../../../src/model/schema.ts';
import {
  GeneralizedForcesAt,
  readBodyForcesFixture,
  readBodyForcesModel,
  readBodyForcesXml,
} from '../../helpers/bodyForcesFixture.ts';
import { readForcesFixture, readForcesModel } from '../../helpers/forcesFixture.ts';
import { bodyStatesInto } from '../../helpers/opensimStates.ts';
import { pointForceError } from '../../helpers/wrenchError.ts';

const FILE = 'body_actuators.osim';
const fixture = readBodyForcesFixture();
const model = readBodyForcesModel(FILE);

/** The file's PointToPointActuators written as PistonActuators, their bodies as 4.x frame sockets. */
const pistons: AnyModel = parseOsim(
  readBodyForcesXml(FILE).replace(
    /<PointToPointActuator name="(\w+)">([\s\S]*?)<\/PointToPointActuator>/g,
    (_, name: string, body: string) =>
      `<PistonActuator name="${name}">${body
        .replace(/<bodyA>(\w+)<\/bodyA>/, '<socket_frameA>/bodyset/$1</socket_frameA>')
        .replace(/<bodyB>(\w+)<\/bodyB>/, '<socket_frameB>/bodyset/$1</socket_frameB>')}</PistonActuator>`,
  ),
  FILE,
);

/** The worst generalized-force error (relative) and tension error (N) of an actuator over the states. */
function compare(m: AnyModel, name: string): { worst: number; tension: number } {
  const g = new GeneralizedForcesAt(m);
  const a = m.bodyActuators!.find((x) => x.name === name)!;
  const on = bodyActuatorOnBodies(a, g.index);
  let worst = 0;
  let tension = 0;
  for (const row of fixture.states[FILE]!) {
    g.at(row);
    const alone = row.forces[name]!;
    const t = addBodyActuatorWrenches(on, alone.control!, g.poses, g.wrenches);
    tension = Math.max(tension, Math.abs(t - alone.actuation!));
    worst = Math.max(worst, g.error(row, alone.generalized));
  }
  return { worst, tension };
}

describe('body actuators against OpenSim 4.6', () => {
  for (const a of model.bodyActuators!) {
    it(`gives ${a.name}'s generalized forces and tension as OpenSim's at every state`, () => {
      const { worst, tension } = compare(model, a.name);
      // Measured: the tension exact (optimalForce * control, also outside push_global's control bounds, which
      // OpenSim's computeActuation does not apply); the generalized forces within 3.3e-15 of the largest
      // (push_local; the others 3.4e-16 to 2.2e-15).
      expect(tension).toBe(0);
      expect(worst).toBeLessThan(1e-14);
    });
  }

  it('gives the PointToPointActuators read as PistonActuators the same forces, to the bit', () => {
    const twoPoints = model.bodyActuators!.filter((a) => a.kind === 'twoPoints');
    expect(twoPoints.map((a) => a.name)).toEqual(['p2p_local', 'p2p_global']);
    for (const a of twoPoints) {
      const piston = pistons.bodyActuators!.find((x) => x.name === a.name)!;
      expect(piston).toEqual({ ...a, className: 'PistonActuator' });
      expect(compare(pistons, a.name)).toEqual(compare(model, a.name));
    }
  });

  it("gives a ControllableSpring the force of OpenSim's PointToPointSpring of its stiffness at every state", () => {
    const springs = readForcesFixture();
    let worst = 0;
    let compared = 0;
    for (const file of ['bouncing_block_30000.osim', 'forces_synthetic.osim']) {
      const m = readForcesModel(file);
      const names = m.bodies.map((b) => b.name);
      const index = (b: string) => (b === 'ground' ? -1 : names.indexOf(b));
      const poses = new Float64Array(POSE_STRIDE * names.length);
      for (const sp of m.springs!) {
        // Half the stiffness as the control of an optimal force twice it.
        const a: BodyActuator = {
          kind: 'twoPoints',
          className: 'ControllableSpring',
          name: sp.name,
          bodyA: sp.body1,
          pointA: sp.point1,
          bodyB: sp.body2,
          pointB: sp.point2,
          pointsAreGlobal: false,
          restLength: sp.restLength,
          optimalForce: 2 * sp.stiffness,
        };
        const on = bodyActuatorOnBodies(a, index);
        for (const row of springs.states[file]!) {
          bodyStatesInto(names, row.bodies, poses);
          const w = new Float64Array(WRENCH_STRIDE * names.length);
          addBodyActuatorWrenches(on, 0.5, poses, w);
          const want = row.forces[sp.name]!;
          for (const body of [sp.body1, sp.body2]) {
            const i = index(body);
            if (i < 0) continue;
            worst = Math.max(worst, pointForceError(w, i, want, `${sp.name}.${body}`, row.bodies[body]!.p));
            compared++;
          }
        }
      }
    }
    expect(compared).toBe(120);
    // Measured: 5.8e-15 of the largest component, as our PointToPointSpring's (pointToPointSpring.test.ts).
    expect(worst).toBeLessThan(2e-14);
  });
});
