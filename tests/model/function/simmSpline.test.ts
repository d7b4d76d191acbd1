import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { compileFunction } from '../../../src/model/function/compile.ts';
import { SimmSpline } from '../../../src/model/function/simmSpline.ts';

// Reference numbers measured with OpenSim 4.6's Python bindings (/work/.venv-osim): splines built with
// osim.SimmSpline().addPoint(x, y), then calcValue(Vector(1, x)) and calcDerivative([0], Vector(1, x)).
// Columns: x, value, first derivative.
type Row = readonly [number, number, number];

// gait2392 knee_r translation1 (tibia x offset along the femur's x axis) as a function of knee_angle_r.
const KNEE_TX_X = [
  -2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178,
  1.52146, 2.0944,
];
const KNEE_TX_Y = [
  -0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574, -0.005435,
  -0.00525,
];
const KNEE_TX_OPENSIM: Row[] = [
  [-2.5, -0.010689669209195545, 0.0184656538688253],
  [-2.0944, -0.0032, 0.0184656538688253],
  [-1.5, 0.003675446602261016, 0.005185129245989547],
  [-0.5, 0.0005493311132300392, -0.008993052528098892],
  [0.0, -0.004499856517536013, -0.005646884209557036],
  [0.197344, -0.005227000000000001, -0.0021054000143871047],
  [1.0, -0.005665277796453385, 0.0002459399440392846],
  [2.0944, -0.00525, -1.3526141561142778e-5],
  [2.5, -0.0052554862030172, -1.3526141561142778e-5],
];
const TWO_OPENSIM: Row[] = [
  [-3.0, 0.0010008638547313676, 0.0004407422098814403],
  [-1.0, 0.0018823482744942481, 0.0004407422098814403],
  [0.1745, 0.0024, 0.0004407422098814403],
  [1.0, 0.0027638326942571287, 0.0004407422098814403],
];
const THREE_OPENSIM: Row[] = [
  [-1.0, 5.416666666666666, -4.416666666666666],
  [0.0, 1.0, -4.416666666666666],
  [0.5, -0.8541666666666665, -2.9999999999999996],
  [1.0, -2.0, -1.583333333333333],
  [2.0, -2.1666666666666665, 1.25],
  [3.0, 0.5, 4.083333333333333],
  [4.0, 4.583333333333333, 4.083333333333333],
];
const FOUR_OPENSIM: Row[] = [
  [-0.5, -2.5, 5.0],
  [0.25, 0.8333333333333333, 1.833333333333333],
  [1.0, 0.33333333333333337, -1.6666666666666667],
  [1.75, 0.5833333333333333, 3.833333333333333],
  [2.0, 2.0, 7.666666666666667],
  [2.5, 5.833333333333334, 7.666666666666667],
];

function expectRows(spline: SimmSpline, rows: Row[]): void {
  for (const [x, v, dv] of rows) {
    expect(spline.value(x), `value at ${x}`).toBeCloseTo(v, 12);
    expect(spline.derivative(x), `derivative at ${x}`).toBeCloseTo(dv, 11);
  }
}

describe('SimmSpline matches OpenSim 4.6', () => {
  it('on the knee translation spline (12 knots), inside and outside the knots', () => {
    expectRows(new SimmSpline(KNEE_TX_X, KNEE_TX_Y), KNEE_TX_OPENSIM);
  });
  it('with 2 knots: the straight line, extended', () => {
    expectRows(new SimmSpline([-2.0944, 0.1745], [0.0014, 0.0024]), TWO_OPENSIM);
  });
  it('with 3 knots: natural ends', () => {
    expectRows(new SimmSpline([0, 1, 3], [1, -2, 0.5]), THREE_OPENSIM);
  });
  it('with 4 knots: cubic-fit ends', () => {
    expectRows(new SimmSpline([0, 0.5, 1.5, 2], [0, 1, 0, 2]), FOUR_OPENSIM);
  });
});

describe('SimmSpline properties', () => {
  it('interpolates every knot', () => {
    const s = new SimmSpline(KNEE_TX_X, KNEE_TX_Y);
    KNEE_TX_X.forEach((x, i) => {
      expect(s.value(x)).toBeCloseTo(KNEE_TX_Y[i]!, 15);
    });
  });

  it('reproduces a cubic exactly (the end conditions fit the cubic through four knots)', () => {
    const f = (x: number) => 0.5 * x ** 3 - x ** 2 + 2 * x - 1;
    const df = (x: number) => 1.5 * x ** 2 - 2 * x + 2;
    const xs = [-1, -0.3, 0.4, 1.1, 2, 2.6];
    const s = new SimmSpline(xs, xs.map(f));
    for (const x of [-0.9, 0, 0.75, 1.5, 2.4]) {
      expect(s.value(x)).toBeCloseTo(f(x), 12);
      expect(s.derivative(x)).toBeCloseTo(df(x), 11);
    }
  });

  it('has a derivative that matches a central difference of its value', () => {
    const s = new SimmSpline(KNEE_TX_X, KNEE_TX_Y);
    fc.assert(
      fc.property(fc.double({ min: -3, max: 3, noNaN: true }), (x) => {
        const h = 1e-6;
        const fd = (s.value(x + h) - s.value(x - h)) / (2 * h);
        expect(Math.abs(s.derivative(x) - fd)).toBeLessThan(1e-7);
      }),
      { seed: 2392, numRuns: 300 },
    );
  });

  it('rejects malformed knots', () => {
    expect(() => new SimmSpline([0], [1])).toThrow(/at least 2/);
    expect(() => new SimmSpline([0, 1], [1])).toThrow(/y values/);
    expect(() => new SimmSpline([0, 0], [1, 2])).toThrow(/increase/);
  });

  it('returns NaN for NaN', () => {
    expect(new SimmSpline([0, 1, 2], [0, 1, 0]).value(Number.NaN)).toBeNaN();
  });
});

describe('compileFunction', () => {
  it('evaluates Constant and LinearFunction', () => {
    const c = compileFunction({ type: 'constant', value: 0.25 });
    expect([c.value(3), c.derivative(3)]).toEqual([0.25, 0]);
    const l = compileFunction({ type: 'linear', coefficients: [2, -1] });
    expect([l.value(3), l.derivative(3)]).toEqual([5, 2]);
  });
  it('evaluates a SimmSpline', () => {
    const s = compileFunction({ type: 'simmSpline', x: KNEE_TX_X, y: KNEE_TX_Y });
    expect(s.value(0)).toBeCloseTo(-0.004499856517536013, 12);
  });
});
