// Coordinates read back from body poses are the ones forward kinematics was given: the joint decomposition
// follows OpenSim's CustomJoint convention (body-fixed sequence of the model's axes, left side mirrored).
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { packPoses } from '../../../src/model/kinematics/packed.ts';
import { JointState } from '../../../src/model/ragdoll/jointState.ts';
import { buildRagdollSpec, posesAt, ragdollCoordinates } from '../../../src/model/ragdoll/spec.ts';
import { loadRepoModel } from '../../helpers/model.ts';

describe('coordinate read-back', () => {
  const model = loadRepoModel();
  const spec = buildRagdollSpec(model);
  const names = ragdollCoordinates(model, spec);
  const modelNames = new Set(model.coordinates.map((c) => c.name));
  const state = new JointState(spec, names.slice(0, 6));
  const read = model.coordinates.filter((c) => names.includes(c.name));

  it('recovers every model coordinate from forward-kinematics poses', () => {
    fc.assert(
      fc.property(
        fc.array(fc.double({ min: 0, max: 1, noNaN: true }), {
          minLength: read.length,
          maxLength: read.length,
        }),
        (u) => {
          // Within the ranges, but keep ball joints away from gimbal lock (|second angle| < 80 deg).
          const q: Record<string, number> = {};
          read.forEach((c, i) => {
            let lo = c.range[0];
            let hi = c.range[1];
            if (c.motionType === 'rotational') {
              lo = Math.max(lo, -1.4);
              hi = Math.min(hi, 1.4);
            } else {
              lo = c.defaultValue - 0.5;
              hi = c.defaultValue + 0.5;
            }
            q[c.name] = lo + (hi - lo) * u[i]!;
          });
          const poses = posesAt(model, spec, q);
          state.update(packPoses(poses), new Float64Array(6 * poses.length));
          state.coordinates.forEach((name, i) => {
            const expected = modelNames.has(name) ? q[name]! : 0;
            expect(state.q[i]).toBeCloseTo(expected, 9);
          });
        },
      ),
      { numRuns: 300 },
    );
  });
});
