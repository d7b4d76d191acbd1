// CoordinateLimitForce's law against OpenSim 4.6's calcLimitForce (tests/fixtures/opensim/limit_force.json, written
// by scripts/reference/limit_force.py): a pin coordinate (the file's degrees) and a slider's (metres), at values
// through and past both limits and their transitions, at three speeds.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { limitForce, limitForceSI, simtkStep } from '../../../src/model/force/coordinateLimit.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../../fixtures/opensim/limit_force.json'), 'utf8')) as {
  forces: Record<string, [number, number, number][]>;
};
const model = parseOsim(
  readFileSync(here('../../fixtures/opensim/limit_force_pendulum.osim'), 'utf8'),
  'limit_force_pendulum.osim',
);

describe('CoordinateLimitForce', () => {
  it('reads both forces of the file as written (degrees for the pin)', () => {
    expect(model.limitForces?.map((f) => [f.name, f.coordinate, f.upperLimit, f.transition])).toEqual([
      ['pin_limit', 'q_pin', 10, 4],
      ['slide_limit', 'q_slide', 0.05, 0.01],
    ]);
  });

  it('gives the generalized force OpenSim 4.6 gives, through and past both limits', () => {
    let worst = 0;
    let acting = 0;
    for (const f of model.limitForces!) {
      const rotational = model.coordinates.find((c) => c.name === f.coordinate)!.motionType === 'rotational';
      const law = limitForceSI(f, rotational);
      for (const [q, u, want] of fixture.forces[f.name]!) {
        worst = Math.max(worst, Math.abs(limitForce(law, q, u) - want) / Math.max(1, Math.abs(want)));
        if (want !== 0) acting++;
      }
    }
    expect(acting).toBeGreaterThan(60);
    // Measured 1.4e-14 relative (OpenSim scales by its own degree-to-radian product).
    expect(worst).toBeLessThan(3e-14);
  });

  it("SimTK's step holds its ends, goes up or down, and is the quintic between", () => {
    expect(simtkStep(2, 5, 1, 3, 0)).toBe(2);
    expect(simtkStep(2, 5, 1, 3, 4)).toBe(5);
    expect(simtkStep(2, 5, 1, 3, 2)).toBe(3.5);
    expect(simtkStep(5, 0, -3, -1, -2)).toBe(2.5);
    expect(simtkStep(0, 1, 0, 1, 0.25)).toBeCloseTo(0.103515625, 15);
  });
});
