// Many one-argument functions, each of its own coordinate, evaluated together in one flat loop: the physics
// step's moving path points (gait2392: 8 points, 24 SimmSplines of the knee angles). One call per pass instead
// of one per function: V8 does not inline SimmSpline.value there, so each call boxed its argument and result
// (about 11 bytes of garbage each). SimmSplines are flattened with SimmSpline.value's and .derivative's own
// arithmetic (the same bits); any other function is called.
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

  constructor(functions: readonly ScalarFunction[], argument: readonly number[]) {
    if (argument.length !== functions.length) throw new Error('FunctionBank: one argument per function');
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

  /** values[i] and slopes[i]: function i and its derivative at q[its argument], with one interval search. */
  evaluate(q: Float64Array, values: Float64Array, slopes: Float64Array): void {
    const { x, y, b, c, d } = this;
    for (let i = 0; i < this.size; i++) {
      const xv = q[this.argument[i]!]!;
      const n = this.count[i]!;
      if (n === 0) {
        values[i] = this.others[i]!.value(xv);
        slopes[i] = this.others[i]!.derivative(xv);
        continue;
      }
      const f = this.first[i]!;
      const last = f + n - 1;
      // SimmSpline.value's and .derivative's cases, in their order.
      let v: number;
      let s: number;
      if (Number.isNaN(xv)) {
        v = Number.NaN;
        s = Number.NaN;
      } else if (xv < x[f]!) {
        v = y[f]! + (xv - x[f]!) * b[f]!;
        s = b[f]!;
      } else if (xv > x[last]!) {
        v = y[last]! + (xv - x[last]!) * b[last]!;
        s = b[last]!;
      } else if (Math.abs(xv - x[f]!) <= ROUNDOFF_ERROR) {
        v = y[f]!;
        s = b[f]!;
      } else if (Math.abs(xv - x[last]!) <= ROUNDOFF_ERROR) {
        v = y[last]!;
        s = b[last]!;
      } else {
        const k = f + knotInterval(x, f, n, xv);
        const dx = xv - x[k]!;
        v = y[k]! + dx * (b[k]! + dx * (c[k]! + dx * d[k]!));
        s = b[k]! + dx * (2 * c[k]! + 3 * dx * d[k]!);
      }
      values[i] = v;
      slopes[i] = s;
    }
  }
}
