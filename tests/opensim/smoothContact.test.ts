// SmoothSphereHalfSpaceForce contact simulated body for body against OpenSim 4.6's forward dynamics of the same
// file (tests/fixtures/opensim/smooth_contact.json, scripts/reference/smooth_contact.py; OpenSim's
// Runge-Kutta-Merson at accuracy 1e-9, 1.5 s): opensim-core's bouncing ball (a 0.5 m sphere, stiffness 1e4)
// dropped from 1 m onto its floor, bouncing and settling, and launched sliding and spinning on it (friction).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { type ForwardErrors, type ForwardRun, forwardErrors } from '../helpers/opensimForward.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/smooth_contact.json'), 'utf8')) as {
  forward: { ball: ForwardRun; sliding_ball: ForwardRun };
};
const FILE = 'BouncingBall_SmoothSphereHalfSpace.osim';

/** Every coordinate's worst error over the run (rad, m), sampled as OpenSim's, and where. */
function compare(run: ForwardRun): Promise<ForwardErrors> {
  const model = parseOsim(readFileSync(here(`../fixtures/opensim/contact/${FILE}`), 'utf8'), FILE);
  return forwardErrors(model, run, { initialPose: run.initial, initialSpeeds: run.speeds });
}

describe('SmoothSphereHalfSpaceForce against OpenSim 4.6', () => {
  it('bounces the ball and rests it on its floor as OpenSim does', async () => {
    const { worst, at } = await compare(fixture.forward.ball);
    // Measured: 0.19 mm (ball_ty in its first bounce at 0.32 s).
    expect(worst, at).toBeLessThan(2.2e-4);
  });

  it("springs Moco's running model up from its default pose, its feet deep in the floor, as OpenSim does", async () => {
    // tests/fixtures/opensim/deep_contact.json (scripts/reference/deep_contact.py): OpenSim at accuracy 1e-7, 20 ms.
    const deep = JSON.parse(
      readFileSync(here('../fixtures/opensim/deep_contact.json'), 'utf8'),
    ) as ForwardRun & {
      model: string;
    };
    const file = here(`../fixtures/opensim/contact/${deep.model}`);
    const model = parseOsim(readFileSync(file, 'utf8'), deep.model);
    // Its knees' clamped ranges not held, as OpenSim's forward dynamics does not (held, the knees 0.024 rad off).
    const { worst, at } = await forwardErrors(model, deep, { limitClamped: false });
    // Measured: 6.0e-3 rad (mtp_angle_l at 16 ms): the engine steps follow the contacts' rates (1024 a step
    // here); at 16, 32 or 48 a step it diverged within the first step.
    expect(worst, at).toBeLessThan(7e-3);
  });

  it('slides and spins the ball on its floor as OpenSim does', async () => {
    const { worst, at } = await compare(fixture.forward.sliding_ball);
    // Measured: 1.25e-3 rad (ball_ry, the angle it has rolled through, at the end).
    expect(worst, at).toBeLessThan(1.4e-3);
  });
});
