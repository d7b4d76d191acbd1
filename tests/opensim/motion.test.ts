// The walking trial as OpenSim 4.6 reads and poses it (tests/fixtures/opensim/motion.json, written by
// scripts/reference/motion.py): the reader's unit, rows and labels, the coordinates interpolated at times on and
// between rows, and the kinematic player's body poses against OpenSim's bodies in ground.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { POSE_STRIDE } from '../../src/model/kinematics/layout.ts';
import { coordinatesAt, mapMotion } from '../../src/model/motion/mapping.ts';
import { MotionPlayer } from '../../src/model/motion/player.ts';
import { readMotion } from '../../src/model/motion/read.ts';
import { MuscleSet } from '../../src/model/muscle/muscleSet.ts';
import { presetRules } from '../../src/model/preset.ts';
import { buildRagdollSpec } from '../../src/model/ragdoll/spec.ts';
import { loadRepoModel } from '../helpers/model.ts';

interface Fixture {
  in_degrees: boolean;
  rows: number;
  labels: string[];
  first_time: number;
  last_time: number;
  samples: {
    time: number;
    coordinates: Record<string, number>;
    bodies: Record<string, { position: [number, number, number]; rotation: number[] }>;
  }[];
}

const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/motion.json', import.meta.url)), 'utf8'),
) as Fixture;
const WALK = fileURLToPath(new URL('../../public/motion/subject01_walk1_ik.mot', import.meta.url));
const motion = readMotion(readFileSync(WALK, 'utf8'), { fileName: 'subject01_walk1_ik.mot' });
const model = loadRepoModel();
const spec = buildRagdollSpec(model);
const mapping = mapMotion(motion, model, spec);

describe('the walking trial against OpenSim 4.6', () => {
  it("reads as OpenSim's Storage reads it: degrees, 211 rows, the same labels and span", () => {
    expect(motion.inDegrees).toBe(fixture.in_degrees);
    expect(motion.time.length).toBe(fixture.rows);
    expect(['time', ...motion.labels]).toEqual(fixture.labels);
    expect([motion.time[0], motion.time[motion.time.length - 1]]).toEqual([
      fixture.first_time,
      fixture.last_time,
    ]);
  });

  it('interpolates the coordinates as getDataAtTime does, in radians after convertDegreesToRadians', () => {
    const q = new Float64Array(mapping.coordinates.length);
    let worst = 0;
    for (const s of fixture.samples) {
      coordinatesAt(motion, mapping, s.time, q);
      for (const c of mapping.played) {
        worst = Math.max(worst, Math.abs(q[mapping.coordinates.indexOf(c)]! - s.coordinates[c]!));
      }
    }
    // Measured 2.2e-16 rad: rounding.
    expect(worst).toBeLessThan(1e-15);
  });

  it("poses the ragdoll's bodies where OpenSim puts gait2392's (the foot on the talus frame)", () => {
    const muscles = new MuscleSet(model, {
      preset: 'seed',
      rules: presetRules('seed'),
      activationDynamics: true,
      substeps: 1,
      fiberInterval: 1,
    });
    const player = new MotionPlayer(model, spec, motion, mapping, muscles);
    let position = 0;
    let rotation = 0;
    let compared = 0;
    for (const s of fixture.samples) {
      player.seek(s.time, new Float64Array(model.muscles.length));
      spec.bodies.forEach((b, i) => {
        const root = b.modelBodies[0];
        if (!root) return;
        const ref = s.bodies[root.name]!;
        const o = POSE_STRIDE * i;
        for (let k = 0; k < 3; k++)
          position = Math.max(position, Math.abs(player.poses[o + k]! - ref.position[k]!));
        // Rotation matrix of the pose's quaternion against OpenSim's.
        const [x, y, z, w] = [
          player.poses[o + 3]!,
          player.poses[o + 4]!,
          player.poses[o + 5]!,
          player.poses[o + 6]!,
        ];
        const r = [
          1 - 2 * (y * y + z * z),
          2 * (x * y - z * w),
          2 * (x * z + y * w),
          2 * (x * y + z * w),
          1 - 2 * (x * x + z * z),
          2 * (y * z - x * w),
          2 * (x * z - y * w),
          2 * (y * z + x * w),
          1 - 2 * (x * x + y * y),
        ];
        for (let k = 0; k < 9; k++) rotation = Math.max(rotation, Math.abs(r[k]! - ref.rotation[k]!));
        compared++;
      });
    }
    // Pelvis, femurs, tibiae, tali and torso at 15 times; measured 3.3e-16 m and 7.8e-16 (rotation entries).
    expect(compared).toBe(8 * fixture.samples.length);
    expect(position).toBeLessThan(2e-15);
    expect(rotation).toBeLessThan(5e-15);
  });
});
