// HuntCrossleyForce contact simulated body for body against OpenSim 4.6's forward dynamics of the same files
// (tests/fixtures/opensim/contact.json, scripts/reference/contact.py; OpenSim's Runge-Kutta-Merson at accuracy
// 1e-9): opensim-core's bouncing ball dropped 0.5 m onto its floor, bouncing and coming to rest 2 cm deep, the
// same ball launched sliding and spinning on its floor (initial speeds: friction), and the Python example's
// dynamic walker dropped 1.4 cm onto its tilted platform from rest, stepping on it and collapsing at about 1.6 s
// (its hips to 87 deg).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { type ForwardErrors, type ForwardRun, forwardErrors } from '../helpers/opensimForward.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/contact.json'), 'utf8')) as {
  forward: { ball: ForwardRun; sliding_ball: ForwardRun; walker: ForwardRun };
};

/** Every coordinate's worst error over the run and over its last `tail` s (rad, m), sampled as OpenSim's. */
function compare(file: string, run: ForwardRun, tail: number): Promise<ForwardErrors> {
  const model = parseOsim(readFileSync(here(`../fixtures/opensim/contact/${file}`), 'utf8'), file);
  return forwardErrors(model, run, { initialPose: run.initial, initialSpeeds: run.speeds }, tail);
}

describe('HuntCrossleyForce against OpenSim 4.6', () => {
  it('bounces the ball and rests it on its floor as OpenSim does', async () => {
    const { worst, late } = await compare('BouncingBall_HuntCrossley.osim', fixture.forward.ball, 0.5);
    // Measured: worst 0.19 mm (in the first bounces), 1.1e-5 m over the last 0.5 s as it settles.
    expect(worst).toBeLessThan(2.5e-4);
    expect(late).toBeLessThan(1.5e-5);
  });

  it('walks the dynamic walker onto its platform and lets it fall as OpenSim does', async () => {
    const { worst, late } = await compare('dynamic_walker_example_model.osim', fixture.forward.walker, 0.2);
    // Measured: worst 0.0215 rad (the right hip as the walker collapses at 1.6 s), 1.75e-3 over the last 0.2 s
    // (0.038 and 2.1e-3 at 16 engine steps a step throughout, before they followed the contacts' rates:
    // modelSimulation.ts contactSubstepsFor).
    expect(worst).toBeLessThan(0.025);
    expect(late).toBeLessThan(2e-3);
  });

  it('slides and spins the ball on its floor as OpenSim does', async () => {
    const { worst, late } = await compare(
      'BouncingBall_HuntCrossley.osim',
      fixture.forward.sliding_ball,
      0.5,
    );
    // Measured: 1.25e-3 rad (ball_ry, the angle it has rolled through, at the end), 1.1e-3 before 1.4 s.
    expect(worst).toBeLessThan(1.5e-3);
    expect(late).toBeLessThan(1.5e-3);
  });
});
