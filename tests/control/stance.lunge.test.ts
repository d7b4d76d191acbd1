// Standing one foot ahead of the other (the Simulation's stride): the stance keeps both feet down, where a level
// pelvis would have planned a lift (the legs' angles differ, so tilting the pelvis moves one foot above the
// other), and takes the lunge the Pose folder offers, muscles only.
import { describe, expect, it } from 'vitest';
import { PoseController } from '../../src/control/poseController.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { NAMED_POSES } from '../../src/ui/poses.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const DEG = Math.PI / 180;
const lunge = NAMED_POSES.find((p) => p.id === 'lunge')!;

describe('a split stance', () => {
  it.each(['seed', 'opensim'] as const)('takes the lunge on both feet (%s constants)', async (preset) => {
    const sim = await Simulation.create(model, { preset, pelvis: 'free', stride: lunge.stride! });
    try {
      const c = new PoseController(model, sim, { balance: 'stance' });
      c.setTargets(lunge.targets);
      const com = new Float64Array(6);
      const start = sim.centreOfMass(new Float64Array(6));
      let lowest = 1;
      let worst = 0;
      for (let i = 0; i < Math.round(4 / sim.dt); i++) {
        c.step(1);
        expect(c.stance!.support).toBe('both');
        lowest = Math.min(lowest, sim.centreOfMass(com)[1]! / start[1]!);
        if (sim.time > 3) {
          for (const [name, value] of Object.entries(lunge.targets)) {
            worst = Math.max(worst, Math.abs(sim.coordinate(name) - value));
          }
        }
      }
      // Measured over 3..4 s: 0.32 / 0.33 deg off, the COM down to 0.986 of its height, 0.9 / 1.4 cm from its
      // start (seed / opensim).
      expect(c.stance!.problem).toBeNull();
      expect(worst).toBeLessThan(0.45 * DEG);
      expect(lowest).toBeGreaterThan(0.98);
      expect(Math.hypot(com[0]! - start[0]!, com[2]! - start[2]!)).toBeLessThan(0.02);
    } finally {
      sim.free();
    }
  });
});
