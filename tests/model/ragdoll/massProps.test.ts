import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import * as m3 from '../../../src/model/math/mat3.ts';
import { toMat3 } from '../../../src/model/math/quat.ts';
import { combine, fromGyration, principal } from '../../../src/model/ragdoll/massProps.ts';

describe('mass properties', () => {
  it('principal axes rebuild the inertia (R diag(I) R^T)', () => {
    fc.assert(
      fc.property(
        fc.array(fc.double({ min: -1, max: 1, noNaN: true }), { minLength: 6, maxLength: 6 }),
        (v) => {
          // A symmetric positive definite matrix: A A^T + I/10.
          const a = [v[0]!, v[1]!, v[2]!, v[3]!, v[4]!, v[5]!, v[0]! * v[5]!, v[1]! - v[4]!, 0.3];
          const aat = m3
            .multiply(a as unknown as m3.Mat3, m3.transpose(a as unknown as m3.Mat3))
            .map((x, i) => x + (i % 4 === 0 ? 0.1 : 0)) as unknown as m3.Mat3;
          const p = principal(aat);
          const r = toMat3(p.frame);
          const d: m3.Mat3 = [p.moments.x, 0, 0, 0, p.moments.y, 0, 0, 0, p.moments.z];
          const back = m3.multiply(m3.multiply(r, d), m3.transpose(r));
          back.forEach((x, i) => {
            expect(x).toBeCloseTo(aat[i]!, 9);
          });
        },
      ),
      { numRuns: 200 },
    );
  });

  it('combines two point-like masses by the parallel-axis theorem', () => {
    const a = fromGyration(2, { x: 0, y: 1, z: 0 }, 0, 0, 0);
    const b = fromGyration(2, { x: 0, y: -1, z: 0 }, 0, 0, 0);
    const c = combine([a, b]);
    expect(c.mass).toBe(4);
    expect(c.com.y).toBe(0);
    // About x and z: 4 kg at 1 m; about y: nothing.
    expect(c.inertia[0]).toBeCloseTo(4, 12);
    expect(c.inertia[4]).toBeCloseTo(0, 12);
    expect(c.inertia[8]).toBeCloseTo(4, 12);
  });
});
