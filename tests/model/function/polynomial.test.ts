import { describe, expect, it } from 'vitest';
import { PolynomialFunction } from '../../../src/model/function/polynomial.ts';

describe('PolynomialFunction', () => {
  // 0.3 x^3 - 0.2 x^2 + 0.9 x + 0.05: coefficients from the highest power down, as OpenSim's.
  const p = new PolynomialFunction([0.3, -0.2, 0.9, 0.05]);

  it('evaluates highest power first', () => {
    expect(p.value(0)).toBe(0.05);
    expect(p.value(2)).toBeCloseTo(0.3 * 8 - 0.2 * 4 + 1.8 + 0.05, 15);
    expect(new PolynomialFunction([7]).value(123)).toBe(7);
  });

  it('differentiates: 0.9 x^2 - 0.4 x + 0.9, and a constant has slope 0', () => {
    for (const x of [-1.3, 0, 0.4, 2]) expect(p.derivative(x)).toBeCloseTo(0.9 * x * x - 0.4 * x + 0.9, 14);
    expect(new PolynomialFunction([7]).derivative(1)).toBe(0);
  });

  it('refuses no coefficient', () => {
    expect(() => new PolynomialFunction([])).toThrow('at least one coefficient');
  });
});
