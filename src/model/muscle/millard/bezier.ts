// Quintic Bezier curves as OpenSim 4.6 builds and evaluates them (OpenSim/Common/SegmentedQuinticBezierToolkit.cpp
// and SmoothSegmentedFunction.cpp): a curve is a chain of C-shaped "corner" sections, each a quintic Bezier in a
// parameter u in [0, 1] for x and for y, extrapolated linearly outside [x0, x1]. Evaluating y at x needs u(x):
// OpenSim starts Newton's method from a cubic spline fit of u(x) (100 samples per section) and stops once
// |x(u) - x| <= 100 eps; here the start is a cubic Hermite interpolation of exact roots tabulated at evenly spaced
// x (with du/dx = 1 / (dx/du) there), good to ~1e-12, and Newton polishes it inside that cell's bracket, so both
// land on the same root (they differ by < 1e-14 in u) and one Newton step usually suffices.

/** SimTK::Eps. */
const EPS = 2.220446049250313e-16;
/** sqrt(SimTK::Eps), the parallel-lines threshold of calcQuinticBezierCornerControlPoints. */
const ROOT_EPS = Math.sqrt(EPS);
/** Intervals of the u(x) start table per section (any count gives the same roots; 256 keeps Newton at one step). */
const TABLE_INTERVALS = 256;
/** A Newton step this small leaves an error of order its square: done. */
const DONE_STEP = 1e-8;
const MAX_NEWTON = 40;

/** Six x and six y control points of one corner section. */
export interface CornerControlPoints {
  readonly x: readonly [number, number, number, number, number, number];
  readonly y: readonly [number, number, number, number, number, number];
}

/**
 * SegmentedQuinticBezierToolkit::calcQuinticBezierCornerControlPoints: the corner from (x0, y0) with slope dydx0 to
 * (x1, y1) with slope dydx1; the inner points sit `curviness` of the way towards the lines' intersection.
 */
export function cornerControlPoints(
  x0: number,
  y0: number,
  dydx0: number,
  x1: number,
  y1: number,
  dydx1: number,
  curviness: number,
): CornerControlPoints {
  if (!(curviness >= 0 && curviness <= 1)) throw new Error('Bezier corner: curviness must lie in [0, 1]');
  const xC =
    Math.abs(dydx0 - dydx1) > ROOT_EPS
      ? (y1 - y0 - x1 * dydx1 + x0 * dydx0) / (dydx0 - dydx1)
      : (x1 + x0) / 2;
  const yC = (xC - x1) * dydx1 + y1;
  const xCx0 = xC - x0;
  const yCy0 = yC - y0;
  const xCx1 = xC - x1;
  const yCy1 = yC - y1;
  const x0x1 = x1 - x0;
  const y0y1 = y1 - y0;
  const a = xCx0 * xCx0 + yCy0 * yCy0;
  const b = xCx1 * xCx1 + yCy1 * yCy1;
  const c = x0x1 * x0x1 + y0y1 * y0y1;
  if (!(c > a && c > b)) {
    throw new Error('Bezier corner: the two lines must meet in a C-shaped corner, not an S');
  }
  const x0m = x0 + curviness * xCx0;
  const y0m = y0 + curviness * yCy0;
  const x1m = x1 + curviness * xCx1;
  const y1m = y1 + curviness * yCy1;
  return { x: [x0, x0m, x0m, x1m, x1m, x1], y: [y0, y0m, y0m, y1m, y1m, y1] };
}

/** calcQuinticBezierCurveDerivU order 0, OpenSim's expanded form. `p` holds the six points from index `o`. */
function bezierValue(u: number, p: Float64Array, o: number): number {
  const u5 = 1;
  const u4 = u;
  const u3 = u4 * u;
  const u2 = u3 * u;
  const u1 = u2 * u;
  const u0 = u1 * u;
  const t2 = u1 * 5;
  const t3 = u2 * 10;
  const t4 = u3 * 10;
  const t5 = u4 * 5;
  const t9 = u0 * 5;
  const t10 = u1 * 20;
  const t11 = u2 * 30;
  const t15 = u0 * 10;
  return (
    p[o]! * (u0 * -1 + t2 - t3 + t4 - t5 + u5 * 1) +
    p[o + 1]! * (t9 - t10 + t11 + u3 * -20 + t5) +
    p[o + 2]! * (-t15 + u1 * 30 - t11 + t4) +
    p[o + 3]! * (t15 - t10 + t3) +
    p[o + 4]! * (-t9 + t2) +
    p[o + 5]! * u0 * 1
  );
}

