import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { packBodyPoses, packCoordinates } from '../../../src/model/kinematics/packed.ts';
import { compilePaths } from '../../../src/model/path/compiled.ts';
import { polyline } from '../../../src/model/path/polyline.ts';
import { coordinatesArb as coordinatesOf, posesArb as posesOf } from '../../helpers/arbitraries.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const bodies = model.bodies.map((b) => b.name).reverse();
const coordinates = model.coordinates.map((c) => c.name).sort();

const posesArb = posesOf(bodies);
const coordinatesArb = coordinatesOf(model);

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
