// The knee follows gait2392's tibia translation splines: the tibia origin stays within 3 mm of where the
// splines put it at the current angle, over the whole range, at rest and in fast motion.
import { describe, expect, it } from 'vitest';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const MAX_ERROR = 0.003;

describe('knee', () => {
  const model = loadRepoModel();
  const range = model.coordinates.find((c) => c.name === 'knee_angle_r')!.range;

  it('tracks the splines within 3 mm across the range and while swinging fast', async () => {
    let worst = 0;
    const seen = new Set<number>();
    const watch = (sim: Simulation, steps: number) => {
      for (let s = 0; s < steps; s++) {
        sim.step(1);
        for (const e of sim.kneeSplineErrors()) worst = Math.max(worst, e);
        seen.add(Math.round((sim.coordinate('knee_angle_r') * 180) / Math.PI / 10));
      }
    };
    // Start at angles across the range, with the thigh horizontal so gravity swings the shank.
    for (let i = 0; i <= 6; i++) {
      const knee = range[0] + ((range[1] - range[0]) * i) / 6;
      const sim = await Simulation.create(model, {
        initialPose: {
          hip_flexion_r: Math.PI / 2,
          knee_angle_r: knee,
          hip_flexion_l: 0.5,
          knee_angle_l: knee,
        },
      });
      watch(sim, 150);
      sim.free();
    }
    // Full-strength flexion from the extended knee, then full-strength extension.
    const sim = await Simulation.create(model, {});
    sim.setExcitations({ semimem_r: 1, semiten_r: 1, bifemlh_r: 1, bifemsh_r: 1, grac_r: 1, sar_r: 1 });
    watch(sim, 300);
    sim.setExcitations({ vas_med_r: 1, vas_int_r: 1, vas_lat_r: 1, rect_fem_r: 1 }, 0);
    watch(sim, 300);
    sim.free();
    expect(worst).toBeLessThan(MAX_ERROR);
    // The runs covered the knee from full flexion to full extension (10-degree bins).
    expect(Math.min(...seen)).toBeLessThanOrEqual(-11);
    expect(Math.max(...seen)).toBeGreaterThanOrEqual(0);
  });
});
