// OpenSim PolynomialFunction (SimTK::Function::Polynomial): coefficients from the highest power down,
// evaluated by Horner's rule as Simbody does.
import type { ScalarFunction } from './scalarFunction.ts';

export class PolynomialFunction implements ScalarFunction {
  readonly coefficients: Float64Array;
  constructor(coefficients: readonly number[]) {
    if (coefficients.length === 0) throw new Error('PolynomialFunction needs at least one coefficient');
    this.coefficients = Float64Array.from(coefficients);
  }
  value(x: number): number {
    const c = this.coefficients;
    let v = 0;
    for (let i = 0; i < c.length; i++) v = v * x + c[i]!;
    return v;
  }
  derivative(x: number): number {
    const c = this.coefficients;
    const n = c.length - 1;
    let v = 0;
    for (let i = 0; i < n; i++) v = v * x + (n - i) * c[i]!;
    return v;
  }
}
