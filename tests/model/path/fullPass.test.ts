import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { packBodyPoses, packCoordinates } from '../../../src/model/kinematics/packed.ts';
import * as quat from '../../../src/model/math/quat.ts';
import type { Transform } from '../../../src/model/math/transform.ts';
import { compilePaths } from '../../../src/model/path/compiled.ts';
import { polyline } from '../../../src/model/path/polyline.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const bodies = model.bodies.map((b) => b.name).reverse();
const coordinates = model.coordinates.map((c) => c.name).sort();

const unit = fc.double({ min: -1, max: 1, noNaN: true });
const rotationArb = fc
  .tuple(unit, unit, unit, unit)
  .filter((v) => Math.hypot(...v) > 0.1)
  .map(([x, y, z, w]) => quat.normalize({ x, y, z, w }));
const posesArb = fc.tuple(...bodies.map(() => fc.tuple(rotationArb, unit, unit, unit))).map((list) => {
  const poses: Record<string, Transform> = {};
  list.forEach(([r, x, y, z], i) => {
    poses[bodies[i]!] = { rotation: quat.toMat3(r), translation: { x, y, z } };
  });
  return poses;
});
const coordinatesArb = fc.record(
  Object.fromEntries(
    model.coordinates.map((c) => [c.name, fc.double({ min: c.range[0], max: c.range[1], noNaN: true })]),
  ) as Record<string, fc.Arbitrary<number>>,
);

describe('the full pass (update)', () => {
  const paths = compilePaths(model, bodies, coordinates);

  it('gives the lengths and directions of polyline() on its own points, bit for bit', () => {
    const directions = new Float64Array(paths.directions.length);
    fc.assert(
      fc.property(posesArb, coordinatesArb, (poses, q) => {
        paths.update(packBodyPoses(poses, bodies), packCoordinates(model, q, coordinates));
        model.muscles.forEach((m, k) => {
          const first = paths.first[k]!;
          const count = paths.count[k]!;
          expect(paths.lengths[k], m.name).toBe(polyline(paths.points, first, count, directions));
          expect(Array.from(paths.directions.subarray(3 * first, 3 * (first + count))), m.name).toEqual(
            Array.from(directions.subarray(3 * first, 3 * (first + count))),
          );
        });
      }),
      { seed: 41, numRuns: 30 },
    );
  });
});
