// OpenSim MultiplierFunction: scale * f(x) (MultiplierFunction.cpp multiplies the value and every derivative).
import type { ScalarFunction } from './scalarFunction.ts';

export class MultiplierFunction implements ScalarFunction {
  constructor(
    readonly scale: number,
    readonly inner: ScalarFunction,
  ) {}
  value(x: number): number {
    return this.inner.value(x) * this.scale;
  }
  derivative(x: number): number {
    return this.inner.derivative(x) * this.scale;
  }
}
