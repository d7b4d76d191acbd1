// Agreement with OpenSim 4.6 forward dynamics (tests/fixtures/opensim/forward.json: gait2392, pelvis, lumbar,
// subtalar and mtp locked, constant excitations, 2 s): the mean of the last 0.5 s of hip flexion, knee and
// ankle on both sides within 5 deg of OpenSim's, OpenSim's clipped to the coordinate ranges (it has no joint
// limits; the ragdoll has the model's ranges as limits).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { OPENSIM_RULES } from '../../src/model/muscle/rules.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

interface Pattern {
  name: string;
  excitations: Record<string, number>;
  last_half_second_mean: Record<string, number>;
}
const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/forward.json', import.meta.url)), 'utf8'),
) as { settings: { duration_s: number }; patterns: Pattern[] };

const COMPARED = ['hip_flexion', 'knee_angle', 'ankle_angle'].flatMap((c) => [`${c}_r`, `${c}_l`]);
const TOLERANCE_DEG = 5;
const DEG = 180 / Math.PI;

describe('agreement with OpenSim forward dynamics', () => {
  const model = loadRepoModel();
  it('has the six reference patterns', () => {
    expect(fixture.patterns.map((p) => p.name)).toEqual([
      'passive',
      'hamstrings',
      'sartorius_gracilis',
      'iliopsoas',
      'soleus',
      'seed_experiment',
    ]);
  });

  for (const pattern of fixture.patterns) {
    it(`${pattern.name}: last 0.5 s means within ${TOLERANCE_DEG} deg`, async () => {
      // OpenSim's own muscle: the 'opensim' preset, none of the seed's section 4.1 rules, lumbar locked.
      const sim = await Simulation.create(model, {
        preset: 'opensim',
        pelvis: 'fixed',
        lockLumbar: true,
        rules: OPENSIM_RULES,
        excitations: pattern.excitations,
      });
      const index = COMPARED.map((c) => sim.coordinateNames.indexOf(c));
      const steps = Math.round(fixture.settings.duration_s / sim.dt);
      const from = Math.round((fixture.settings.duration_s - 0.5) / sim.dt);
      const sums = new Float64Array(COMPARED.length);
      let n = 0;
      const q = new Float64Array(sim.coordinateNames.length);
      for (let s = 1; s <= steps; s++) {
        sim.step(1);
        if (s > from) {
          sim.coordinates(q);
          index.forEach((k, i) => {
            sums[i]! += q[k]!;
          });
          n++;
        }
      }
      sim.free();
      const errors = COMPARED.map((c, i) => {
        const range = model.coordinates.find((x) => x.name === c)!.range;
        const reference = Math.min(range[1], Math.max(range[0], pattern.last_half_second_mean[c]!));
        return { c, ours: (sums[i]! / n) * DEG, reference: reference * DEG };
      });
      for (const e of errors) {
        expect(
          Math.abs(e.ours - e.reference),
          `${e.c}: ${e.ours.toFixed(2)} vs ${e.reference.toFixed(2)}`,
        ).toBeLessThan(TOLERANCE_DEG);
      }
    });
  }
});
