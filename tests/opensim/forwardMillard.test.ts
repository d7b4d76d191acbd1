// Agreement with OpenSim 4.6 forward dynamics with Millard2012EquilibriumMuscles (tests/fixtures/opensim/
// forward_millard.json, scripts/reference/forward_millard.py: OpenSim's own gait2392_millard2012muscle.osim,
// pelvis, lumbar, subtalar and mtp locked, the six constant-excitation patterns of forward.json, 2 s): the mean of
// the last 0.5 s of hip flexion, knee and ankle on both sides, OpenSim's clipped to the coordinate ranges
// (tests/helpers/forward.ts). The issue asks for 5 deg; the worst reached is 0.92 deg (iliopsoas, hip flexion R),
// so the bound sits just above it.
import { describe, expect, it } from 'vitest';
import { musclesFor } from '../../src/model/muscle/choice.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { lastHalfSecondErrors, readForwardFixture } from '../helpers/forward.ts';
import { loadRepoMillardModel, loadRepoModel } from '../helpers/model.ts';

const fixture = readForwardFixture('forward_millard.json');
const thelenFixture = readForwardFixture('forward.json');
const TOLERANCE_DEG = 1;

describe('agreement with OpenSim forward dynamics, Millard2012EquilibriumMuscle', () => {
  const model = loadRepoModel();
  const muscles = musclesFor('millard', model, loadRepoMillardModel());

  it('is OpenSim 4.6 on its Millard gait2392, with the Thelen fixture patterns', () => {
    expect(fixture.opensim_version.startsWith('4.6')).toBe(true);
    expect(fixture.model).toBe('gait2392_millard2012muscle.osim');
    expect(fixture.patterns.map((p) => [p.name, p.excitations])).toEqual(
      thelenFixture.patterns.map((p) => [p.name, p.excitations]),
    );
  });

  for (const pattern of fixture.patterns) {
    it(`${pattern.name}: last 0.5 s means within ${TOLERANCE_DEG} deg`, async () => {
      // The preset sets only the body here (gait2392's own masses and gravity): Millard muscles take no preset.
      const sim = await Simulation.create(model, {
        preset: 'opensim',
        pelvis: 'fixed',
        lockLumbar: true,
        excitations: pattern.excitations,
        muscles,
      });
      for (const e of lastHalfSecondErrors(sim, model, fixture, pattern)) {
        expect(
          Math.abs(e.ours - e.reference),
          `${e.coordinate}: ${e.ours.toFixed(2)} vs ${e.reference.toFixed(2)}`,
        ).toBeLessThan(TOLERANCE_DEG);
      }
    });
  }
});
