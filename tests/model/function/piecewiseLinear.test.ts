import { describe, expect, it } from 'vitest';
import { PiecewiseLinearFunction } from '../../../src/model/function/piecewiseLinear.ts';

describe('PiecewiseLinearFunction', () => {
  const f = new PiecewiseLinearFunction([-1.5, -0.3, 0.4, 1.5], [0.01, 0.02, 0.012, 0.03]);
  const slope = (i: number) => (f.y[i + 1]! - f.y[i]!) / (f.x[i + 1]! - f.x[i]!);

  it('goes straight between the knots and through them', () => {
    expect(f.value(-1.5)).toBe(0.01);
    expect(f.value(1.5)).toBe(0.03);
    expect(f.value(0)).toBeCloseTo(0.02 + 0.3 * slope(1), 15);
    expect(f.derivative(0)).toBe(slope(1));
  });

  it("takes at an inner knot the interval OpenSim 4.6's bisection stops at", () => {
    // Its search starts at k = 2 (of 4 knots): x = 0.4 = x2 stops there at once, x = -0.3 = x1 one halving later;
    // both lie in the interval the knot starts.
    expect(f.derivative(0.4)).toBe(slope(2));
    expect(f.derivative(-0.3)).toBe(slope(1));
    const g = new PiecewiseLinearFunction([0, 1, 2, 3, 4, 5, 6, 7], [0, 1, 0, 1, 0, 1, 0, 1]);
    // With 8 knots, x = 1 is reached from k = 2 through k = 1 (in [x1, x2]), x = 3 stops at k = 2 (in [x2, x3]).
    expect(g.derivative(1)).toBe(-1);
    expect(g.derivative(3)).toBe(1);
  });

  it('continues along the end slopes beyond the knots', () => {
    expect(f.value(-2)).toBeCloseTo(0.01 - 0.5 * slope(0), 15);
    expect(f.value(2)).toBeCloseTo(0.03 + 0.5 * slope(2), 15);
    expect(f.derivative(-2)).toBe(slope(0));
    expect(f.derivative(2)).toBe(slope(2));
  });
});
