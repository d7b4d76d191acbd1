// A pendulum on a pin falling onto a CoordinateLimitForce's lower limit, simulated body for body, against OpenSim
// 4.6's forward dynamics of the same file (tests/fixtures/opensim/limit_force.json, limit_force_pendulum.osim;
// scripts/reference/limit_force.py): released horizontal, it swings down past -30 deg into the limit's spring,
// rebounds and settles where the spring holds its weight.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/limit_force.json'), 'utf8')) as {
  pendulum: { rows: [number, number][] };
};
const DEG = 180 / Math.PI;

describe('CoordinateLimitForce against OpenSim 4.6', () => {
  it('stops a falling pendulum at its lower limit as OpenSim does', async () => {
    const model = parseOsim(
      readFileSync(here('../fixtures/opensim/limit_force_pendulum.osim'), 'utf8'),
      'limit_force_pendulum.osim',
    );
    const sim = await ModelSimulation.create(model);
    const pin = sim.description.tree.coordinateIndex.get('q_pin')!;
    const steps = Math.round(0.01 / sim.dt);
    let worst = 0;
    let late = 0;
    let lateOurs = 0;
    let lateTheirs = 0;
    let lowest = 0;
    for (const [t, want] of fixture.pendulum.rows.slice(1)) {
      sim.step(steps);
      const got = sim.coordinates()[pin]!;
      worst = Math.max(worst, Math.abs(got - want));
      lowest = Math.min(lowest, want);
      if (t > 1.5 - 1e-9) {
        late++;
        lateOurs += got;
        lateTheirs += want;
      }
    }
    sim.free();
    // The limit at -30 deg acts: OpenSim's rod dips past it and rests beyond it.
    expect(lowest * DEG).toBeLessThan(-32);
    // Measured: OpenSim's rod dips to -37.9 deg and rests at -31.96; our mean over the last 0.5 s is 0.023 deg off
    // its, the worst sample 3.33 deg (in the fast first swing, where a step's timing shows).
    expect(Math.abs((lateOurs - lateTheirs) / late) * DEG).toBeLessThan(0.03);
    expect(worst * DEG).toBeLessThan(3.5);
  });
});
