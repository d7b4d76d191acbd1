import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { packBodyPoses, packCoordinates } from '../../../src/model/kinematics/packed.ts';
import { compilePaths } from '../../../src/model/path/compiled.ts';

import { coordinatesArb as coordinatesOf, posesArb as posesOf } from '../../helpers/arbitraries.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const bodies = model.bodies.map((b) => b.name).reverse();
const coordinates = model.coordinates.map((c) => c.name).sort();

const posesArb = posesOf(bodies);
const coordinatesArb = coordinatesOf(model);

describe('accumulateWrenches', () => {
  const paths = compilePaths(model, bodies, coordinates);

  it('sums the point forces of the full pass per body', () => {
    // From the crossings only, yet a unit tension on one muscle gives its point forces summed per body (forces,
    // and torques about each body's origin): within one body a segment's pulls cancel.
    const poses = packBodyPoses(fc.sample(posesArb, { seed: 8, numRuns: 1 })[0]!, bodies);
    const q = packCoordinates(model, { knee_angle_r: -1.6, hip_flexion_r: 0.4 }, coordinates);
    paths.update(poses, q);
    const wrenches = new Float64Array(6 * bodies.length);
    model.muscles.forEach((m, k) => {
      const tensions = new Float64Array(model.muscles.length);
      tensions[k] = 1;
      paths.accumulateWrenches(tensions, wrenches);
      const expected = new Float64Array(6 * bodies.length);
      for (let s = paths.first[k]!; s < paths.first[k]! + paths.count[k]!; s++) {
        const b = paths.pointBody[s]!;
        if (b < 0) continue;
        const [fx, fy, fz] = [0, 1, 2].map((c) => paths.directions[3 * s + c]!) as [number, number, number];
        const [rx, ry, rz] = [0, 1, 2].map((c) => paths.points[3 * s + c]! - poses[7 * b + c]!) as [
          number,
          number,
          number,
        ];
        const f = [fx, fy, fz, ry * fz - rz * fy, rz * fx - rx * fz, rx * fy - ry * fx];
        f.forEach((v, c) => {
          expected[6 * b + c] = expected[6 * b + c]! + v;
        });
      }
      wrenches.forEach((w, i) => {
        expect(w, `${m.name} ${bodies[Math.floor(i / 6)]} ${i % 6}`).toBeCloseTo(expected[i]!, 12);
      });
    });
  });

  it('gives the same bits after the lean pass as after the full pass', () => {
    const lean = compilePaths(model, bodies, coordinates);
    const tensions = Float64Array.from(model.muscles, (_, k) => (k % 7 === 0 ? 0 : 10 + k));
    const full = new Float64Array(6 * bodies.length);
    const fromLean = new Float64Array(6 * bodies.length);
    for (const [poses, q] of fc.sample(fc.tuple(posesArb, coordinatesArb), { seed: 9, numRuns: 20 })) {
      const bodyPoses = packBodyPoses(poses, bodies);
      const qv = packCoordinates(model, q, coordinates);
      paths.update(bodyPoses, qv);
      lean.updateLengths(bodyPoses, qv);
      paths.accumulateWrenches(tensions, full);
      lean.accumulateWrenches(tensions, fromLean);
      expect(Array.from(fromLean)).toEqual(Array.from(full));
    }
  });
});