/** calcQuinticBezierCurveDerivU order 1, OpenSim's expanded form. */
function bezierSlope(u: number, p: Float64Array, o: number): number {
  const t1 = u * u;
  const t2 = t1 * t1;
  const t4 = t1 * u;
  const t5 = t4 * 20;
  const t6 = t1 * 30;
  const t7 = u * 20;
  const t10 = t2 * 25;
  const t11 = t4 * 80;
  const t12 = t1 * 90;
  const t16 = t2 * 50;
  return (
    p[o]! * (t2 * -5 + t5 - t6 + t7 - 5) +
    p[o + 1]! * (t10 - t11 + t12 + u * -40 + 5) +
    p[o + 2]! * (-t16 + t4 * 120 - t12 + t7) +
    p[o + 3]! * (t16 - t11 + t6) +
    p[o + 4]! * (-t10 + t5) +
    p[o + 5]! * t2 * 5
  );
}

/** d(x(u))/du at u, and x(u), of one section (exported for tests). */
export function sectionPoint(
  points: CornerControlPoints,
  u: number,
): { x: number; y: number; dxdu: number; dydu: number } {
  const px = Float64Array.from(points.x);
  const py = Float64Array.from(points.y);
  return {
    x: bezierValue(u, px, 0),
    y: bezierValue(u, py, 0),
    dxdu: bezierSlope(u, px, 0),
    dydu: bezierSlope(u, py, 0),
  };
}

/**
 * OpenSim's SmoothSegmentedFunction: corner sections joined end to end, linear beyond [x0, x1] with the given end
 * values and slopes. evaluate() leaves y in `y` and dy/dx in `slope` (no allocation; one curve may serve many
 * muscles, single-threaded).
 */
export class SmoothSegmentedCurve {
  readonly x0: number;
  readonly x1: number;
  readonly y0: number;
  readonly y1: number;
  readonly dydx0: number;
  readonly dydx1: number;
  readonly sections: number;
  /** y and dy/dx at the last evaluate(). */
  y = 0;
  slope = 0;
  /** evaluate()'s x, for inside(). */
  private at = 0;
  /** solveU's answer (a double returned from a call V8 does not inline is a new heap number). */
  private readonly u = new Float64Array(1);
  private readonly px: Float64Array;
  private readonly py: Float64Array;
  /** Per section: x at its start and the table step; then TABLE_INTERVALS + 1 u values. */
  private readonly start: Float64Array;
  private readonly step: Float64Array;
  private readonly table: Float64Array;
  /** du/dx at each table point. */
  private readonly tableSlope: Float64Array;

  constructor(
    corners: readonly CornerControlPoints[],
    x0: number,
    x1: number,
    y0: number,
    y1: number,
    dydx0: number,
    dydx1: number,
  ) {
    const n = corners.length;
    this.sections = n;
    this.x0 = x0;
    this.x1 = x1;
    this.y0 = y0;
    this.y1 = y1;
    this.dydx0 = dydx0;
    this.dydx1 = dydx1;
    this.px = new Float64Array(6 * n);
    this.py = new Float64Array(6 * n);
    corners.forEach((c, s) => {
      this.px.set(c.x, 6 * s);
      this.py.set(c.y, 6 * s);
    });
    this.start = new Float64Array(n);
    this.step = new Float64Array(n);
    this.table = new Float64Array(n * (TABLE_INTERVALS + 1));
    this.tableSlope = new Float64Array(n * (TABLE_INTERVALS + 1));
    for (let s = 0; s < n; s++) {
      const a = this.px[6 * s]!;
      const b = this.px[6 * s + 5]!;
      this.start[s] = a;
      this.step[s] = (b - a) / TABLE_INTERVALS;
      const t = s * (TABLE_INTERVALS + 1);
      this.table[t] = 0;
      this.table[t + TABLE_INTERVALS] = 1;
      for (let k = 1; k < TABLE_INTERVALS; k++) this.table[t + k] = this.bisectU(s, a + k * this.step[s]!);
      for (let k = 0; k <= TABLE_INTERVALS; k++) {
        const d = 1 / bezierSlope(this.table[t + k]!, this.px, 6 * s);
        this.tableSlope[t + k] = Number.isFinite(d) ? d : Number.NaN;
      }
    }
  }

