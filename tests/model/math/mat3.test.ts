// Body-fixed X-Y-Z angles out of a rotation and back (OpenSim's orientation convention); a rotation taking x onto
// a direction.
import { describe, expect, it } from 'vitest';
import {
  alignX,
  fromBodyFixedXYZ,
  multiply,
  toBodyFixedXYZ,
  transpose,
} from '../../../src/model/math/mat3.ts';

describe('body-fixed XYZ angles', () => {
  it('gives back the angles of a rotation made from them, and the rotation at gimbal lock', () => {
    let seed = 7;
    const next = () => {
      seed = (seed * 16807) % 2147483647;
      return seed / 2147483647;
    };
    let worst = 0;
    for (let k = 0; k < 200; k++) {
      const a = (next() - 0.5) * 2 * Math.PI;
      const b = (next() - 0.5) * 0.999 * Math.PI;
      const c = (next() - 0.5) * 2 * Math.PI;
      const back = toBodyFixedXYZ(fromBodyFixedXYZ(a, b, c));
      worst = Math.max(worst, Math.abs(back[0] - a), Math.abs(back[1] - b), Math.abs(back[2] - c));
    }
    // Measured 1.5e-14 rad (b within 0.0005 pi of the lock, where the angles grow ill-conditioned).
    expect(worst).toBeLessThan(1e-13);
    const locked = fromBodyFixedXYZ(0.4, Math.PI / 2, 0.3);
    const [a, b, c] = toBodyFixedXYZ(locked);
    expect(c).toBe(0);
    fromBodyFixedXYZ(a, b, c).forEach((x, i) => {
      expect(x).toBeCloseTo(locked[i]!, 14);
    });
  });
});

describe('alignX', () => {
  it('is a proper rotation whose first column is the unit direction, for directions near every axis', () => {
    const directions: [number, number, number][] = [
      [1, 0, 0],
      [0, -2, 0],
      [0, 0, 3],
      [0.3, -0.2, 0.9],
      [-1, 1e-9, 0],
    ];
    for (const [x, y, z] of directions) {
      const r = alignX({ x, y, z });
      const n = Math.sqrt(x * x + y * y + z * z);
      expect([r[0], r[3], r[6]].map((v, i) => v - [x, y, z][i]! / n).every((d) => Math.abs(d) < 1e-15)).toBe(
        true,
      );
      const rtr = multiply(transpose(r), r);
      for (let i = 0; i < 9; i++) expect(Math.abs(rtr[i]! - (i % 4 === 0 ? 1 : 0))).toBeLessThan(1e-15);
      const det =
        r[0] * (r[4] * r[8] - r[5] * r[7]) -
        r[1] * (r[3] * r[8] - r[5] * r[6]) +
        r[2] * (r[3] * r[7] - r[4] * r[6]);
      expect(Math.abs(det - 1)).toBeLessThan(1e-15);
    }
  });
});
