// The pose controller's API: targets, what it does to the simulation (excitations only), reset, determinism.
import { describe, expect, it } from 'vitest';
import type { Plant } from '../../src/control/plant.ts';
import { PoseController } from '../../src/control/poseController.ts';
import { musclesFor } from '../../src/model/muscle/choice.ts';
import { poseCoordinates } from '../../src/model/ragdoll/poseCoordinates.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoMillardModel, loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();

/** The simulation, as the controller's Plant, behind a proxy that records every method called on it. */
function recorded(sim: Simulation): { sim: Plant; calls: Set<string> } {
  const calls = new Set<string>();
  // The Simulation satisfies the controller's Plant interface (checked here by the compiler).
  const plant: Plant = sim;
  const proxy = new Proxy(plant, {
    get(target, key, receiver) {
      const value = Reflect.get(target, key, receiver);
      if (typeof value !== 'function') return value;
      return (...args: unknown[]) => {
        calls.add(String(key));
        return (value as (...a: unknown[]) => unknown).apply(target, args);
      };
    },
  });
  return { sim: proxy, calls };
}

describe('PoseController', () => {
  it('controls every muscle-driven coordinate of the ragdoll: hips, knees, ankles, lumbar', async () => {
    const sim = await Simulation.create(model);
    try {
      const c = new PoseController(model, sim);
      expect(c.coordinates).toEqual([
        ...['r', 'l'].flatMap((s) =>
          ['hip_flexion', 'hip_adduction', 'hip_rotation', 'knee_angle', 'ankle_angle'].map(
            (n) => `${n}_${s}`,
          ),
        ),
        'lumbar_extension',
        'lumbar_bending',
        'lumbar_rotation',
      ]);
    } finally {
      sim.free();
    }
  });

  it('tells the page the same coordinates without a simulation, with the ragdoll ranges', async () => {
    const sim = await Simulation.create(model);
    try {
      const list = poseCoordinates(model);
      expect(list.map((c) => c.name)).toEqual(new PoseController(model, sim).coordinates);
      const range = (name: string) => list.find((c) => c.name === name)!.range;
      const knee = model.coordinates.find((c) => c.name === 'knee_angle_r')!.range;
      expect(range('knee_angle_r')).toEqual(knee);
      // Hip adduction is cut to +-78 deg by the ragdoll (gait2392 allows +-120).
      expect(range('hip_adduction_l')[1]).toBeCloseTo((78 * Math.PI) / 180, 12);
    } finally {
      sim.free();
    }
  });

  it('acts on the plant only by setting excitations, and they are the ones it returns', async () => {
    const real = await Simulation.create(model);
    try {
      const { sim, calls } = recorded(real);
      const c = new PoseController(model, sim);
      c.setTargets({ knee_angle_r: -1 });
      const seen = new Set<string>();
      for (let i = 0; i < 20; i++) {
        calls.clear();
        const u = c.tick();
        for (const k of calls) seen.add(k);
        expect(Array.from(real.excitations)).toEqual(Array.from(u));
        real.step(2);
      }
      const reads = [
        'coordinates',
        'coordinateSpeeds',
        'bodyTransforms',
        'muscleGeometry',
        'fiberLengths',
        'activations',
      ];
      expect([...seen].sort()).toEqual([...reads, 'setExcitationValues'].sort());
      for (const u of c.excitations) {
        expect(u).toBeGreaterThanOrEqual(0.01);
        expect(u).toBeLessThanOrEqual(1);
      }
    } finally {
      real.free();
    }
  });

  it('merges targets, clamps them to the ranges, holds the rest where the first tick found them', async () => {
    const sim = await Simulation.create(model, { initialPose: { hip_flexion_l: 0.3 } });
    try {
      const c = new PoseController(model, sim);
      c.setTargets({ knee_angle_r: -1 });
      c.setTargets({ ankle_angle_r: 0.1, knee_angle_l: 5 });
      expect(c.targets).toEqual({ knee_angle_r: -1, ankle_angle_r: 0.1, knee_angle_l: expect.any(Number) });
      // gait2392's knee range ends at 10 deg.
      expect(c.targets.knee_angle_l).toBeCloseTo(0.174533, 5);
      c.tick();
      expect(Object.keys(c.targets)).toHaveLength(13);
      expect(c.targets.hip_flexion_l).toBeCloseTo(0.3, 5);
      expect(c.targets.lumbar_extension).toBeCloseTo(0, 5);
      expect(() => c.setTargets({ elbow_flex_r: 1 })).toThrow(/not a muscle-driven coordinate/);
      expect(() => c.setTargets({ pelvis_tilt: 0 })).toThrow(/not a muscle-driven coordinate/);
      expect(() => c.setTargets({ knee_angle_r: Number.NaN })).toThrow(/finite/);
    } finally {
      sim.free();
    }
  });

  it('starts again after Simulation.reset(), holding the new start', async () => {
    const sim = await Simulation.create(model, { initialPose: { knee_angle_r: -0.5 } });
    try {
      const c = new PoseController(model, sim);
      c.setTargets({ hip_flexion_r: 0.4 });
      c.step(500);
      sim.reset();
      c.reset();
      c.step(500);
      expect(sim.coordinate('hip_flexion_r')).toBeCloseTo(0.4, 1);
      expect(sim.coordinate('knee_angle_r')).toBeCloseTo(-0.5, 1);
      c.holdCurrentPose();
      const held = c.targets;
      expect(held.hip_flexion_r).toBeCloseTo(sim.coordinate('hip_flexion_r'), 9);
    } finally {
      sim.free();
    }
  });

  it('is deterministic: the same targets give the same state, bit for bit', async () => {
    const hashes: string[] = [];
    for (let run = 0; run < 2; run++) {
      const sim = await Simulation.create(model, { preset: 'opensim' });
      try {
        const c = new PoseController(model, sim);
        c.setTargets({ knee_angle_l: -0.8, ankle_angle_r: -0.2 });
        c.step(300);
        hashes.push(sim.stateHash());
      } finally {
        sim.free();
      }
    }
    expect(hashes[0]).toBe(hashes[1]);
  });

  for (const name of ['millard', 'degroote'] as const) {
    it(`drives ${name} muscles as well: the right knee to -60 deg in 3 s (fixed pelvis)`, async () => {
      const muscles = musclesFor(name, model, loadRepoMillardModel());
      const sim = await Simulation.create(model, { preset: 'opensim', muscles });
      try {
        const c = new PoseController(model, sim);
        c.setTargets({ knee_angle_r: -Math.PI / 3 });
        c.step(1500);
        // Measured: within 0.01 deg of the target for both.
        expect(Math.abs(sim.coordinate('knee_angle_r') + Math.PI / 3)).toBeLessThan(0.5 * (Math.PI / 180));
      } finally {
        sim.free();
      }
    });
  }
});
