// SmoothSphereHalfSpaceForce contact simulated body for body against OpenSim 4.6's forward dynamics of the same
// file (tests/fixtures/opensim/smooth_contact.json, scripts/reference/smooth_contact.py; OpenSim's
// Runge-Kutta-Merson at accuracy 1e-9, 1.5 s): opensim-core's bouncing ball (a 0.5 m sphere, stiffness 1e4)
// dropped from 1 m onto its floor, bouncing and settling, and launched sliding and spinning on it (friction).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
interface Run {
  initial: Record<string, number>;
  speeds: Record<string, number>;
  columns: string[];
  rows: number[][];
}
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/smooth_contact.json'), 'utf8')) as {
  forward: { ball: Run; sliding_ball: Run };
};
const FILE = 'BouncingBall_SmoothSphereHalfSpace.osim';

/** Every coordinate's worst error over the run (rad, m), sampled as OpenSim's, and where. */
async function compare(run: Run): Promise<{ worst: number; at: string }> {
  const model = parseOsim(readFileSync(here(`../fixtures/opensim/contact/${FILE}`), 'utf8'), FILE);
  const sim = await ModelSimulation.create(model, { initialPose: run.initial, initialSpeeds: run.speeds });
  const index = run.columns.slice(1).map((n) => sim.coordinateNames.indexOf(n));
  const steps = Math.round(0.01 / sim.dt);
  let worst = 0;
  let at = '';
  for (const row of run.rows.slice(1)) {
    sim.step(steps);
    const q = sim.coordinates();
    index.forEach((i, k) => {
      const e = Math.abs(q[i]! - row[k + 1]!);
      if (e > worst) {
        worst = e;
        at = `${run.columns[k + 1]} at ${row[0]!.toFixed(2)} s`;
      }
    });
  }
  sim.free();
  return { worst, at };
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
