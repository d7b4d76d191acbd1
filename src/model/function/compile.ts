// Turns a schema function (public/muscles.json) into an evaluable ScalarFunction.
import type { OsimFunction } from '../schema.ts';
import { Constant } from './constant.ts';
import { LinearFunction } from './linear.ts';
import { MultiplierFunction } from './multiplier.ts';
import { PiecewiseLinearFunction } from './piecewiseLinear.ts';
import { PolynomialFunction } from './polynomial.ts';
import type { ScalarFunction } from './scalarFunction.ts';
import { SimmSpline } from './simmSpline.ts';

export function compileFunction(f: OsimFunction): ScalarFunction {
  switch (f.type) {
    case 'constant':
      return new Constant(f.value);
    case 'linear':
      return new LinearFunction(f.coefficients[0], f.coefficients[1]);
    case 'simmSpline':
      return new SimmSpline(f.x, f.y);
    case 'piecewiseLinear':
      return new PiecewiseLinearFunction(f.x, f.y);
    case 'polynomial':
      return new PolynomialFunction(f.coefficients);
    case 'multiplier':
      return new MultiplierFunction(f.scale, compileFunction(f.function));
  }
}
