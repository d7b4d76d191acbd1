import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { polyline } from '../../../src/model/path/polyline.ts';

describe('polyline', () => {
  it('sums its segment lengths and pulls each point toward its neighbours', () => {
    const p = Float64Array.of(0, 0, 0, 1, 0, 0, 1, 2, 0);
    const directions = new Float64Array(9);
    expect(polyline(p, 0, 3, directions)).toBe(3);
    expect(Array.from(directions)).toEqual([1, 0, 0, -1, 1, 0, 0, -1, 0]);
    expect(polyline(p, 0, 3, null)).toBe(3);
  });

  it('adds nothing for a zero-length segment', () => {
    const p = Float64Array.of(0, 0, 0, 0, 0, 0, 0, 3, 0);
    const directions = new Float64Array(9).fill(7);
    expect(polyline(p, 0, 3, directions)).toBe(3);
    expect(Array.from(directions)).toEqual([0, 0, 0, 0, 1, 0, 0, -1, 0]);
  });

  it('reads and writes only its own points', () => {
    const p = Float64Array.of(9, 9, 9, 0, 0, 0, 0, 0, 2, 9, 9, 9);
    const directions = new Float64Array(12).fill(5);
    expect(polyline(p, 1, 2, directions)).toBe(2);
    expect(Array.from(directions)).toEqual([5, 5, 5, 0, 0, 1, 0, 0, -1, 5, 5, 5]);
    expect(polyline(p, 1, 1, null)).toBe(0);
  });

  it('pulls its points with forces that sum to zero', () => {
    const xyz = fc.double({ min: -1, max: 1, noNaN: true });
    fc.assert(
      fc.property(fc.array(fc.tuple(xyz, xyz, xyz), { minLength: 2, maxLength: 8 }), (list) => {
        const p = Float64Array.from(list.flat());
        const directions = new Float64Array(p.length);
        polyline(p, 0, list.length, directions);
        for (let c = 0; c < 3; c++) {
          let sum = 0;
          for (let i = c; i < p.length; i += 3) sum += directions[i]!;
          expect(Math.abs(sum)).toBeLessThan(1e-14);
        }
      }),
      { seed: 5, numRuns: 200 },
    );
  });
});
