// The head-arms-trunk split keeps gait2392's torso mass and centre of mass; the split parts are placed where
// de Leva's ratios put them.
import { describe, expect, it } from 'vitest';
import { buildRagdollSpec } from '../../../src/model/ragdoll/spec.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const UPPER = ['torso', 'head', 'humerus_r', 'forearm_r', 'humerus_l', 'forearm_l'];

describe('upper body split', () => {
  const model = loadRepoModel();
  const hat = model.bodies.find((b) => b.name === 'torso')!;

  for (const totalMass of [undefined, 86]) {
    it(`keeps the torso's mass and centre of mass (${totalMass ?? 'model'} kg)`, () => {
      const spec = buildRagdollSpec(model, totalMass === undefined ? {} : { totalMass });
      const scale =
        (totalMass ?? model.bodies.reduce((s, b) => s + b.mass, 0)) /
        model.bodies.reduce((s, b) => s + b.mass, 0);
      const torso = spec.bodies.find((b) => b.name === 'torso')!;
      // Every part's centre of mass in the torso frame (all frames are parallel to it at the default pose).
      let mass = 0;
      const moment = [0, 0, 0];
      for (const name of UPPER) {
        const b = spec.bodies.find((x) => x.name === name)!;
        const c = b.mass.com;
        const origin = b.pose.translation;
        const t = torso.pose.translation;
        const p = [origin.x - t.x + c.x, origin.y - t.y + c.y, origin.z - t.z + c.z];
        mass += b.mass.mass;
        for (let k = 0; k < 3; k++) moment[k]! += b.mass.mass * p[k]!;
      }
      expect(mass).toBeCloseTo(hat.mass * scale, 10);
      const com = moment.map((m) => m / mass);
      expect(com[0]).toBeCloseTo(hat.massCenter[0], 10);
      expect(com[1]).toBeCloseTo(hat.massCenter[1], 10);
      expect(com[2]).toBeCloseTo(hat.massCenter[2], 10);
    });
  }

  it('gives the head and arms de Leva 1996 mass fractions of the HAT', () => {
    const spec = buildRagdollSpec(model);
    const m = (name: string) => spec.bodies.find((b) => b.name === name)!.mass.mass;
    const hatPercent = 6.94 + 43.46 + 2 * (2.71 + 1.62 + 0.61);
    expect(m('head')).toBeCloseTo((hat.mass * 6.94) / hatPercent, 10);
    expect(m('humerus_r')).toBeCloseTo((hat.mass * 2.71) / hatPercent, 10);
    expect(m('forearm_l')).toBeCloseTo((hat.mass * (1.62 + 0.61)) / hatPercent, 10);
    // Arms hang below the shoulders, the head sits above the neck.
    const pose = (name: string) => spec.bodies.find((b) => b.name === name)!.pose.translation;
    expect(pose('forearm_r').y).toBeLessThan(pose('humerus_r').y);
    expect(pose('head').y).toBeGreaterThan(pose('humerus_r').y);
  });

  it("scales every mass to the seed total of 86 kg and keeps the leg bodies the model's", () => {
    const spec = buildRagdollSpec(model, { totalMass: 86 });
    expect(spec.totalMass).toBeCloseTo(86, 10);
    const femur = spec.bodies.find((b) => b.name === 'femur_r')!;
    const modelFemur = model.bodies.find((b) => b.name === 'femur_r')!;
    expect(femur.mass.mass).toBeCloseTo((modelFemur.mass * 86) / 75.1646, 3);
    expect(femur.mass.com.y).toBeCloseTo(modelFemur.massCenter[1], 12);
    const foot = spec.bodies.find((b) => b.name === 'foot_r')!;
    const parts = ['talus_r', 'calcn_r', 'toes_r'].map((n) => model.bodies.find((b) => b.name === n)!.mass);
    expect(foot.mass.mass).toBeCloseTo(((parts[0]! + parts[1]! + parts[2]!) * 86) / 75.1646, 3);
  });
});
