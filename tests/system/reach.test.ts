// The targets: the pose controller takes the ragdoll (pelvis fixed, muscles only) from standing to
// 12 target poses across the ranges (knee 0-100 deg flexion, hip -10..60 deg flexion, ankle -25..15 deg, hip
// ab/adduction and rotation, both sides, some combined), with both presets. Each run sets one target per leg
// (the legs hang from the fixed pelvis, so a run tests two); every coordinate without a target, the lumbar
// ones included, is held where it started. For every muscle-driven coordinate: the mean over the last second
// of a 3 s run is within 3 deg of its target, and from 1.5 s on it never leaves that band.
import { describe, expect, it } from 'vitest';
import { PoseController } from '../../src/control/poseController.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const DEG = Math.PI / 180;
const TOLERANCE = 3 * DEG;
const DURATION = 3;
const THERE_BY = 1.5;

const RUNS: readonly { name: string; targets: Record<string, number> }[] = [
  {
    name: 'knee 60 (r) | hip extension 10 (l)',
    targets: { knee_angle_r: -60 * DEG, hip_flexion_l: -10 * DEG },
  },
  {
    name: 'ankle plantarflexion 25 (r) | ankle dorsiflexion 15 (l)',
    targets: { ankle_angle_r: -25 * DEG, ankle_angle_l: 15 * DEG },
  },
  {
    name: 'hip 50 + knee 90 (r) | hip 60 + knee 60 + ankle 10 (l)',
    targets: {
      hip_flexion_r: 50 * DEG,
      knee_angle_r: -90 * DEG,
      hip_flexion_l: 60 * DEG,
      knee_angle_l: -60 * DEG,
      ankle_angle_l: 10 * DEG,
    },
  },
  {
    name: 'knee 30 + ankle 10 (r) | hip 20 + knee 20 + ankle -10 (l)',
    targets: {
      knee_angle_r: -30 * DEG,
      ankle_angle_r: 10 * DEG,
      hip_flexion_l: 20 * DEG,
      knee_angle_l: -20 * DEG,
      ankle_angle_l: -10 * DEG,
    },
  },
  {
    name: 'knee 90 (r) | hip 30 + knee 100 (l)',
    targets: { knee_angle_r: -90 * DEG, hip_flexion_l: 30 * DEG, knee_angle_l: -100 * DEG },
  },
  {
    name: 'hip abduction 15 + rotation 15 (r) | hip adduction 10 + rotation 20 (l)',
    targets: {
      hip_adduction_r: -15 * DEG,
      hip_rotation_r: 15 * DEG,
      hip_adduction_l: 10 * DEG,
      hip_rotation_l: 20 * DEG,
    },
  },
];

describe.each(['seed', 'opensim'] as const)('pose controller, %s preset, pelvis fixed', (preset) => {
  const model = loadRepoModel();

  it.each(RUNS.map((r) => [r.name, r.targets] as const))(
    '%s: there within 1.5 s, last-second mean within 3 deg',
    async (_, targets) => {
      const sim = await Simulation.create(model, { preset, pelvis: 'fixed' });
      try {
        const controller = new PoseController(model, sim);
        controller.setTargets(targets);
        const names = controller.coordinates;
        const index = names.map((c) => sim.coordinateNames.indexOf(c));
        const q = new Float64Array(sim.coordinateNames.length);
        const sums = new Float64Array(names.length);
        const worstAfter = new Float64Array(names.length);
        let samples = 0;
        const steps = Math.round(DURATION / sim.dt);
        let goal: Record<string, number> = {};
        for (let s = 1; s <= steps; s++) {
          controller.step(1);
          if (s === 1) goal = controller.targets;
          sim.coordinates(q);
          const t = s * sim.dt;
          names.forEach((c, k) => {
            const value = q[index[k]!]!;
            if (t >= THERE_BY - 1e-9) worstAfter[k] = Math.max(worstAfter[k]!, Math.abs(value - goal[c]!));
            if (t > DURATION - 1 + 1e-9) sums[k]! += value;
          });
          if (t > DURATION - 1 + 1e-9) samples++;
        }
        // The set targets are what was asked; every other controlled coordinate is held at its start (0).
        for (const c of names) expect(goal[c]).toBeCloseTo(targets[c] ?? 0, 9);
        const report = names.map((c, k) => ({
          coordinate: c,
          meanErrorDeg: (sums[k]! / samples - goal[c]!) / DEG,
          worstAfterDeg: worstAfter[k]! / DEG,
        }));
        for (const r of report) {
          expect(Math.abs(r.meanErrorDeg), `${r.coordinate} last-second mean error`).toBeLessThan(
            TOLERANCE / DEG,
          );
          expect(r.worstAfterDeg, `${r.coordinate} error after ${THERE_BY} s`).toBeLessThan(TOLERANCE / DEG);
        }
      } finally {
        sim.free();
      }
    },
  );
});
