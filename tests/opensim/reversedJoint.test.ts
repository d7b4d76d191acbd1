// A reversed joint (an OpenSim 2.x document's <reverse>true</reverse>, which OpenSim 4.6 converts by swapping the
// joint's frames; src/model/osim/upgrade.ts reverseJoint) against OpenSim 4.6's forward dynamics of the same file
// (tests/fixtures/opensim/reversed_joint.json, scripts/reference/reversed_joint.py).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { parseOsim } from '../../src/model/osim/parse.ts';
import { ModelSimulation } from '../../src/sim/modelSimulation.ts';
import { forwardErrors } from '../helpers/opensimForward.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../fixtures/opensim/reversed_joint.json'), 'utf8')) as {
  model: string;
  forward: { columns: string[]; rows: number[][] };
};

describe('a reversed joint against OpenSim 4.6', () => {
  it("swings opensim-core's double pendulum of a reversed second pin as OpenSim does", async () => {
    const file = fixture.model;
    const model = parseOsim(readFileSync(here(`../fixtures/opensim/${file}`), 'utf8'), file);
    const { columns, rows } = fixture.forward;
    // The start: the file's default pose (read back from the engine's single-precision poses).
    const sim = await ModelSimulation.create(model, { limitClamped: false });
    columns.slice(1).forEach((n, k) => {
      const q = sim.coordinates()[sim.description.tree.coordinateIndex.get(n)!]!;
      expect(Math.abs(q - rows[0]![k + 1]!)).toBeLessThan(3e-8);
    });
    sim.free();
    const { worst } = await forwardErrors(model, fixture.forward, { limitClamped: false });
    // It swings: the second pin through more than 2 rad.
    const q2 = rows.map((r) => r[2]!);
    expect(Math.max(...q2) - Math.min(...q2)).toBeGreaterThan(2);
    // Measured 0.0175 rad worst over 2 s (the 2 ms step's error on a double pendulum; the pin turned the wrong
    // way the swing would be another).
    expect(worst).toBeLessThan(0.02);
  });
});
