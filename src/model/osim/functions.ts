// OpenSim Function elements of one argument: Constant, LinearFunction, SimmSpline (gait2392's),
// PiecewiseLinearFunction, PolynomialFunction and MultiplierFunction.
import type { OsimFunction } from '../schema.ts';
import { child, number, numbers, OsimError, type XmlNode } from './xml.ts';

export const FUNCTION_TAGS = [
  'Constant',
  'LinearFunction',
  'SimmSpline',
  'PiecewiseLinearFunction',
  'PolynomialFunction',
  'MultiplierFunction',
];

/** Reads the one Function element among `owner`'s children (a TransformAxis, an x_location, ...). */
export function readFunctionIn(owner: XmlNode): OsimFunction {
  const fn = owner.children.find((c) => FUNCTION_TAGS.includes(c.tag));
  if (!fn) {
    const other = owner.children.find((c) => /Function$|Spline$/.test(c.tag));
    if (other) throw new OsimError(`${other.where}: function <${other.tag}> is not supported`);
    const tags = owner.children.map((c) => `<${c.tag}>`).join(', ') || 'nothing';
    throw new OsimError(`${owner.where}: expected a function (${FUNCTION_TAGS.join(', ')}), found ${tags}`);
  }
  return readFunction(fn);
}

export function readFunction(fn: XmlNode): OsimFunction {
  switch (fn.tag) {
    case 'Constant':
      return { type: 'constant', value: number(fn, 'value') };
    case 'LinearFunction': {
      const c = numbers(fn, 'coefficients');
      if (c.length !== 2)
        throw new OsimError(`${fn.where}/coefficients: expected 2 numbers, found ${c.length}`);
      return { type: 'linear', coefficients: [c[0]!, c[1]!] };
    }
    case 'SimmSpline':
      // Lengths are checked by parseModel, which names the owner.
      return { type: 'simmSpline', x: numbers(fn, 'x'), y: numbers(fn, 'y') };
    case 'PiecewiseLinearFunction':
      return { type: 'piecewiseLinear', x: numbers(fn, 'x'), y: numbers(fn, 'y') };
    case 'PolynomialFunction': {
      const c = numbers(fn, 'coefficients');
      if (c.length === 0) throw new OsimError(`${fn.where}/coefficients: no coefficient`);
      return { type: 'polynomial', coefficients: c };
    }
    case 'MultiplierFunction':
      return {
        type: 'multiplier',
        scale: number(fn, 'scale'),
        function: readFunctionIn(child(fn, 'function')),
      };
    default:
      throw new OsimError(`${fn.where}: function <${fn.tag}> is not supported`);
  }
}
