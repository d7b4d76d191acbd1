// The two modes: the pelvis held in the air, or free on the ground plane.
import { describe, expect, it } from 'vitest';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

describe('pelvis modes', () => {
  const model = loadRepoModel();

  it('fixed: the pelvis stays where the model puts it, the legs hang', async () => {
    const sim = await Simulation.create(model, { pelvis: 'fixed' });
    const before = sim.bodyTransforms().slice(0, 7);
    sim.step(500);
    const after = sim.bodyTransforms().slice(0, 7);
    expect(Array.from(after)).toEqual(Array.from(before));
    expect(sim.coordinate('pelvis_ty')).toBeCloseTo(0.95, 6);
    expect(Number.isNaN(sim.groundHeight)).toBe(true);
    sim.free();
  });

  it('free: with no muscle active the body collapses onto the ground and comes to rest on it', async () => {
    const sim = await Simulation.create(model, { pelvis: 'free' });
    const ground = sim.groundHeight;
    expect(Number.isFinite(ground)).toBe(true);
    const start = sim.coordinate('pelvis_ty');
    sim.step(2500);
    const end = sim.coordinate('pelvis_ty');
    expect(end).toBeLessThan(start - 0.4);
    // Nothing sinks into the floor by more than a centimetre.
    const poses = sim.bodyTransforms();
    for (let b = 0; b < sim.bodyNames.length; b++) expect(poses[7 * b + 1]!).toBeGreaterThan(ground - 0.01);
    // At rest.
    const v = sim.bodyVelocities();
    for (let b = 0; b < sim.bodyNames.length; b++) {
      expect(Math.hypot(v[6 * b]!, v[6 * b + 1]!, v[6 * b + 2]!)).toBeLessThan(0.2);
    }
    sim.free();
  });

  it('free: the feet start resting on the ground, with no jolt from the contact', async () => {
    const sim = await Simulation.create(model, { pelvis: 'free' });
    for (let s = 0; s < 10; s++) {
      sim.step(1);
      const v = sim.bodyVelocities();
      for (let b = 0; b < sim.bodyNames.length; b++) {
        expect(Math.hypot(v[6 * b]!, v[6 * b + 1]!, v[6 * b + 2]!)).toBeLessThan(0.3);
      }
    }
    expect(Math.abs(sim.coordinate('pelvis_ty') - 0.95)).toBeLessThan(0.005);
    sim.free();
  });
});
