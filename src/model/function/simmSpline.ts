// OpenSim's SimmSpline, evaluated as OpenSim 4.6 does (OpenSim/Common/SimmSpline.cpp): a cubic spline
// through the knots whose end conditions match the third derivative of the cubic through the first (last)
// four knots (Forsythe, Malcolm & Moler 1977, "Computer Methods for Mathematical Computations", SPLINE);
// with exactly 3 knots both end second derivatives are zero, with 2 it is the straight line through them.
// Outside the knots it continues along the end tangent.
import type { ScalarFunction } from './scalarFunction.ts';

// SimmMacros.h in OpenSim 4.6: TINY_NUMBER floors knot spacings, ROUNDOFF_ERROR snaps x onto an end knot.
const TINY_NUMBER = 1e-7; // OpenSim 4.6 SimmMacros.h
export const ROUNDOFF_ERROR = 2e-13; // OpenSim 4.6 SimmMacros.h

export class SimmSpline implements ScalarFunction {
  readonly x: Float64Array;
  readonly y: Float64Array;
  // On [x[k], x[k+1]]: y[k] + dx (b[k] + dx (c[k] + dx d[k])), dx = x - x[k].
  /** Cubic coefficients per knot (read by FunctionBank). */
  readonly b: Float64Array;
  readonly c: Float64Array;
  readonly d: Float64Array;

  constructor(x: readonly number[], y: readonly number[]) {
    const n = x.length;
    if (n < 2) throw new Error(`SimmSpline needs at least 2 knots, got ${n}`);
    if (y.length !== n) throw new Error(`SimmSpline has ${n} x values but ${y.length} y values`);
    for (let i = 1; i < n; i++) {
      if (!(x[i]! > x[i - 1]!)) throw new Error('SimmSpline x values must increase strictly');
    }
    this.x = Float64Array.from(x);
    this.y = Float64Array.from(y);
    this.b = new Float64Array(n);
    this.c = new Float64Array(n);
    this.d = new Float64Array(n);
    fitCoefficients(this.x, this.y, this.b, this.c, this.d);
  }

  /** Index k of the interval [x[k], x[k+1]] holding xv, for x[0] < xv < x[n-1] (bisection). */
  private interval(xv: number): number {
    return knotInterval(this.x, 0, this.x.length, xv);
  }

  value(xv: number): number {
    const { x, y, b, c, d } = this;
    const last = x.length - 1;
    if (Number.isNaN(xv)) return Number.NaN;
    if (xv < x[0]!) return y[0]! + (xv - x[0]!) * b[0]!;
    if (xv > x[last]!) return y[last]! + (xv - x[last]!) * b[last]!;
    if (Math.abs(xv - x[0]!) <= ROUNDOFF_ERROR) return y[0]!;
    if (Math.abs(xv - x[last]!) <= ROUNDOFF_ERROR) return y[last]!;
    const k = this.interval(xv);
    const dx = xv - x[k]!;
    return y[k]! + dx * (b[k]! + dx * (c[k]! + dx * d[k]!));
  }

  derivative(xv: number): number {
    const { x, b, c, d } = this;
    const last = x.length - 1;
    if (Number.isNaN(xv)) return Number.NaN;
    if (xv < x[0]! || Math.abs(xv - x[0]!) <= ROUNDOFF_ERROR) return b[0]!;
    if (xv > x[last]! || Math.abs(xv - x[last]!) <= ROUNDOFF_ERROR) return b[last]!;
    const k = this.interval(xv);
    const dx = xv - x[k]!;
    return b[k]! + dx * (2 * c[k]! + 3 * dx * d[k]!);
  }
}

/** Fills the polynomial coefficients b, c, d (SimmSpline::calcCoefficients' algorithm). */
function fitCoefficients(
  x: Float64Array,
  y: Float64Array,
  b: Float64Array,
  c: Float64Array,
  d: Float64Array,
): void {
  const n = x.length;
  const last = n - 1;
  const gap = (i: number, j: number) => Math.max(TINY_NUMBER, x[j]! - x[i]!);
  if (n === 2) {
    const slope = (y[1]! - y[0]!) / gap(0, 1);
    b.fill(slope);
    return;
  }
  const h = new Float64Array(last);
  for (let i = 0; i < last; i++) h[i] = gap(i, i + 1);

  // Tridiagonal system for sigma_i = y''(x_i) / 6: diagonal b, off-diagonal h, right-hand side c
  // (second divided differences inside).
  c[1] = (y[1]! - y[0]!) / h[0]!;
  for (let i = 1; i < last; i++) {
    b[i] = 2 * (h[i - 1]! + h[i]!);
    c[i + 1] = (y[i + 1]! - y[i]!) / h[i]!;
    c[i] = c[i + 1]! - c[i]!;
  }
  // End rows: the third derivative at each end equals that of the cubic through the four end knots
  // (with 3 knots the right-hand sides stay 0: natural ends).
  b[0] = -h[0]!;
  b[last] = -h[last - 1]!;
  c[0] = 0;
  c[last] = 0;
  if (n > 3) {
    const startDiff = c[2]! / gap(1, 3) - c[1]! / gap(0, 2);
    const endDiff = c[last - 1]! / gap(last - 2, last) - c[last - 2]! / gap(last - 3, last - 1);
    c[0] = (startDiff * h[0]! * h[0]!) / gap(0, 3);
    c[last] = (-endDiff * h[last - 1]! * h[last - 1]!) / gap(last - 3, last);
  }
  // Gaussian elimination without pivoting, then back substitution.
  for (let i = 1; i < n; i++) {
    const t = h[i - 1]! / b[i - 1]!;
    b[i] = b[i]! - t * h[i - 1]!;
    c[i] = c[i]! - t * c[i - 1]!;
  }
  c[last] = c[last]! / b[last]!;
  for (let i = last - 1; i >= 0; i--) c[i] = (c[i]! - h[i]! * c[i + 1]!) / b[i]!;

  // Cubic coefficients of each interval; the last knot keeps the end slope for extrapolation.
  b[last] = (y[last]! - y[last - 1]!) / h[last - 1]! + h[last - 1]! * (c[last - 1]! + 2 * c[last]!);
  for (let i = 0; i < last; i++) {
    b[i] = (y[i + 1]! - y[i]!) / h[i]! - h[i]! * (c[i + 1]! + 2 * c[i]!);
    d[i] = (c[i + 1]! - c[i]!) / h[i]!;
    c[i] = 3 * c[i]!;
  }
  c[last] = 3 * c[last]!;
  d[last] = d[last - 1]!;
}

/**
 * Bisection on the n knots of x from `first` (OpenSim's SimmSpline search): k with x[first + k] <= xv <
 * x[first + k + 1], for x[first] < xv < x[first + n - 1]. Shared with FunctionBank's flat knot arrays.
 */
export function knotInterval(x: Float64Array, first: number, n: number, xv: number): number {
  let lo = 0;
  let hi = n - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (xv < x[first + mid]!) hi = mid;
    else lo = mid;
  }
  return lo;
}
