// Agreement with OpenSim 4.6's StaticOptimization (tests/fixtures/opensim/static_optimization.json: gait2392,
// pelvis, subtalar and mtp locked, activation exponent 2, use_muscle_physiology, 5 held poses), three ways:
// - plain: OpenSim's own assumptions (a rigid tendon at its slack length, isometric, no passive fiber force:
//   it overrides each muscle's whole force with a * fOpt; bounds [0.01, 1]), copied by muscleForce.ts
//   rigidTendonForce: the optimisation and the statics agree to 1e-5;
// - with passive force: each muscle's passive fiber force (rigid-tendon fiber) added to OpenSim's model as a
//   PathSpring on the muscle's own path, which the analysis leaves in;
// - compliant equilibrium (like for like with the simulation): the passive forces and the rigid tendon's
//   length taken from OpenSim's Thelen2003Muscle at static equilibrium with the activations OpenSim's
//   optimisation returns (a fixed point), so OpenSim optimises the same compliant-tendon muscle state the
//   simulation's muscles hold.
// The pose controller's criterion: the pose controller held at each pose has a sum of squared activations within 10%
// of the like-for-like value. It runs the simulation with OpenSim's muscle (OPENSIM_RULES): the seed's section
// 4.1 minimum fiber length (0.5 L_opt) is not in gait2392 and binds at knee 60 deg (semimembranosus sits at
// 0.31 L_opt in OpenSim's equilibrium), see the criterion test.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { holdTorques, modelStaticOptimization } from '../../src/control/modelStatics.ts';
import { createLinearForces, rigidTendonForce } from '../../src/control/muscleForce.ts';
import { PoseController } from '../../src/control/poseController.ts';
import { StaticOptimizer } from '../../src/control/staticOptimization.ts';
import { staticEquilibriumFiberLength } from '../../src/model/muscle/equilibrium.ts';
import { muscleParams } from '../../src/model/muscle/params.ts';
import { fiberLengthFromTendon } from '../../src/model/muscle/pennation.ts';
import { OPENSIM_RULES } from '../../src/model/muscle/rules.ts';
import { geometryAt } from '../../src/model/path/geometry.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

interface Pose {
  label: string;
  coordinates: Record<string, number>;
  activations: Record<string, number>;
  optimal_force: Record<string, number>;
  sum_squared_activations: number;
  hold_torques: Record<string, number>;
  with_passive_rigid_tendon: Variant;
  compliant_equilibrium: Variant & {
    tendon_lengths: Record<string, number>;
    final_equilibrium: Record<string, { fiber_length: number; tendon_length: number; passive_force: number }>;
  };
}
interface Variant {
  passive_forces: Record<string, number>;
  activations: Record<string, number>;
  sum_squared_activations: number;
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

  for (const pose of fixture.poses) {
    it(`${pose.label}: OpenSim's optimisation with the like-for-like additions is ours with them`, () => {
      const byModel = (r: Record<string, number>) => Float64Array.from(model.muscles, (m) => r[m.name]!);
      const rigid = pose.with_passive_rigid_tendon;
      const compliant = pose.compliant_equilibrium;
      const variants = [
        { want: rigid, overrides: { passiveForces: byModel(rigid.passive_forces) } },
        {
          want: compliant,
          overrides: {
            passiveForces: byModel(compliant.passive_forces),
            tendonLengths: byModel(compliant.tendon_lengths),
          },
        },
      ];
      for (const { want, overrides } of variants) {
        const so = modelStaticOptimization(model, pose.coordinates, FREE, 'opensim', overrides);
        expect(so.converged).toBe(true);
        model.muscles.forEach((m, i) => {
          expect(Math.abs(so.activations[i]! - want.activations[m.name]!)).toBeLessThan(1e-5);
        });
        expect(Math.abs(so.sumSquares / want.sum_squared_activations - 1)).toBeLessThan(1e-4);
      }
      // The rigid-tendon passive forces are our passive curve at the rigid-tendon fiber, and OpenSim's
      // equilibrium at its activations is ours (OpenSim's rules), fiber and tendon.
      const geometry = geometryAt(model, pose.coordinates);
      model.muscles.forEach((m) => {
        const p = muscleParams(m, 'opensim');
        const L = geometry.length(m);
        const eq = compliant.final_equilibrium[m.name]!;
        const fiber = staticEquilibriumFiberLength(p, compliant.activations[m.name]!, L, OPENSIM_RULES);
        expect(Math.abs(fiber - eq.fiber_length)).toBeLessThan(1e-6 * p.optimalFiberLength);
        expect(Math.abs(fiberLengthFromTendon(p, L, eq.tendon_length) - eq.fiber_length)).toBeLessThan(1e-9);
      });
    });
  }

  describe('criterion: the controller held at each pose, like for like with OpenSim', () => {
    // The controller from the pose itself (so the hold is the steady state, not the tail of a reach), held for
    // HOLD s (it settles by ~2 s: activation dynamics, the integral term). Steady: over the last STEADY s the
    // sum of squares moves by under 1% and every coordinate stays within 0.1 deg of the pose (the ankles keep
    // a vibration of ~0.01 deg peak to peak, 0.02 rad/s, from the stiff tendons' coupling to the bodies).
    const HOLD = 2.5;
    const STEADY = 0.5;
    const SAMPLE_STEPS = 10;
    for (const pose of fixture.poses) {
      it(`${pose.label}: within 10% of OpenSim's compliant-equilibrium optimisation, at the pose`, async () => {
        const rules = OPENSIM_RULES;
        const sim = await Simulation.create(model, {
          preset: 'opensim',
          initialPose: pose.coordinates,
          rules,
        });
        try {
          const controller = new PoseController(model, sim, { rules });
          controller.setTargets(Object.fromEntries(FREE.map((c) => [c, pose.coordinates[c]!])));
          const sumSquares = () => sim.activations().reduce((s, a) => s + a * a, 0);
          controller.step(Math.round((HOLD - STEADY) / sim.dt));
          const before = sumSquares();
          const st = controller.statics;
          expect(controller.coordinates).toEqual(FREE);
          let worst = 0;
          for (let s = 0; s < Math.round(STEADY / sim.dt); s += SAMPLE_STEPS) {
            controller.step(SAMPLE_STEPS);
            st.update();
            FREE.forEach((c, k) => {
              worst = Math.max(worst, Math.abs(st.q[k]! - pose.coordinates[c]!));
            });
          }
          expect(worst).toBeLessThan((0.1 * Math.PI) / 180);
          const held = sumSquares();
          expect(Math.abs(held / before - 1)).toBeLessThan(0.01);
          const ratio = held / pose.compliant_equilibrium.sum_squared_activations;
          expect(Math.abs(ratio - 1)).toBeLessThan(0.1);

          // The ragdoll's own statics at the pose it holds, with OpenSim's plain assumptions, give OpenSim's
          // plain optimisation (so the comparison rests on the same gravity torques and moment arms).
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
          const plain = so.solve(forces, new Float64Array(n));
          expect(Math.abs(plain.sumSquares / pose.sum_squared_activations - 1)).toBeLessThan(0.01);
          const q = { ...pose.coordinates, ...Object.fromEntries(FREE.map((c, k) => [c, st.q[k]!])) };
          const modelHold = holdTorques(model, q, FREE);
          FREE.forEach((_, k) => {
            expect(Math.abs(st.holdTorques[k]! - modelHold[k]!)).toBeLessThan(0.01);
          });
        } finally {
          sim.free();
        }
      });
    }
  });
});
