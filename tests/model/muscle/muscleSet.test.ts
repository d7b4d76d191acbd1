// The muscles pull every path segment's two ends toward each other with the same tension: summed over the
// bodies, their forces and torques vanish, so they add nothing to the body's momentum.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { forwardKinematics } from '../../../src/model/kinematics/forward.ts';
import { packBodyPoses, packCoordinates } from '../../../src/model/kinematics/packed.ts';
import { MuscleSet } from '../../../src/model/muscle/muscleSet.ts';
import { SIMULATION_RULES } from '../../../src/model/muscle/rules.ts';
import { compilePaths } from '../../../src/model/path/compiled.ts';
import { loadRepoModel } from '../../helpers/model.ts';

describe('muscle forces', () => {
  const model = loadRepoModel();
  const bodies = model.bodies.map((b) => b.name);
  const coordinates = model.coordinates.map((c) => c.name);

  it('add up to zero force and zero torque in any pose', () => {
    fc.assert(
      fc.property(
        fc.array(fc.double({ min: -0.6, max: 0.6, noNaN: true }), {
          minLength: coordinates.length,
          maxLength: coordinates.length,
        }),
        fc.double({ min: 0, max: 1, noNaN: true }),
        (offsets, u) => {
          const q = Object.fromEntries(
            model.coordinates.map((c, i) => [
              c.name,
              c.defaultValue + offsets[i]! * (c.motionType === 'rotational' ? 1 : 0.1),
            ]),
          );
          const poses = packBodyPoses(forwardKinematics(model, q), bodies);
          const qv = packCoordinates(model, q, coordinates);
          const paths = compilePaths(model, bodies, coordinates);
          const muscles = new MuscleSet(model, {
            preset: 'seed',
            rules: SIMULATION_RULES,
            activationDynamics: true,
            substeps: 1,
            fiberInterval: 1,
          });
          muscles.excitations.fill(u);
          paths.updateLengths(poses, qv);
          muscles.equilibrate(paths.lengths);
          muscles.step(paths.lengths, 0.002);
          const w = new Float64Array(6 * bodies.length);
          paths.accumulateWrenches(muscles.tensions, w);
          const total = [0, 0, 0, 0, 0, 0];
          let scale = 0;
          bodies.forEach((_, b) => {
            const [fx, fy, fz, tx, ty, tz] = [0, 1, 2, 3, 4, 5].map((k) => w[6 * b + k]!) as [
              number,
              number,
              number,
              number,
              number,
              number,
            ];
            const [ox, oy, oz] = [poses[7 * b]!, poses[7 * b + 1]!, poses[7 * b + 2]!];
            total[0]! += fx;
            total[1]! += fy;
            total[2]! += fz;
            // Torque about the ground origin: tau + o x F.
            total[3]! += tx + (oy * fz - oz * fy);
            total[4]! += ty + (oz * fx - ox * fz);
            total[5]! += tz + (ox * fy - oy * fx);
            scale = Math.max(scale, Math.hypot(fx, fy, fz));
          });
          expect(scale).toBeGreaterThan(1);
          for (const t of total) expect(Math.abs(t)).toBeLessThan(1e-9 * scale);
        },
      ),
      { numRuns: 30 },
    );
  });
});
