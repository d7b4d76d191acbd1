// Body-fixed X-Y-Z angles out of a rotation and back (OpenSim's orientation convention).
import { describe, expect, it } from 'vitest';
import { fromBodyFixedXYZ, toBodyFixedXYZ } from '../../../src/model/math/mat3.ts';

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
