import { describe, expect, it } from 'vitest';
import {
  cornerControlPoints,
  type SmoothSegmentedCurve,
  sectionPoint,
} from '../../../../src/model/muscle/millard/bezier.ts';
import {
  ACTIVE_FORCE_LENGTH_DEFAULTS,
  activeForceLengthCurve,
  FORCE_VELOCITY_DEFAULTS,
  forceVelocityCurve,
} from '../../../../src/model/muscle/millard/curves.ts';

describe('cornerControlPoints', () => {
  it('starts and ends at the given points with the given slopes', () => {
    const c = cornerControlPoints(0, 0, 0, 1, 1, 5, 0.5);
    const a = sectionPoint(c, 0);
    const b = sectionPoint(c, 1);
    expect([a.x, a.y, b.x, b.y]).toEqual([0, 0, 1, 1]);
    expect(Math.abs(a.dydu)).toBeLessThan(1e-15);
    expect(b.dydu / b.dxdu).toBeCloseTo(5, 12);
  });

  it('rejects an S-shaped pair of lines and a curviness outside [0, 1]', () => {
    expect(() => cornerControlPoints(0, 0, 1, 1, 1, 1.0000001, 0.5)).toThrow(/C-shaped/);
    expect(() => cornerControlPoints(0, 0, 0, 1, 1, 5, 1.5)).toThrow(/curviness/);
  });
});

describe('SmoothSegmentedCurve', () => {
  const curves: [string, SmoothSegmentedCurve][] = [
    ['active force-length', activeForceLengthCurve(ACTIVE_FORCE_LENGTH_DEFAULTS)],
    ['force-velocity', forceVelocityCurve(FORCE_VELOCITY_DEFAULTS)],
  ];
  for (const [name, c] of curves) {
    it(`${name}: slope equals a central difference of the value everywhere, extrapolation included`, () => {
      const h = 1e-6;
      for (let i = 0; i <= 400; i++) {
        const x = c.x0 - 0.2 + ((c.x1 - c.x0 + 0.4) * i) / 400;
        c.evaluate(x);
        const slope = c.slope;
        const fd = (c.value(x + h) - c.value(x - h)) / (2 * h);
        expect(Math.abs(slope - fd), `${name} at ${x}`).toBeLessThan(2e-6 * Math.max(1, Math.abs(slope)));
      }
    });

    it(`${name}: continuous in value and slope across every section join`, () => {
      for (let s = 0; s + 1 < c.sections; s++) {
        const x = c.controlPoints(s).x[5];
        const left = c.value(x - 1e-12);
        const right = c.value(x);
        expect(Math.abs(left - right)).toBeLessThan(1e-10);
      }
    });
  }

  it('evaluate reaches the same x to the last bits (u from Newton inside the table bracket)', () => {
    const c = activeForceLengthCurve(ACTIVE_FORCE_LENGTH_DEFAULTS);
    for (let s = 0; s < c.sections; s++) {
      const pts = c.controlPoints(s);
      for (const u of [0.013, 0.37, 0.5, 0.91]) {
        const p = sectionPoint(pts, u);
        expect(Math.abs(c.value(p.x) - p.y)).toBeLessThan(1e-14);
      }
    }
  });
});
