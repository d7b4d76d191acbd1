// OpenSim Constant: f(x) = value.
import type { ScalarFunction } from './scalarFunction.ts';

export class Constant implements ScalarFunction {
  constructor(readonly constant: number) {}
  value(_x: number): number {
    return this.constant;
  }
  derivative(_x: number): number {
    return 0;
  }
}
