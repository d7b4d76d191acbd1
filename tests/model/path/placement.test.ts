import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { POSE_STRIDE } from '../../../src/model/kinematics/layout.ts';
import { kinematicTree } from '../../../src/model/kinematics/tree.ts';
import * as m3 from '../../../src/model/math/mat3.ts';
import * as quat from '../../../src/model/math/quat.ts';
import { transformPoint } from '../../../src/model/math/transform.ts';
import { musclePoints } from '../../../src/model/path/musclePoints.ts';
import { evaluateLocals, isActive, place } from '../../../src/model/path/placement.ts';
import { pathState } from '../../../src/model/path/state.ts';
import { pathTables } from '../../../src/model/path/tables.ts';
import { rotationArb, unit } from '../../helpers/arbitraries.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const vectorArb = fc.tuple(unit, unit, unit);

describe('place', () => {
  it('is transformPoint of the body pose, bit for bit, with the offset R * local', () => {
    fc.assert(
      fc.property(
        fc.array(fc.tuple(rotationArb, vectorArb), { minLength: 3, maxLength: 3 }),
        vectorArb,
        (bodies, [x, y, z]) => {
          const rotations = new Float64Array(9 * bodies.length);
          const poses = new Float64Array(POSE_STRIDE * bodies.length);
          bodies.forEach(([r, t], b) => {
            poses.set([...t, r.x, r.y, r.z, r.w], POSE_STRIDE * b);
            quat.quatToMatrix(poses, POSE_STRIDE * b + 3, rotations, 9 * b);
          });
          bodies.forEach(([r, [tx, ty, tz]], b) => {
            const rotation = quat.toMat3(r);
            const expected = transformPoint({ rotation, translation: { x: tx, y: ty, z: tz } }, { x, y, z });
            const offset = m3.apply(rotation, { x, y, z });
            const p = place(rotations, poses, b, x, y, z);
            expect([p.px, p.py, p.pz]).toEqual([expected.x, expected.y, expected.z]);
            expect([p.ox, p.oy, p.oz]).toEqual([offset.x, offset.y, offset.z]);
          });
        },
      ),
      { seed: 3, numRuns: 100 },
    );
  });

  it('leaves a point on ground (body -1) where it is, negative zeros included', () => {
    const p = place(new Float64Array(0), new Float64Array(0), -1, -0, 0.25, -3);
    expect(p).toEqual({ ox: -0, oy: 0.25, oz: -3, px: -0, py: 0.25, pz: -3 });
    expect(Object.is(p.px, -0) && Object.is(p.ox, -0)).toBe(true);
  });
});

describe('point locations and presence', () => {
  // The readable API's CompiledPoints index coordinates in the kinematic tree's order.
  const coordinates = kinematicTree(model).coordinates;
  const bodies = model.bodies.map((b) => b.name);
  const tables = pathTables(model, bodies, coordinates);

  it('isActive is CompiledPoint.isActive, at and around the widened range ends', () => {
    const q = new Float64Array(coordinates.length);
    let conditional = 0;
    model.muscles.forEach((m, k) => {
      const points = musclePoints(model, m).points;
      m.path.forEach((p, i) => {
        const s = tables.first[k]! + i;
        const c = p.type === 'conditional' ? coordinates.indexOf(p.coordinate) : 0;
        const [lo, hi] = p.type === 'conditional' ? p.range : [0, 0];
        if (p.type === 'conditional') conditional++;
        for (const v of [lo, hi, lo - 1e-5, hi + 1e-5, lo - 2e-5, hi + 2e-5, (lo + hi) / 2, Number.NaN]) {
          q[c] = v;
          expect(isActive(tables.conditionCoordinate, tables.conditionLo, tables.conditionHi, q, s)).toBe(
            points[i]!.isActive(q),
          );
        }
        q[c] = 0;
      });
    });
    expect(conditional).toBeGreaterThan(20);
  });

  it('evaluateLocals gives CompiledPoint.local for every point, moving points bit for bit', () => {
    const state = pathState(tables);
    const coordinateArb = fc.record(
      Object.fromEntries(
        model.coordinates.map((c) => [c.name, fc.double({ min: c.range[0], max: c.range[1], noNaN: true })]),
      ) as Record<string, fc.Arbitrary<number>>,
    );
    fc.assert(
      fc.property(coordinateArb, (named) => {
        const q = Float64Array.from(coordinates, (c) => named[c]!);
        state.q.set(q);
        evaluateLocals(tables, state);
        const expected = new Float64Array(3);
        model.muscles.forEach((m, k) => {
          musclePoints(model, m).points.forEach((p, i) => {
            p.local(q, expected, 0);
            const s = tables.first[k]! + i;
            expect(Array.from(state.local.subarray(3 * s, 3 * s + 3)), p.name).toEqual(Array.from(expected));
          });
        });
      }),
      { seed: 17, numRuns: 20 },
    );
  });
});
