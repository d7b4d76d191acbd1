// OpenSim Function elements gait2392 uses: Constant, LinearFunction, SimmSpline.
import type { OsimFunction } from '../schema.ts';
import { number, numbers, OsimError, type XmlNode } from './xml.ts';

const FUNCTION_TAGS = ['Constant', 'LinearFunction', 'SimmSpline'];

/** Reads the one Function element among `owner`'s children (a TransformAxis, an x_location, ...). */
export function readFunctionIn(owner: XmlNode): OsimFunction {
  const fn = owner.children.find((c) => FUNCTION_TAGS.includes(c.tag));
  if (!fn) {
    const tags = owner.children.map((c) => `<${c.tag}>`).join(', ') || 'nothing';
    throw new OsimError(`${owner.where}: expected a Constant, LinearFunction or SimmSpline, found ${tags}`);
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
    default:
      throw new OsimError(`${fn.where}: unsupported function <${fn.tag}>`);
  }
}
