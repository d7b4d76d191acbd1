// Standing targets beyond the muscles' strength: the controller says which coordinate its muscles cannot carry,
// by how much, and keeps saying it once the body has given way.
import { describe, expect, it } from 'vitest';
import { PoseController } from '../../src/control/poseController.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();

describe('muscles short of what standing needs', () => {
  it('a full knee bend standing (seed constants) is said to fall short, and stays said after the fall', async () => {
    const sim = await Simulation.create(model, { preset: 'seed', pelvis: 'free' });
    try {
      const c = new PoseController(model, sim, { balance: 'stance' });
      c.setTargets({ knee_angle_r: -2.0944, knee_angle_l: -2.0944 });
      const said: { t: number; message: string | null }[] = [];
      const com = new Float64Array(6);
      const start = sim.centreOfMass(new Float64Array(6))[1]!;
      for (let i = 0; i < Math.round(2 / sim.dt); i++) {
        c.step(1);
        const p = c.stance!.problem;
        if (p !== (said.at(-1)?.message ?? null)) said.push({ t: sim.time, message: p });
      }
      // Measured: said at 0.954 s (the left knee 144 N m short of 256), the COM at 0.17 of its height by 2 s.
      expect(said).toHaveLength(1);
      expect(said[0]!.t).toBeGreaterThan(0.5);
      expect(said[0]!.t).toBeLessThan(1.2);
      expect(said[0]!.message).toMatch(
        /^the muscles fall short of what standing at these targets needs: knee_angle_[rl] gets \d+ N m less than the \d+ N m wanted, its muscles at the most they can give \(for 0\.5 s\): the body sinks and may give way$/,
      );
      expect(sim.centreOfMass(com)[1]! / start).toBeLessThan(0.3);
      // New targets clear it.
      c.setTargets({ knee_angle_r: 0 });
      expect(c.stance!.problem).toBeNull();
    } finally {
      sim.free();
    }
  });

  it('the squat never falls short', async () => {
    const sim = await Simulation.create(model, { preset: 'seed', pelvis: 'free' });
    try {
      const c = new PoseController(model, sim, { balance: 'stance' });
      c.setTargets({
        hip_flexion_r: 0.7854,
        knee_angle_r: -1.0472,
        hip_flexion_l: 0.7854,
        knee_angle_l: -1.0472,
      });
      for (let i = 0; i < Math.round(2 / sim.dt); i++) {
        c.step(1);
        expect(c.stance!.problem).toBeNull();
      }
    } finally {
      sim.free();
    }
  });
});
