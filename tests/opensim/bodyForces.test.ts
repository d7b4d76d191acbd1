// PrescribedForces and body actuators simulated body for body against OpenSim 4.6's forward dynamics of the same
// files (tests/fixtures/opensim/body_forces.json, scripts/reference/body_forces.py; OpenSim's Runge-Kutta-Merson
// at accuracy 1e-9, 1 s from the default pose at rest under gravity): prescribed_force.osim (an arm and forearm on
// two pins and a cart on a slider, four PrescribedForces of time) and body_actuators.osim (a thigh and shank on
// two pins and a sled on a slider, two PointActuators, two PointToPointActuators and two TorqueActuators at
// constant controls).
import { describe, expect, it } from 'vitest';
import { readBodyForcesFixture, readBodyForcesModel } from '../helpers/bodyForcesFixture.ts';
import { forwardErrors } from '../helpers/opensimForward.ts';

const fixture = readBodyForcesFixture();

// Measured worst errors over 1 s: the forearm (swung 2.1 rad by its frame's force and torque) 8.7e-3 rad at
// 0.96 s, the shank (swung through 2.7 rad by its actuators) 0.025 rad at 0.88 s; a fifth and a quarter of that
// at a 0.5 ms step (the fixed step's error, as the bushing balls' in forces.test.ts: the forces themselves match
// OpenSim's to 1e-14, tests/model/force/prescribedForce.test.ts and bodyActuator.test.ts). After about 1 s both
// double pendulums tumble, where any difference grows (at 2 s 0.5 rad and 37 rad apart).
const MEASURED: Record<string, number> = {
  'prescribed_force.osim': 8.68e-3,
  'body_actuators.osim': 2.48e-2,
};

describe('PrescribedForce and body actuators against OpenSim 4.6', () => {
  for (const file of Object.keys(fixture.forward)) {
    it(`runs ${file} as OpenSim does (measured ${MEASURED[file]} rad or m)`, async () => {
      const run = fixture.forward[file]!;
      const { worst, at } = await forwardErrors(readBodyForcesModel(file), run, {
        initialPose: run.initial,
        excitations: run.controls ?? {},
      });
      expect(worst, at).toBeLessThan(1.1 * MEASURED[file]!);
    });
  }
});
