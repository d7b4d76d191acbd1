// Many one-argument functions, each of its own coordinate, evaluated together in one flat loop: the physics
// step's moving path points (gait2392: 8 points, 24 SimmSplines of the knee angles). One call per pass instead
// of one per function: V8 does not inline SimmSpline.value there, so each call boxed its argument and result
// (about 11 bytes of garbage each). SimmSplines are flattened with SimmSpline.value's and .derivative's own
// arithmetic (the same bits); any other function is called. With ranges, each value is taken at its argument
// clamped to the function's range and each slope at the argument as it is (MovingPathPoint's rule, point.ts).
import type { ScalarFunction } from './scalarFunction.ts';
import { knotInterval, ROUNDOFF_ERROR, SimmSpline } from './simmSpline.ts';

export class FunctionBank {
  readonly size: number;
  /** Per function: its argument's index in the coordinate array. */
  private readonly argument: Int32Array;
  /** Per function: its knots' range in the flat arrays (first, count); count 0 for a non-spline. */
  private readonly first: Int32Array;
  private readonly count: Int32Array;
  private readonly x: Float64Array;
  private readonly y: Float64Array;
  private readonly b: Float64Array;
  private readonly c: Float64Array;
  private readonly d: Float64Array;
  private readonly others: readonly (ScalarFunction | null)[];
  /** Per function: the range its value's argument is clamped to (lo, hi), or null for none. */
  private readonly ranges: Float64Array | null;
  /** The last spline evaluation's value and slope (evaluateSpline writes them: no tuple per call). */
  private v = 0;
  private s = 0;

  constructor(functions: readonly ScalarFunction[], argument: readonly number[], ranges?: ArrayLike<number>) {
    if (argument.length !== functions.length) throw new Error('FunctionBank: one argument per function');
    if (ranges !== undefined && ranges.length !== 2 * functions.length)
      throw new Error('FunctionBank: one range (lo, hi) per function');
    this.ranges = ranges === undefined ? null : Float64Array.from(ranges);
    this.size = functions.length;
    this.argument = Int32Array.from(argument);
    this.first = new Int32Array(this.size);
    this.count = new Int32Array(this.size);
    const splines = functions.map((f) => (f instanceof SimmSpline ? f : null));
    const knots = splines.reduce((n, s) => n + (s ? s.x.length : 0), 0);
    this.x = new Float64Array(knots);
    this.y = new Float64Array(knots);
    this.b = new Float64Array(knots);
    this.c = new Float64Array(knots);
    this.d = new Float64Array(knots);
    let at = 0;
    splines.forEach((s, i) => {
      if (!s) return;
      this.first[i] = at;
      this.count[i] = s.x.length;
      this.x.set(s.x, at);
      this.y.set(s.y, at);
      this.b.set(s.b, at);
      this.c.set(s.c, at);
      this.d.set(s.d, at);
      at += s.x.length;
    });
    this.others = functions.map((f) => (f instanceof SimmSpline ? null : f));
  }

  /**
   * values[i] and slopes[i]: function i and its derivative at q[its argument] (the value at the argument clamped
   * to the function's range, when the bank has ranges), with one interval search when the argument is in range.
   */
  evaluate(q: Float64Array, values: Float64Array, slopes: Float64Array): void {
    const ranges = this.ranges;
    for (let i = 0; i < this.size; i++) {
      const xv = q[this.argument[i]!]!;
      let xc = xv;
      if (ranges !== null) {
        const lo = ranges[2 * i]!;
        const hi = ranges[2 * i + 1]!;
        xc = Math.min(Math.max(xv, lo), hi);
      }
      const n = this.count[i]!;
      if (n === 0) {
        values[i] = this.others[i]!.value(xc);
        slopes[i] = this.others[i]!.derivative(xv);
        continue;
      }
      this.evaluateSpline(i, xc);
      values[i] = this.v;
      if (xc !== xv) this.evaluateSpline(i, xv);
      slopes[i] = this.s;
    }
  }

  /** Spline i's value and slope at xv into this.v and this.s. */
  private evaluateSpline(i: number, xv: number): void {
    const { x, y, b, c, d } = this;
    const f = this.first[i]!;
    const n = this.count[i]!;
    const last = f + n - 1;
    // SimmSpline.value's and .derivative's cases, in their order.
    if (Number.isNaN(xv)) {
      this.v = Number.NaN;
      this.s = Number.NaN;
    } else if (xv < x[f]!) {
      this.v = y[f]! + (xv - x[f]!) * b[f]!;
      this.s = b[f]!;
    } else if (xv > x[last]!) {
      this.v = y[last]! + (xv - x[last]!) * b[last]!;
      this.s = b[last]!;
    } else if (Math.abs(xv - x[f]!) <= ROUNDOFF_ERROR) {
      this.v = y[f]!;
      this.s = b[f]!;
    } else if (Math.abs(xv - x[last]!) <= ROUNDOFF_ERROR) {
      this.v = y[last]!;
      this.s = b[last]!;
    } else {
      const k = f + knotInterval(x, f, n, xv);
      const dx = xv - x[k]!;
      this.v = y[k]! + dx * (b[k]! + dx * (c[k]! + dx * d[k]!));
      this.s = b[k]! + dx * (2 * c[k]! + 3 * dx * d[k]!);
    }
  }
}
