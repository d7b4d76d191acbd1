// The body actuators' forces against OpenSim 4.6's (tests/fixtures/opensim/body_forces.json, written by
// scripts/reference/body_forces.py on its body_actuators.osim): at 30 seeded states (random coordinates, speeds
// 0, no gravity) each actuator alone at a random control, its generalized forces M udot by coordinate and its
// actuation; the bodies' poses OpenSim had. Two PointActuators (direction and point in the body; both in ground),
// two PointToPointActuators (points in the bodies; in ground), two TorqueActuators (axis in body A against body
// B; in ground against the ground); and the PointToPointActuators read as PistonActuators (OpenSim 4.6 has none:
// opensim-core's CustomActuatorExample defines it with the same law), on their bodies' sockets.
import { describe, expect, it } from 'vitest';
import { addBodyActuatorWrenches, bodyActuatorOnBodies } from '../../../src/model/force/bodyActuator.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import type { AnyModel } from '../../../src/model/schema.ts';
import {
  GeneralizedForcesAt,
  readBodyForcesFixture,
  readBodyForcesModel,
  readBodyForcesXml,
} from '../../helpers/bodyForcesFixture.ts';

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
});
