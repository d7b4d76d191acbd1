// Agreement with OpenSim 4.6 forward dynamics (tests/fixtures/opensim/forward.json: gait2392, pelvis, lumbar,
// subtalar and mtp locked, constant excitations, 2 s): the mean of the last 0.5 s of hip flexion, knee and
// ankle on both sides, OpenSim's clipped to the coordinate ranges (tests/helpers/forward.ts). The issue asked for
// 5 deg; the bounds sit just above the worst reached: 0.89 deg (iliopsoas, hip flexion R) and, in the seed's
// experiment, 2.64 deg (hip flexion R: OpenSim's knee hyperextends past its range there, where the ragdoll's
// limit holds it).
import { describe, expect, it } from 'vitest';
import { OPENSIM_RULES } from '../../src/model/muscle/rules.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { lastHalfSecondErrors, readForwardFixture } from '../helpers/forward.ts';
import { loadRepoModel } from '../helpers/model.ts';

const fixture = readForwardFixture('forward.json');
const tolerance = (pattern: string) => (pattern === 'seed_experiment' ? 2.8 : 1);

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
    it(`${pattern.name}: last 0.5 s means within ${tolerance(pattern.name)} deg`, async () => {
      // OpenSim's own muscle: the 'opensim' preset, none of the seed's section 4.1 rules, lumbar locked.
      const sim = await Simulation.create(model, {
        preset: 'opensim',
        pelvis: 'fixed',
        lockLumbar: true,
        rules: OPENSIM_RULES,
        excitations: pattern.excitations,
      });
      for (const e of lastHalfSecondErrors(sim, model, fixture, pattern)) {
        expect(
          Math.abs(e.ours - e.reference),
          `${e.coordinate}: ${e.ours.toFixed(2)} vs ${e.reference.toFixed(2)}`,
        ).toBeLessThan(tolerance(pattern.name));
      }
    });
  }
});
