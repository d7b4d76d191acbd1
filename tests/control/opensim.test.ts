// Agreement with OpenSim 4.6's StaticOptimization (tests/fixtures/opensim/static_optimization.json: gait2392,
// pelvis, subtalar and mtp locked, activation exponent 2, use_muscle_physiology, 5 held poses).
// The comparison copies OpenSim's muscle assumptions (src/control/muscleForce.ts rigidTendonForce: a rigid
// tendon at its slack length, isometric, no passive fiber force, bounds [0.01, 1]). The pose controller's
// own activations in the simulation also balance the passive fiber forces OpenSim's analysis leaves out (it
// overrides each muscle's whole force with a * fOpt), so they are higher where muscles are stretched; this
// file checks the optimisation and the statics it rests on.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { holdTorques, modelStaticOptimization } from '../../src/control/modelStatics.ts';
import { createLinearForces, rigidTendonForce } from '../../src/control/muscleForce.ts';
import { PoseController } from '../../src/control/poseController.ts';
import { StaticOptimizer } from '../../src/control/staticOptimization.ts';
import { muscleParams } from '../../src/model/muscle/params.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

interface Pose {
  label: string;
  coordinates: Record<string, number>;
  activations: Record<string, number>;
  optimal_force: Record<string, number>;
  sum_squared_activations: number;
  hold_torques: Record<string, number>;
}
const fixture = JSON.parse(
  readFileSync(
    fileURLToPath(new URL('../fixtures/opensim/static_optimization.json', import.meta.url)),
    'utf8',
  ),
) as {
  settings: { free_coordinates: string[]; control_bounds: Record<string, [number, number]> };
  poses: Pose[];
};
const FREE = fixture.settings.free_coordinates;

describe('static optimisation against OpenSim 4.6', () => {
  const model = loadRepoModel();

  it('has the five held poses and OpenSim bounds of [0.01, 1] for every muscle', () => {
    expect(fixture.poses.map((p) => p.label)).toEqual([
      'stand_straight',
      'knee_60_r',
      'hip_30_r',
      'ankle_plantar_10_r',
      'hip_40_knee_90_l',
    ]);
    for (const m of model.muscles) {
      expect(fixture.settings.control_bounds[m.name]).toEqual([
        muscleParams(m, 'opensim').minimumActivation,
        1,
      ]);
    }
  });

  for (const pose of fixture.poses) {
    it(`${pose.label}: gravity torques, fOpt, activations and their sum of squares`, () => {
      const so = modelStaticOptimization(model, pose.coordinates, FREE);
      expect(so.converged).toBe(true);
      FREE.forEach((c, j) => {
        expect(Math.abs(so.holdTorques[j]! - pose.hold_torques[c]!)).toBeLessThan(1e-9);
      });
      model.muscles.forEach((m, i) => {
        const want = pose.optimal_force[m.name]!;
        expect(Math.abs(so.optimalForces[i]! - want)).toBeLessThan(1e-5 * want);
        expect(Math.abs(so.activations[i]! - pose.activations[m.name]!)).toBeLessThan(1e-5);
      });
      // The issue asks for 10 %; the optimisation with OpenSim's assumptions agrees to 1e-5.
      expect(Math.abs(so.sumSquares / pose.sum_squared_activations - 1)).toBeLessThan(1e-5);
    });
  }

  it('the ragdoll held at each pose by the controller (opensim preset) gives the same optimisation', async () => {
    // The ragdoll's own statics at the pose the controller holds it in: its gravity torques and moment arms,
    // with OpenSim's muscle assumptions, reproduce OpenSim's sum of squares.
    for (const pose of fixture.poses) {
      const sim = await Simulation.create(model, { preset: 'opensim', initialPose: pose.coordinates });
      try {
        const controller = new PoseController(model, sim, { preset: 'opensim' });
        controller.setTargets(Object.fromEntries(FREE.map((c) => [c, pose.coordinates[c]!])));
        controller.step(Math.round(1 / sim.dt));
        const st = controller.statics;
        st.update();
        expect(controller.coordinates).toEqual(FREE);
        FREE.forEach((c, k) => {
          expect(Math.abs(st.q[k]! - pose.coordinates[c]!)).toBeLessThan((0.5 * Math.PI) / 180);
        });
        const n = model.muscles.length;
        const so = new StaticOptimizer(n, FREE.length);
        const forces = createLinearForces(n);
        model.muscles.forEach((m, i) => {
          const p = muscleParams(m, 'opensim');
          rigidTendonForce(p, st.mtuLengths[i]!, forces, i);
          so.lower[i] = p.minimumActivation;
        });
        so.momentArms.set(st.momentArms);
        so.torques.set(st.holdTorques);
        const result = so.solve(forces, new Float64Array(n));
        expect(Math.abs(result.sumSquares / pose.sum_squared_activations - 1)).toBeLessThan(0.1);
        // And its gravity torques are the model's at the pose it holds.
        const q = { ...pose.coordinates, ...Object.fromEntries(FREE.map((c, k) => [c, st.q[k]!])) };
        const modelHold = holdTorques(model, q, FREE);
        FREE.forEach((_, k) => {
          expect(Math.abs(st.holdTorques[k]! - modelHold[k]!)).toBeLessThan(0.01);
        });
      } finally {
        sim.free();
      }
    }
  });
});
