// The controller's view of the running ragdoll against the model core: moment arms against the analytic
// ones of src/model/path/geometry.ts, gravity torques against the model's (scaled by the preset's mass and
// gravity), speeds against finite differences of the coordinates.
import { describe, expect, it } from 'vitest';
import { holdTorques } from '../../src/control/modelStatics.ts';
import { RagdollStatics } from '../../src/control/ragdollStatics.ts';
import { geometryAt } from '../../src/model/path/geometry.ts';
import { presetValues } from '../../src/model/preset.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const CONTROLLED = [
  ...['r', 'l'].flatMap((s) =>
    ['hip_flexion', 'hip_adduction', 'hip_rotation', 'knee_angle', 'ankle_angle'].map((c) => `${c}_${s}`),
  ),
  'lumbar_extension',
  'lumbar_bending',
  'lumbar_rotation',
];
const POSE = {
  hip_flexion_r: 0.5,
  hip_adduction_r: 0.1,
  hip_rotation_r: -0.2,
  knee_angle_r: -1.0,
  ankle_angle_r: 0.2,
  hip_flexion_l: -0.1,
  hip_rotation_l: 0.3,
  knee_angle_l: -0.3,
  ankle_angle_l: -0.3,
  lumbar_extension: -0.1,
  lumbar_bending: 0.05,
  lumbar_rotation: 0.1,
};

describe('RagdollStatics', () => {
  const model = loadRepoModel();

  for (const preset of ['seed', 'opensim'] as const) {
    it(`${preset}: moment arms and gravity torques of the model at the ragdoll's pose`, async () => {
      const sim = await Simulation.create(model, { preset, initialPose: POSE });
      try {
        const st = new RagdollStatics(sim, CONTROLLED);
        st.update();
        const q = Object.fromEntries(CONTROLLED.map((c, k) => [c, st.q[k]!]));
        CONTROLLED.forEach((c, k) => {
          expect(Math.abs(st.q[k]! - ((POSE as Record<string, number>)[c] ?? 0))).toBeLessThan(1e-5);
        });
        const geometry = geometryAt(model, q);
        const m = CONTROLLED.length;
        model.muscles.forEach((muscle, i) => {
          const arms = geometry.momentArms(muscle);
          expect(Math.abs(st.mtuLengths[i]! - geometry.length(muscle))).toBeLessThan(1e-5);
          CONTROLLED.forEach((c, k) => {
            expect(Math.abs(st.momentArms[i * m + k]! - (arms[c] ?? 0))).toBeLessThan(1e-5);
          });
        });
        // The ragdoll's masses are the model's scaled uniformly to the preset's total, under its gravity.
        const values = presetValues(model, preset);
        const modelMass = model.bodies.reduce((s, b) => s + b.mass, 0);
        const scale = (values.totalMass / modelMass) * (values.gravity / Math.hypot(...model.gravity));
        const hold = holdTorques(model, q, CONTROLLED);
        CONTROLLED.forEach((_, k) => {
          expect(Math.abs(st.holdTorques[k]! - scale * hold[k]!)).toBeLessThan(
            1e-3 * (1 + Math.abs(hold[k]!)),
          );
        });
        for (const inertia of st.inertias) expect(inertia).toBeGreaterThan(0);
      } finally {
        sim.free();
      }
    });
  }

  it('on subtalar feet: moment arms about the ankles and subtalars, and gravity torques, of the model', async () => {
    const controlled = [...CONTROLLED, 'subtalar_angle_r', 'subtalar_angle_l'];
    const pose = { ...POSE, subtalar_angle_r: 0.15, subtalar_angle_l: -0.1 };
    const sim = await Simulation.create(model, { initialPose: pose, subtalar: true });
    try {
      const st = new RagdollStatics(sim, controlled);
      st.update();
      const q = Object.fromEntries(controlled.map((c, k) => [c, st.q[k]!]));
      expect(Math.abs(q.subtalar_angle_r! - 0.15)).toBeLessThan(1e-5);
      expect(Math.abs(q.subtalar_angle_l! + 0.1)).toBeLessThan(1e-5);
      const geometry = geometryAt(model, q);
      const m = controlled.length;
      let worst = 0;
      model.muscles.forEach((muscle, i) => {
        const arms = geometry.momentArms(muscle);
        controlled.forEach((c, k) => {
          worst = Math.max(worst, Math.abs(st.momentArms[i * m + k]! - (arms[c] ?? 0)));
        });
      });
      // Measured: 2.5e-8 m over every muscle and coordinate (the pose read back from the bodies, then the
      // model's exact moment arms there).
      expect(worst).toBeLessThan(5e-8);
      const values = presetValues(model, 'seed');
      const modelMass = model.bodies.reduce((s, b) => s + b.mass, 0);
      const scale = (values.totalMass / modelMass) * (values.gravity / Math.hypot(...model.gravity));
      const hold = holdTorques(model, q, controlled);
      controlled.forEach((_, k) => {
        expect(Math.abs(st.holdTorques[k]! - scale * hold[k]!)).toBeLessThan(1e-3 * (1 + Math.abs(hold[k]!)));
      });
    } finally {
      sim.free();
    }
  });

  it('reads the speeds of the coordinates (central differences over a free fall)', async () => {
    const sim = await Simulation.create(model, { preset: 'seed', initialPose: POSE });
    try {
      const st = new RagdollStatics(sim, CONTROLLED);
      sim.step(50);
      st.update();
      const before = Float64Array.from(st.q);
      sim.step(1);
      st.update();
      const speeds = Float64Array.from(st.qdot);
      const lengths = Float64Array.from(st.mtuLengths);
      const mtuSpeeds = Float64Array.from(st.mtuSpeeds);
      sim.step(1);
      st.update();
      let largest = 0;
      CONTROLLED.forEach((_, k) => {
        const fd = (st.q[k]! - before[k]!) / (2 * sim.dt);
        largest = Math.max(largest, Math.abs(fd));
        expect(Math.abs(speeds[k]! - fd)).toBeLessThan(0.02 + 0.02 * Math.abs(fd));
      });
      expect(largest).toBeGreaterThan(0.3); // the limbs are really moving
      model.muscles.forEach((_, i) => {
        const fd = (st.mtuLengths[i]! - lengths[i]!) / sim.dt;
        expect(Math.abs(mtuSpeeds[i]! - fd)).toBeLessThan(2e-3 + 0.05 * Math.abs(fd));
      });
    } finally {
      sim.free();
    }
  });

  it("takes a ball joint controlled in part (speeds are the simulation's own), refuses a coordinate the ragdoll lacks", async () => {
    const sim = await Simulation.create(model, { preset: 'seed', initialPose: { hip_adduction_r: 0.2 } });
    try {
      const part = new RagdollStatics(sim, ['hip_adduction_r']);
      sim.step(20);
      part.update();
      const at = sim.coordinateNames.indexOf('hip_adduction_r');
      expect(part.q[0]).toBe(sim.coordinates()[at]);
      expect(part.qdot[0]).toBe(sim.coordinateSpeeds()[at]);
      expect(part.qdot[0]).not.toBe(0);
      expect(() => new RagdollStatics(sim, ['pelvis_tilt'])).toThrow(/no coordinate/);
    } finally {
      sim.free();
    }
  });
});
