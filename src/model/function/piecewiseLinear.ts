// OpenSim's PiecewiseLinearFunction, evaluated as OpenSim 4.6 does (OpenSim/Common/PiecewiseLinearFunction.cpp):
// straight lines between the knots, the end slopes beyond them, x snapped onto an end knot within ROUNDOFF_ERROR,
// and its own bisection (which of the two intervals an inner knot falls in, and so the slope there, is where
// that search stops).
import type { ScalarFunction } from './scalarFunction.ts';
import { ROUNDOFF_ERROR } from './simmSpline.ts';

const TINY_NUMBER = 1e-7; // OpenSim 4.6 SimmMacros.h

export class PiecewiseLinearFunction implements ScalarFunction {
  readonly x: Float64Array;
  readonly y: Float64Array;
  /** Per knot: the slope of the interval it starts (the last knot keeps the one before). */
  readonly b: Float64Array;

  constructor(x: readonly number[], y: readonly number[]) {
    const n = x.length;
    if (n < 1) throw new Error('PiecewiseLinearFunction needs at least 1 knot');
    if (y.length !== n) throw new Error(`PiecewiseLinearFunction has ${n} x values but ${y.length} y values`);
    this.x = Float64Array.from(x);
    this.y = Float64Array.from(y);
    this.b = new Float64Array(n);
    for (let i = 0; i < n - 1; i++)
      this.b[i] = (y[i + 1]! - y[i]!) / Math.max(TINY_NUMBER, x[i + 1]! - x[i]!);
    if (n > 1) this.b[n - 1] = this.b[n - 2]!;
  }

  /** PiecewiseLinearFunction::calcValue's search: k with x[k] <= xv <= x[k + 1]. */
  private interval(xv: number): number {
    const x = this.x;
    let i = 0;
    let j = x.length;
    for (;;) {
      const k = (i + j) >> 1;
      if (xv < x[k]!) j = k;
      else if (xv > x[k + 1]!) i = k;
      else return k;
    }
  }

  value(xv: number): number {
    const { x, y, b } = this;
    const last = x.length - 1;
    if (xv < x[0]!) return y[0]! + (xv - x[0]!) * b[0]!;
    if (xv > x[last]!) return y[last]! + (xv - x[last]!) * b[last]!;
    if (Math.abs(xv - x[0]!) <= ROUNDOFF_ERROR) return y[0]!;
    if (Math.abs(xv - x[last]!) <= ROUNDOFF_ERROR) return y[last]!;
    const k = this.interval(xv);
    return y[k]! + (xv - x[k]!) * b[k]!;
  }

  derivative(xv: number): number {
    const { x, b } = this;
    const last = x.length - 1;
    if (xv < x[0]!) return b[0]!;
    if (xv > x[last]!) return b[last]!;
    if (Math.abs(xv - x[0]!) <= ROUNDOFF_ERROR) return b[0]!;
    if (Math.abs(xv - x[last]!) <= ROUNDOFF_ERROR) return b[last]!;
    return b[this.interval(xv)]!;
  }
}