  /** Control points of section s (for tests and inspection). */
  controlPoints(s: number): CornerControlPoints {
    const o = 6 * s;
    const x = this.px;
    const y = this.py;
    return {
      x: [x[o]!, x[o + 1]!, x[o + 2]!, x[o + 3]!, x[o + 4]!, x[o + 5]!],
      y: [y[o]!, y[o + 1]!, y[o + 2]!, y[o + 3]!, y[o + 4]!, y[o + 5]!],
    };
  }

  /**
   * y(x) into `y`, dy/dx into `slope` (not returned: a double returned from a call V8 does not inline is a new
   * heap number, and the muscles evaluate their curves thousands of times a step).
   */
  evaluate(x: number): void {
    if (x < this.x0) {
      this.slope = this.dydx0;
      this.y = this.y0 + this.dydx0 * (x - this.x0);
    } else if (x > this.x1) {
      this.slope = this.dydx1;
      this.y = this.y1 + this.dydx1 * (x - this.x1);
    } else if (!(x <= this.x1)) {
      this.slope = Number.NaN;
      this.y = Number.NaN;
    } else {
      // x handed over in a field: this stays small enough for V8 to inline into its callers, and the call
      // below passes no double (one passed to or returned from a call V8 does not inline is a new heap number)
      this.at = x;
      this.inside();
    }
  }

  /** evaluate() within [x0, x1], at `at`. */
  private inside(): void {
    const s = this.sectionOf();
    this.solveU(s);
    const u = this.u[0]!;
    const o = 6 * s;
    const px = this.px;
    const py = this.py;
    // bezierSlope's and bezierValue's expressions written out (a double passed to or returned from a call V8
    // does not inline is a new heap number), the slope's basis shared by x and y: the same operations
    const t1 = u * u;
    const t2 = t1 * t1;
    const t4 = t1 * u;
    const t5 = t4 * 20;
    const t6 = t1 * 30;
    const t7 = u * 20;
    const t10 = t2 * 25;
    const t11 = t4 * 80;
    const t12 = t1 * 90;
    const t16 = t2 * 50;
    const d0 = t2 * -5 + t5 - t6 + t7 - 5;
    const d1 = t10 - t11 + t12 + u * -40 + 5;
    const d2 = -t16 + t4 * 120 - t12 + t7;
    const d3 = t16 - t11 + t6;
    const d4 = -t10 + t5;
    const dydu =
      py[o]! * d0 +
      py[o + 1]! * d1 +
      py[o + 2]! * d2 +
      py[o + 3]! * d3 +
      py[o + 4]! * d4 +
      py[o + 5]! * t2 * 5;
    const dxdu =
      px[o]! * d0 +
      px[o + 1]! * d1 +
      px[o + 2]! * d2 +
      px[o + 3]! * d3 +
      px[o + 4]! * d4 +
      px[o + 5]! * t2 * 5;
    this.slope = dydu / dxdu;
    const u3 = u * u;
    const u2 = u3 * u;
    const u1 = u2 * u;
    const u0 = u1 * u;
    const v2 = u1 * 5;
    const v3 = u2 * 10;
    const v4 = u3 * 10;
    const v5 = u * 5;
    const v9 = u0 * 5;
    const v10 = u1 * 20;
    const v11 = u2 * 30;
    const v15 = u0 * 10;
    this.y =
      py[o]! * (u0 * -1 + v2 - v3 + v4 - v5 + 1 * 1) +
      py[o + 1]! * (v9 - v10 + v11 + u3 * -20 + v5) +
      py[o + 2]! * (-v15 + u1 * 30 - v11 + v4) +
      py[o + 3]! * (v15 - v10 + v3) +
      py[o + 4]! * (-v9 + v2) +
      py[o + 5]! * u0 * 1;
  }

  /** y(x) alone (the value evaluate gives; `slope` and `y` are left as they were). */
  value(x: number): number {
    const keepSlope = this.slope;
    const keepY = this.y;
    this.evaluate(x);
    const y = this.y;
    this.slope = keepSlope;
    this.y = keepY;
    return y;
  }

