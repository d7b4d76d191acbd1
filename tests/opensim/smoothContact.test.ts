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

  it('slides and spins the ball on its floor as OpenSim does', async () => {
    const { worst, at } = await compare(fixture.forward.sliding_ball);
    // Measured: 1.25e-3 rad (ball_ry, the angle it has rolled through, at the end).
    expect(worst, at).toBeLessThan(1.4e-3);
  });
});
