// OpenSim LinearFunction: f(x) = slope * x + intercept (its `coefficients` are [slope, intercept]).
import type { ScalarFunction } from './scalarFunction.ts';

export class LinearFunction implements ScalarFunction {
  constructor(
    readonly slope: number,
    readonly intercept: number,
  ) {}
  value(x: number): number {
    return this.slope * x + this.intercept;
  }
  derivative(_x: number): number {
    return this.slope;
  }
}
