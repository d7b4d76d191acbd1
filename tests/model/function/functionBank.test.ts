import { describe, expect, it } from 'vitest';
import { Constant } from '../../../src/model/function/constant.ts';
import { FunctionBank } from '../../../src/model/function/functionBank.ts';
import { LinearFunction } from '../../../src/model/function/linear.ts';
import { SimmSpline } from '../../../src/model/function/simmSpline.ts';

describe('FunctionBank', () => {
  const functions = [
    new SimmSpline([-2.0944, -1.5, -1, -0.5, 0, 0.17], [0.01, 0.03, 0.02, -0.01, 0.005, 0.007]),
    new SimmSpline([0, 1], [1, 3]),
    new SimmSpline([-1, 0, 2], [0, 1, -1]),
    new Constant(0.25),
    new LinearFunction(2, -1),
  ];
  // Each function reads its own coordinate.
  const bank = new FunctionBank(functions, [3, 0, 1, 2, 4]);

  it("gives each function's value and derivative bit for bit, inside, at the knots and beyond", () => {
    const values = new Float64Array(functions.length);
    const slopes = new Float64Array(functions.length);
    const q = new Float64Array(5);
    const xs = [-3, -2.0944, -1.7, -1.5, -1 + 1e-14, -0.3, 0, 0.1, 0.17, 0.5, 1, 1.5, 2, 2.5, Number.NaN];
    for (const x of xs) {
      q.fill(x);
      bank.evaluate(q, values, slopes);
      functions.forEach((f, i) => {
        expect(Object.is(values[i], f.value(x)), `value ${i} at ${x}`).toBe(true);
        expect(Object.is(slopes[i], f.derivative(x)), `slope ${i} at ${x}`).toBe(true);
      });
    }
  });

  it('reads the coordinate each function was given', () => {
    const q = Float64Array.of(0.5, 1, 7, -0.5, 3);
    const values = new Float64Array(functions.length);
    bank.evaluate(q, values, new Float64Array(functions.length));
    expect(values[0]).toBe(functions[0]!.value(-0.5));
    expect(values[1]).toBe(functions[1]!.value(0.5));
    expect(values[4]).toBe(5);
    expect(() => new FunctionBank(functions, [0])).toThrow(/one argument/);
  });

  it('with ranges, takes each value at its argument clamped to the range and each slope as it is', () => {
    const ranges = [-2, 0.1, 0.2, 0.8, -0.5, 0.5, 0, 0, -1, 1];
    const clamped = new FunctionBank(functions, [3, 0, 1, 2, 4], ranges);
    const values = new Float64Array(functions.length);
    const slopes = new Float64Array(functions.length);
    const q = new Float64Array(5);
    for (const x of [-3, -2, -0.6, 0, 0.15, 0.5, 0.9, 2, Number.NaN]) {
      q.fill(x);
      clamped.evaluate(q, values, slopes);
      functions.forEach((f, i) => {
        const lo = ranges[2 * i]!;
        const hi = ranges[2 * i + 1]!;
        const at = Math.min(Math.max(x, lo), hi);
        expect(Object.is(values[i], f.value(at)), `value ${i} at ${x}`).toBe(true);
        expect(Object.is(slopes[i], f.derivative(x)), `slope ${i} at ${x}`).toBe(true);
      });
    }
    expect(() => new FunctionBank(functions, [3, 0, 1, 2, 4], [0, 1])).toThrow(/one range/);
  });
});
