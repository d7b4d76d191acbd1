// PointToPointSpring, BushingForce and Ligament simulated body for body against OpenSim 4.6's forward dynamics
// of the same files (tests/fixtures/opensim/forces.json, scripts/reference/forces.py; OpenSim's Runge-Kutta-Merson
// at accuracy 1e-9, 1 s from rest): opensim-core's two bushing test models (a ball on a slider held by a bushing,
// its frames offset and turned in the second), its two toy ligament models (two blocks on a pin, the free block's
// coordinates locked, the pin started at 0.6 rad) and the generator's own model (a pendulum on a spring, a hand on
// a ball joint held by a bushing, a PathSpring over a wrap cylinder, a Ligament of OpenSim's default curve), and
// opensim-core's bouncing_block_30000 without its PointOnLineConstraints and contact (a free block and a two-link
// leg falling, its PointToPointSpring and hip BushingForce acting).
import { describe, expect, it } from 'vitest';
import { readForcesFixture, readForcesModel } from '../helpers/forcesFixture.ts';
import { type ForwardErrors, forwardErrors } from '../helpers/opensimForward.ts';

const fixture = readForcesFixture();

/** Every coordinate's worst error over the run (rad, m), sampled as OpenSim's, and where. */
function compare(file: string): Promise<ForwardErrors> {
  const run = fixture.forward[file]!;
  return forwardErrors(readForcesModel(file), run, { initialPose: run.initial, hold: run.locked });
}

// Measured worst errors over 1 s. The bushing balls swing 1.96 m and 7.4 m at up to 3.1 and 11.7 m/s: the
// fixed step's positions run about half a step (1 ms) ahead of OpenSim's (3.7 mm where |v| dt / 2 is 3.1, and a
// quarter of it at dt = 0.5 ms: symplectic Euler's first step lands dt^2 a from rest where the motion is at
// dt^2 a / 2). The toy ligaments' pin swings as a pendulum (its ligaments slack); the synthetic model's worst is
// the hand's bushing (3000 N/m on 0.5 kg) in its first 0.03 s, while its PathSpring stays wrapped and taut (70-76 N)
// and its Ligament taut (32-35 N); bouncing_block's is its knee, which the spring swings 0.2 rad every 0.2 s (a
// quarter of it at dt = 0.5 ms, the fixed step's as the bushing balls').
const MEASURED: Record<string, number> = {
  'BushingForceModel_30000.osim': 3.75e-3,
  'BushingForceOffsetModel_30000.osim': 1.37e-2,
  'toyLigamentModel.osim': 1.06e-4,
  'std_toyLigamentModelScaled.osim': 5.36e-5,
  'forces_synthetic.osim': 2.47e-3,
  'bouncing_block_30000.osim': 4.86e-2,
};

describe('PointToPointSpring, BushingForce, Ligament and PathSpring against OpenSim 4.6', () => {
  for (const file of Object.keys(fixture.forward)) {
    it(`runs ${file} as OpenSim does (measured ${MEASURED[file]} m or rad)`, async () => {
      const { worst, at } = await compare(file);
      expect(worst, at).toBeLessThan(1.1 * MEASURED[file]!);
    });
  }
});
