import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { C_MA, C_MI, muscleColour, srgbToLinear } from '../../src/ui/colour.ts';

describe('muscle colour (seed eq. 10)', () => {
  it('is C_MI at rest, C_MA fully active, halfway at 0.5', () => {
    expect(muscleColour(0)).toEqual([1, 0, 0]);
    expect(muscleColour(1)).toEqual([0, 0.8, 0]);
    expect(muscleColour(0.5)).toEqual([0.5, 0.4, 0]);
    expect(C_MI).toEqual([1, 0, 0]);
    expect(C_MA).toEqual([0, 0.8, 0]);
  });

  it('clamps activation and treats NaN as rest', () => {
    expect(muscleColour(-3)).toEqual(muscleColour(0));
    expect(muscleColour(7)).toEqual(muscleColour(1));
    expect(muscleColour(Number.NaN)).toEqual(muscleColour(0));
  });

  it('writes at an offset, red falling and green rising with activation', () => {
    const out = new Float32Array(6);
    muscleColour(0.25, out, 3);
    expect(Array.from(out.slice(0, 3))).toEqual([0, 0, 0]);
    expect(out[3]).toBeCloseTo(0.75, 7);
    expect(out[4]).toBeCloseTo(0.2, 7);
    fc.assert(
      fc.property(
        fc.double({ min: 0, max: 1, noNaN: true }),
        fc.double({ min: 0, max: 1, noNaN: true }),
        (a, b) => {
          const [ra, ga] = muscleColour(a);
          const [rb, gb] = muscleColour(b);
          if (a < b) {
            expect(ra!).toBeGreaterThanOrEqual(rb!);
            expect(ga!).toBeLessThanOrEqual(gb!);
          }
        },
      ),
    );
  });

  it('converts sRGB to linear at the standard points', () => {
    expect(srgbToLinear(0)).toBe(0);
    expect(srgbToLinear(1)).toBeCloseTo(1, 12);
    expect(srgbToLinear(0.04045)).toBeCloseTo(0.04045 / 12.92, 12);
    expect(srgbToLinear(0.5)).toBeCloseTo(0.21404, 5);
  });
});
