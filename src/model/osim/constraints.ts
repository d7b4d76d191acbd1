// The ConstraintSet: CoordinateCouplerConstraints (a dependent coordinate as a function of one independent one).
// Any other enforced constraint changes the motion and is refused; one with isEnforced false is read past.
import type { Coupler } from '../schema.ts';
import { readFunctionIn } from './functions.ts';
import { bool, child, lastSegment, nameOf, number, OsimError, optChild, type XmlNode } from './xml.ts';

export function readConstraints(set: XmlNode | undefined): Coupler[] {
  const out: Coupler[] = [];
  for (const c of optChild(set ?? emptyNode, 'objects')?.children ?? []) {
    // OpenSim 4's isEnforced (OpenSim 3's isDisabled is its negation).
    const enforced = optChild(c, 'isEnforced')
      ? bool(c, 'isEnforced')
      : !(optChild(c, 'isDisabled') && bool(c, 'isDisabled'));
    if (!enforced) continue;
    if (c.tag !== 'CoordinateCouplerConstraint')
      throw new OsimError(`${c.where}: ${c.tag} '${c.attrs.name ?? ''}' is not supported`);
    out.push(readCoupler(c));
  }
  return out;
}

const emptyNode: XmlNode = { tag: '', attrs: {}, children: [], text: '', where: '' };

function readCoupler(c: XmlNode): Coupler {
  const independent = child(c, 'independent_coordinate_names')
    .text.split(/\s+/)
    .filter((s) => s !== '');
  if (independent.length !== 1) {
    throw new OsimError(
      `${c.where}: a CoordinateCouplerConstraint of ${independent.length} independent coordinates is not supported (one is)`,
    );
  }
  return {
    name: nameOf(c),
    independent: lastSegment(independent[0]!),
    dependent: lastSegment(child(c, 'dependent_coordinate_name').text),
    function: readFunctionIn(child(c, 'coupled_coordinates_function')),
    scaleFactor: optChild(c, 'scale_factor') ? number(c, 'scale_factor') : 1,
  };
}
