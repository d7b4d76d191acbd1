// The subtalar option's feet: the talus a body of its own between the ankle and subtalar hinges. Composing the
// two hinges as the Rapier joints define them (anchor in the parent, rotation about the axis, anchor in the
// child) from the tibia places the talus, calcaneus and toes where gait2392's forward kinematics puts them.
import { readFileSync } from 'node:fs';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { forwardKinematics } from '../../../src/model/kinematics/forward.ts';
import { packPoses } from '../../../src/model/kinematics/packed.ts';
import * as m3 from '../../../src/model/math/mat3.ts';
import { compose, inverse, type Transform } from '../../../src/model/math/transform.ts';
import { JointState } from '../../../src/model/ragdoll/jointState.ts';
import {
  buildRagdollSpec,
  posesAt,
  RAGDOLL_BODIES,
  type RagdollJointSpec,
  ragdollCoordinates,
  SUBTALAR_BODIES,
  SUBTALAR_RANGE,
} from '../../../src/model/ragdoll/spec.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const spec = buildRagdollSpec(model, { subtalar: true });
const plain = buildRagdollSpec(model);

/** X_ground_child from X_ground_parent through hinge j at angle q (what Rapier's revolute joint holds). */
function throughHinge(parent: Transform, j: RagdollJointSpec, q: number): Transform {
  const turn: Transform = { rotation: m3.fromAxisAngle(j.axes[0]!, q), translation: { x: 0, y: 0, z: 0 } };
  return compose(compose(compose(parent, j.parentFrame), turn), inverse(j.childFrame));
}

function maxDifference(a: Transform, b: Transform): number {
  let d = Math.max(
    Math.abs(a.translation.x - b.translation.x),
    Math.abs(a.translation.y - b.translation.y),
    Math.abs(a.translation.z - b.translation.z),
  );
  for (let i = 0; i < 9; i++) d = Math.max(d, Math.abs(a.rotation[i]! - b.rotation[i]!));
  return d;
}

describe('subtalar option', () => {
  it("takes its subtalar range from Rajagopal et al. 2016's model (opensim-core's Rajagopal_2015)", () => {
    const rajagopal = JSON.parse(
      readFileSync(new URL('../../fixtures/opensim/models/Rajagopal_2015.json', import.meta.url), 'utf8'),
    ) as { coordinates: { name: string; range: [number, number]; clamped: boolean }[] };
    for (const side of ['r', 'l']) {
      const c = rajagopal.coordinates.find((x) => x.name === `subtalar_angle_${side}`)!;
      expect(c.range).toEqual([...SUBTALAR_RANGE]);
      expect(c.clamped).toBe(true);
    }
  });

  it('adds a talus body between tibia and foot and a subtalar hinge on gait2392 axis, mass unchanged', () => {
    expect(spec.bodies.map((b) => b.name)).toEqual([...SUBTALAR_BODIES]);
    expect(plain.bodies.map((b) => b.name)).toEqual([...RAGDOLL_BODIES]);
    expect(spec.totalMass).toBeCloseTo(plain.totalMass, 12);
    for (const side of ['r', 'l'] as const) {
      const j = spec.joints.find((x) => x.name === `subtalar_${side}`)!;
      expect(j.kind).toBe('hinge');
      expect(j.coordinates).toEqual([`subtalar_angle_${side}`]);
      expect(j.ranges).toEqual([SUBTALAR_RANGE]);
      expect(spec.bodies[j.parent]!.name).toBe(`talus_${side}`);
      expect(spec.bodies[j.child]!.name).toBe(`foot_${side}`);
      const modelJoint = model.joints.find((x) => x.child === `calcn_${side}`)!;
      const axis = modelJoint.spatialTransform.find((a) => a.coordinates.includes(`subtalar_angle_${side}`))!;
      const [ax, ay, az] = axis.axis;
      const n = Math.hypot(ax, ay, az);
      expect(j.axes[0]!.x).toBeCloseTo(ax / n, 14);
      expect(j.axes[0]!.y).toBeCloseTo(ay / n, 14);
      expect(j.axes[0]!.z).toBeCloseTo(az / n, 14);
    }
    expect(ragdollCoordinates(model, spec)).toContain('subtalar_angle_r');
    expect(ragdollCoordinates(model, plain)).not.toContain('subtalar_angle_r');
  });

  it("places talus, calcaneus and toes as gait2392's forward kinematics at random poses", () => {
    fc.assert(
      fc.property(
        fc.double({ min: -0.7, max: 0.5, noNaN: true }),
        fc.double({ min: SUBTALAR_RANGE[0], max: SUBTALAR_RANGE[1], noNaN: true }),
        fc.double({ min: -0.7, max: 0.5, noNaN: true }),
        fc.double({ min: SUBTALAR_RANGE[0], max: SUBTALAR_RANGE[1], noNaN: true }),
        fc.double({ min: -1.5, max: 0, noNaN: true }),
        (ankleR, subR, ankleL, subL, knee) => {
          const q: Record<string, number> = {
            ankle_angle_r: ankleR,
            subtalar_angle_r: subR,
            ankle_angle_l: ankleL,
            subtalar_angle_l: subL,
            knee_angle_r: knee,
            knee_angle_l: knee,
            hip_flexion_r: 0.3,
            hip_adduction_l: -0.2,
          };
          const all: Record<string, number> = {};
          for (const c of model.coordinates) all[c.name] = q[c.name] ?? c.defaultValue;
          const fk = forwardKinematics(model, all);
          const poses = posesAt(model, spec, q);
          let worst = 0;
          for (const side of ['r', 'l'] as const) {
            const tibia = poses[spec.bodies.findIndex((b) => b.name === `tibia_${side}`)]!;
            const ankle = spec.joints.find((x) => x.name === `ankle_${side}`)!;
            const subtalar = spec.joints.find((x) => x.name === `subtalar_${side}`)!;
            const talus = throughHinge(tibia, ankle, q[`ankle_angle_${side}`]!);
            const foot = throughHinge(talus, subtalar, q[`subtalar_angle_${side}`]!);
            for (const [body, pose] of [
              [ankle.child, talus],
              [subtalar.child, foot],
            ] as const) {
              worst = Math.max(worst, maxDifference(pose, poses[body]!));
              for (const mb of spec.bodies[body]!.modelBodies) {
                worst = Math.max(worst, maxDifference(compose(pose, mb.offset), fk[mb.name]!));
              }
            }
          }
          expect(worst).toBeLessThan(1e-12);
        },
      ),
      { numRuns: 200, seed: 2392 },
    );
  });

  it('reads subtalar_angle back from the body poses', () => {
    const names = ragdollCoordinates(model, spec);
    const state = new JointState(spec, names.slice(0, 6));
    const q = { subtalar_angle_r: 0.31, subtalar_angle_l: -0.27, ankle_angle_r: -0.2, ankle_angle_l: 0.15 };
    const poses = posesAt(model, spec, q);
    state.update(packPoses(poses), new Float64Array(6 * poses.length));
    for (const [name, value] of Object.entries(q)) {
      expect(state.q[state.coordinates.indexOf(name)]).toBeCloseTo(value, 12);
    }
  });
});