  /** SegmentedQuinticBezierToolkit::calcIndex: the first section with start <= x < end (the last at its end). */
  private sectionOf(): number {
    const x = this.at;
    const px = this.px;
    const n = this.sections;
    for (let s = 0; s < n; s++) if (x >= px[6 * s]! && x < px[6 * s + 5]!) return s;
    return n - 1;
  }

  /**
   * u in [0, 1] with x(u) = x within section s, into u[0] (a double returned from a call V8 does not inline is
   * a new heap object): Newton inside the start table's bracket.
   */
  private solveU(s: number): void {
    const x = this.at;
    const o = 6 * s;
    const px = this.px;
    const h = this.step[s]!;
    let k = h > 0 ? Math.floor((x - this.start[s]!) / h) : 0;
    if (k < 0) k = 0;
    else if (k >= TABLE_INTERVALS) k = TABLE_INTERVALS - 1;
    const t = s * (TABLE_INTERVALS + 1) + k;
    let lo = this.table[t]!;
    let hi = this.table[t + 1]!;
    let u: number;
    if (h > 0) {
      const r = (x - (this.start[s]! + k * h)) / h;
      const sa = this.tableSlope[t]! * h;
      const sb = this.tableSlope[t + 1]! * h;
      const q = 1 - r;
      u =
        Number.isFinite(sa) && Number.isFinite(sb)
          ? (1 + 2 * r) * q * q * lo + r * q * q * sa + r * r * (3 - 2 * r) * hi + r * r * (r - 1) * sb
          : lo + (hi - lo) * r;
      if (!(u >= lo && u <= hi)) u = lo + (hi - lo) * r;
    } else u = 0.5 * (lo + hi);
    const p0 = px[o]!;
    const p1 = px[o + 1]!;
    const p2 = px[o + 2]!;
    const p3 = px[o + 3]!;
    const p4 = px[o + 4]!;
    const p5 = px[o + 5]!;
    for (let i = 0; i < MAX_NEWTON; i++) {
      // bezierValue(u, px, o) - x and bezierSlope(u, px, o) written out: the same operations
      const u3 = u * u;
      const u2 = u3 * u;
      const u1 = u2 * u;
      const u0 = u1 * u;
      const v2 = u1 * 5;
      const v3 = u2 * 10;
      const v4 = u3 * 10;
      const v5 = u * 5;
      const v9 = u0 * 5;
      const v10 = u1 * 20;
      const v11 = u2 * 30;
      const v15 = u0 * 10;
      const f =
        p0 * (u0 * -1 + v2 - v3 + v4 - v5 + 1 * 1) +
        p1 * (v9 - v10 + v11 + u3 * -20 + v5) +
        p2 * (-v15 + u1 * 30 - v11 + v4) +
        p3 * (v15 - v10 + v3) +
        p4 * (-v9 + v2) +
        p5 * u0 * 1 -
        x;
      if (f === 0) break;
      if (f < 0) lo = u;
      else hi = u;
      const t1 = u * u;
      const t2 = t1 * t1;
      const t4 = t1 * u;
      const t5 = t4 * 20;
      const t6 = t1 * 30;
      const t7 = u * 20;
      const t10 = t2 * 25;
      const t11 = t4 * 80;
      const t12 = t1 * 90;
      const t16 = t2 * 50;
      const dxdu =
        p0 * (t2 * -5 + t5 - t6 + t7 - 5) +
        p1 * (t10 - t11 + t12 + u * -40 + 5) +
        p2 * (-t16 + t4 * 120 - t12 + t7) +
        p3 * (t16 - t11 + t6) +
        p4 * (-t10 + t5) +
        p5 * t2 * 5;
      let next = u - f / dxdu;
      if (!(next >= lo && next <= hi)) next = 0.5 * (lo + hi);
      const du = Math.abs(next - u);
      u = next;
      if (du <= DONE_STEP || hi - lo <= EPS) break;
    }
    this.u[0] = u;
  }

  /** The root of x(u) = x in section s by bisection (only when building the table). */
  private bisectU(s: number, x: number): number {
    const o = 6 * s;
    let lo = 0;
    let hi = 1;
    for (let i = 0; i < 200 && hi - lo > EPS; i++) {
      const mid = 0.5 * (lo + hi);
      if (bezierValue(mid, this.px, o) < x) lo = mid;
      else hi = mid;
    }
    return 0.5 * (lo + hi);
  }
}
