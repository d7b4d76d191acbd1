import { describe, expect, it } from 'vitest';
import { LinearFunction } from '../../../src/model/function/linear.ts';
import { MultiplierFunction } from '../../../src/model/function/multiplier.ts';
import { SimmSpline } from '../../../src/model/function/simmSpline.ts';

describe('MultiplierFunction', () => {
  it('scales the value and the derivative of the function it holds', () => {
    const f = new MultiplierFunction(-0.8, new LinearFunction(2, 1));
    expect(f.value(3)).toBe(-0.8 * 7);
    expect(f.derivative(3)).toBe(-0.8 * 2);
    const s = new SimmSpline([-1, 0, 0.5, 2], [0, 1, 0.7, -1]);
    const g = new MultiplierFunction(1.7, s);
    for (const x of [-2, -0.3, 0.5, 1.1, 3]) {
      expect(g.value(x)).toBe(s.value(x) * 1.7);
      expect(g.derivative(x)).toBe(s.derivative(x) * 1.7);
    }
  });
});
