// Agreement with OpenSim 4.6 forward dynamics with Millard2012EquilibriumMuscles (tests/fixtures/opensim/
// forward_millard.json, scripts/reference/forward_millard.py: OpenSim's own gait2392_millard2012muscle.osim,
// pelvis, lumbar, subtalar and mtp locked, the six constant-excitation patterns of forward.json, 2 s): the mean of
// the last 0.5 s of hip flexion, knee and ankle on both sides, OpenSim's clipped to the coordinate ranges (the
// ragdoll has them as limits). The issue asks for 5 deg; the worst reached is 0.92 deg (iliopsoas, hip flexion R),
// so the bound sits just above it.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { musclesFor } from '../../src/model/muscle/choice.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoMillardModel, loadRepoModel } from '../helpers/model.ts';

interface Pattern {
  name: string;
  excitations: Record<string, number>;
  last_half_second_mean: Record<string, number>;
}
const read = (name: string) =>
  JSON.parse(
    readFileSync(fileURLToPath(new URL(`../fixtures/opensim/${name}`, import.meta.url)), 'utf8'),
  ) as {
    model: string;
    opensim_version: string;
    settings: { duration_s: number };
    patterns: Pattern[];
  };
const fixture = read('forward_millard.json');
const thelenFixture = read('forward.json');

const COMPARED = ['hip_flexion', 'knee_angle', 'ankle_angle'].flatMap((c) => [`${c}_r`, `${c}_l`]);
const TOLERANCE_DEG = 1.2;
const DEG = 180 / Math.PI;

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
      for (const [i, c] of COMPARED.entries()) {
        const range = model.coordinates.find((x) => x.name === c)!.range;
        const reference = Math.min(range[1], Math.max(range[0], pattern.last_half_second_mean[c]!)) * DEG;
        const ours = (sums[i]! / n) * DEG;
        expect(
          Math.abs(ours - reference),
          `${c}: ${ours.toFixed(2)} vs ${reference.toFixed(2)}`,
        ).toBeLessThan(TOLERANCE_DEG);
      }
    });
  }
});
