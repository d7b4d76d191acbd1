// The whole-body QP on one leg with QP_ROBUST_OPTIONS (subtalar feet): opensim's right leg, its targets set after
// 2 s of quiet standing, lifts and holds them, and the options are the isometric forces and the wide integral
// band they name. The 14 cases and their nudges are bench-stance.ts's (--options robust --nudges ...).
import { describe, expect, it } from 'vitest';
import { PoseController, QP_ROBUST_OPTIONS } from '../../src/control/poseController.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const DEG = Math.PI / 180;

describe('WholeBodyQP with QP_ROBUST_OPTIONS', () => {
  it('are isometric muscle forces and the joint integral within 0.6 rad, nothing else', () => {
    expect(QP_ROBUST_OPTIONS).toEqual({ forceVelocity: false, gains: { integralBand: 0.6 } });
  });

  it('holds the right leg up within 5 deg 10 s after its targets are set at 2 s (opensim, subtalar feet)', async () => {
    const sim = await Simulation.create(model, { preset: 'opensim', pelvis: 'free', subtalar: true });
    try {
      const c = new PoseController(model, sim, { ...QP_ROBUST_OPTIONS, balance: 'qp' });
      const targets = { hip_flexion_r: 45 * DEG, knee_angle_r: -60 * DEG };
      const com = new Float64Array(6);
      const start = sim.centreOfMass(com)[1]!;
      let lift = Number.NaN;
      let lowest = 1;
      let worst = 0;
      const setAt = Math.round(2 / sim.dt);
      const steps = Math.round(12 / sim.dt);
      for (let i = 0; i < steps; i++) {
        if (sim.steps === setAt) c.setTargets(targets);
        c.step(1);
        if (Number.isNaN(lift) && c.stance!.support === 'left' && c.stance!.overSupport) lift = sim.time;
        lowest = Math.min(lowest, sim.centreOfMass(com)[1]! / start);
        if (sim.time > 11) {
          for (const [name, want] of Object.entries(targets))
            worst = Math.max(worst, Math.abs(sim.coordinate(name) - want));
        }
      }
      // Measured: the lift 0.85 s after the targets, within 0.71 deg over the last second (the 5 deg
      // here: 2.75 deg under a 0.001 N s backward nudge at 0.5 s with other roundings). The defaults held this
      // case 30.9 deg off before the dynamics' LTL factoring and 0.51 deg after it, other cases 11.9-21.4 off.
      expect(lift - 2).toBeLessThan(1.5);
      expect(lowest).toBeGreaterThan(0.8);
      expect(worst).toBeLessThan(5 * DEG);
    } finally {
      sim.free();
    }
  });
});
