import { describe, expect, it } from 'vitest';
import { BODY_STRIDE } from '../../../src/host/protocol.ts';
import { buildRagdollSpec, posesAt } from '../../../src/model/ragdoll/spec.ts';
import { standingPose } from '../../../src/model/ragdoll/standing.ts';
import { Simulation } from '../../../src/sim/simulation.ts';
import { ghostPoses } from '../../../src/ui/scene/ghostPose.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();

describe('ghost of the target pose', () => {
  it('puts pelvis, legs and torso where the simulation has them when the targets are its coordinates', async () => {
    const sim = await Simulation.create(model, {
      preset: 'seed',
      pelvis: 'fixed',
      excitations: { semimem_r: 1, bifemsh_r: 1, iliacus_l: 1, psoas_l: 1, tib_ant_r: 1 },
    });
    const start = Object.fromEntries(sim.coordinateNames.map((c, i) => [c, sim.coordinates()[i]!]));
    // 0.4 s: the right knee, the left hip and the right ankle well away from the start.
    sim.step(200);
    const q = sim.coordinates();
    const now = Object.fromEntries(sim.coordinateNames.map((c, i) => [c, q[i]!]));
    expect(Math.abs(now.knee_angle_r!)).toBeGreaterThan(0.3);
    const ghost = ghostPoses(model, buildRagdollSpec(model), start, now);
    const body = sim.bodyTransforms();
    expect(ghost.length).toBe(BODY_STRIDE * sim.bodyNames.length);
    // The bodies the model has (pelvis, legs, torso); head and arms swing on their own joints in the ragdoll.
    const legs = ['pelvis', 'femur_r', 'tibia_r', 'foot_r', 'femur_l', 'tibia_l', 'foot_l', 'torso'];
    for (const name of legs) {
      const i = sim.bodyNames.indexOf(name);
      expect(i).toBeGreaterThanOrEqual(0);
      for (let k = 0; k < 3; k++)
        expect(Math.abs(ghost[BODY_STRIDE * i + k]! - body[BODY_STRIDE * i + k]!)).toBeLessThan(2e-3);
      // Same rotation: |dot| of the unit quaternions near 1 (q and -q are one rotation).
      let dot = 0;
      for (let k = 3; k < 7; k++) dot += ghost[BODY_STRIDE * i + k]! * body[BODY_STRIDE * i + k]!;
      expect(Math.abs(dot)).toBeGreaterThan(1 - 1e-5);
    }
    sim.free();
  });

  it('standing, plants the support foot where it stood when the targets lift the other, both feet otherwise', () => {
    const spec = buildRagdollSpec(model);
    const start = standingPose(model, spec);
    const before = posesAt(model, spec, start);
    const foot = (side: 'r' | 'l') => spec.bodies.findIndex((b) => b.name === `foot_${side}`);
    const at = (ghost: Float32Array, i: number) => [0, 1, 2].map((k) => ghost[BODY_STRIDE * i + k]!);
    const oneLeg = ghostPoses(
      model,
      spec,
      start,
      { hip_flexion_r: 0.7854, knee_angle_r: -1.0472 },
      undefined,
      true,
    );
    const left = before[foot('l')]!.translation;
    // Float32 frames: the left foot where it stood to single precision, the right one lifted (measured: 9.8 cm).
    at(oneLeg, foot('l')).forEach((v, k) => {
      expect(v).toBeCloseTo([left.x, left.y, left.z][k]!, 5);
    });
    expect(at(oneLeg, foot('r'))[1]! - left.y).toBeGreaterThan(0.09);
    const squat = {
      hip_flexion_r: 0.7854,
      knee_angle_r: -1.0472,
      hip_flexion_l: 0.7854,
      knee_angle_l: -1.0472,
    };
    const both = ghostPoses(model, spec, start, squat, undefined, true);
    for (const side of ['r', 'l'] as const) {
      const was = before[foot(side)]!.translation;
      at(both, foot(side)).forEach((v, k) => {
        expect(v).toBeCloseTo([was.x, was.y, was.z][k]!, 2);
      });
    }
  });
});
