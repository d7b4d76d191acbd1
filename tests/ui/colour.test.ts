import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  C_MA,
  C_MI,
  CB_FULL,
  CB_REST,
  COLOUR_SCALES,
  cssColour,
  muscleColour,
  type Rgb,
  scaleColour,
  scaleGradient,
  srgbToLinear,
} from '../../src/ui/colour.ts';

/**
 * Machado G.M., Oliveira M.M., Fernandes L.A.F. (2009), A physiologically-based model for simulation of color
 * vision deficiency, IEEE TVCG 15:1291-1298: the dichromacy matrices (severity 1.0), on linear sRGB.
 */
const DICHROMACY: Readonly<Record<string, readonly (readonly [number, number, number])[]>> = {
  protanopia: [
    [0.152286, 1.052583, -0.204868],
    [0.114503, 0.786281, 0.099216],
    [-0.003882, -0.048116, 1.051998],
  ],
  deuteranopia: [
    [0.367322, 0.860646, -0.227968],
    [0.280085, 0.672501, 0.047413],
    [-0.01182, 0.04294, 0.968881],
  ],
  tritanopia: [
    [1.255528, -0.076749, -0.178779],
    [-0.078411, 0.930809, 0.147602],
    [0.004733, 0.691367, 0.3039],
  ],
};

/** CIELAB (D65) of a display colour as one of these viewers sees it (null: normal vision). */
function lab(c: ArrayLike<number>, vision: string | null): [number, number, number] {
  let l = [srgbToLinear(c[0]!), srgbToLinear(c[1]!), srgbToLinear(c[2]!)];
  const m = vision ? DICHROMACY[vision]! : null;
  if (m) l = m.map((row) => Math.min(1, Math.max(0, row[0] * l[0]! + row[1] * l[1]! + row[2] * l[2]!)));
  // IEC 61966-2-1 sRGB to XYZ (D65), then CIE 1976 L*a*b* with the D65 white (0.95047, 1, 1.08883).
  const x = 0.4124 * l[0]! + 0.3576 * l[1]! + 0.1805 * l[2]!;
  const y = 0.2126 * l[0]! + 0.7152 * l[1]! + 0.0722 * l[2]!;
  const z = 0.0193 * l[0]! + 0.1192 * l[1]! + 0.9505 * l[2]!;
  const f = (t: number) => (t > 216 / 24389 ? Math.cbrt(t) : ((24389 / 27) * t + 16) / 116);
  const [fx, fy, fz] = [f(x / 0.95047), f(y), f(z / 1.08883)];
  return [116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)];
}

/** CIE 1976 colour difference between rest and full activation of a scale, for one viewer. */
function restToFull(ends: readonly [Rgb, Rgb], vision: string | null): number {
  const a = lab(ends[0], vision);
  const b = lab(ends[1], vision);
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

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

describe('muscle colour scales', () => {
  it('seed is eq. 10 exactly; cb runs from Okabe-Ito blue to orange by the same formula', () => {
    expect(COLOUR_SCALES).toEqual(['seed', 'cb']);
    fc.assert(
      fc.property(fc.double({ min: -1, max: 2 }), (a) => {
        expect(scaleColour('seed', a)).toEqual(muscleColour(a));
      }),
    );
    expect(scaleColour('cb', 0)).toEqual([0, 114 / 255, 178 / 255]);
    expect(scaleColour('cb', 1)).toEqual([230 / 255, 159 / 255, 0]);
    expect(scaleColour('cb', Number.NaN)).toEqual(scaleColour('cb', 0));
    expect(scaleColour('cb', 9)).toEqual(scaleColour('cb', 1));
    const out = new Float32Array(6);
    scaleColour('cb', 0.5, out, 3);
    expect(out[3]).toBeCloseTo(115 / 255, 6);
    expect(out[4]).toBeCloseTo(136.5 / 255, 6);
    expect(out[5]).toBeCloseTo(89 / 255, 6);
  });

  it('the seed scale collapses for a deuteranope; cb keeps rest and full apart for every dichromacy', () => {
    // Measured: seed 154 (normal), 45 (protanopia), 10 (deuteranopia), 143 (tritanopia); cb 120, 110, 122, 79.1.
    expect(restToFull([C_MI, C_MA], 'deuteranopia')).toBeLessThan(11);
    expect(restToFull([C_MI, C_MA], 'protanopia')).toBeLessThan(46);
    for (const vision of [null, 'protanopia', 'deuteranopia', 'tritanopia']) {
      expect(restToFull([CB_REST, CB_FULL], vision), String(vision)).toBeGreaterThan(79);
    }
  });

  it('cb grows lighter with activation (it reads in greyscale too)', () => {
    let last = -1;
    for (let i = 0; i <= 100; i++) {
      const l = lab(scaleColour('cb', i / 100), null)[0];
      expect(l).toBeGreaterThan(last);
      last = l;
    }
    expect(lab(CB_REST, null)[0]).toBeCloseTo(45.97, 2);
    expect(lab(CB_FULL, null)[0]).toBeCloseTo(70.61, 2);
  });

  it('writes CSS colours and a rest-to-full gradient', () => {
    expect(cssColour([1, 0, 0])).toBe('rgb(255 0 0)');
    expect(cssColour([2, -1, 0.5])).toBe('rgb(255 0 128)');
    expect(scaleGradient('cb', 3)).toBe(
      'linear-gradient(to right, rgb(0 114 178), rgb(115 137 89), rgb(230 159 0))',
    );
    expect(scaleGradient('seed', 2)).toBe('linear-gradient(to right, rgb(255 0 0), rgb(0 204 0))');
  });
});
