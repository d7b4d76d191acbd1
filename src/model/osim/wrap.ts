// Wrap objects on a body (or the ground) and a path's PathWrapSet, as OpenSim 4.6 reads them, into the wrapping's
// types (src/model/path/wrap/types.ts, whose parsers take OpenSim's spellings of quadrants and methods).
import { type PathWrap, parseQuadrant, parseWrapMethod, type WrapObject } from '../path/wrap/types.ts';
import { bool, nameOf, number, numbers, OsimError, optChild, pair, text, vec3, type XmlNode } from './xml.ts';

/** The WrapObjectSet of a frame element (a Body or the Ground), as objects fixed on `body`. */
export function readWrapObjects(frame: XmlNode, body: string): WrapObject[] {
  const set = optChild(frame, 'WrapObjectSet');
  if (!set) return [];
  return (optChild(set, 'objects')?.children ?? []).map((w) => readWrapObject(w, body));
}

function readWrapObject(w: XmlNode, body: string): WrapObject {
  const common = {
    name: nameOf(w),
    body,
    translation: optChild(w, 'translation')
      ? vec3(w, 'translation')
      : ([0, 0, 0] as [number, number, number]),
    xyzBodyRotation: optChild(w, 'xyz_body_rotation')
      ? vec3(w, 'xyz_body_rotation')
      : ([0, 0, 0] as [number, number, number]),
    quadrant: spelled(w, 'quadrant', parseQuadrant, 'all'),
    active: optChild(w, 'active') ? bool(w, 'active') : true,
  };
  switch (w.tag) {
    case 'WrapCylinder':
      return { kind: 'cylinder', ...common, radius: number(w, 'radius'), length: number(w, 'length') };
    case 'WrapSphere':
      return { kind: 'sphere', ...common, radius: number(w, 'radius') };
    case 'WrapEllipsoid': {
      const d = numbers(w, 'dimensions');
      if (d.length !== 3) throw new OsimError(`${w.where}/dimensions: expected 3 numbers, found ${d.length}`);
      return { kind: 'ellipsoid', ...common, dimensions: [d[0]!, d[1]!, d[2]!] };
    }
    case 'WrapTorus':
      return {
        kind: 'torus',
        ...common,
        innerRadius: number(w, 'inner_radius'),
        outerRadius: number(w, 'outer_radius'),
      };
    default:
      throw new OsimError(`${w.where}: ${w.tag} '${w.attrs.name ?? ''}' is not supported`);
  }
}

/** A property parsed by the wrapping's parser (OpenSim's spellings), its default when absent; errors name the element. */
function spelled<T>(node: XmlNode, tag: string, parse: (text: string) => T, fallback: T): T {
  if (!optChild(node, tag)) return fallback;
  try {
    return parse(text(node, tag));
  } catch (e) {
    throw new OsimError(`${node.where}/${tag}: ${(e as Error).message}`);
  }
}

/** A GeometryPath's PathWrapSet (empty when it has none). */
export function readPathWraps(geometryPath: XmlNode): PathWrap[] {
  const set = optChild(geometryPath, 'PathWrapSet');
  const objects = set ? optChild(set, 'objects') : undefined;
  return (objects?.children ?? []).map((p) => {
    if (p.tag !== 'PathWrap') throw new OsimError(`${p.where}: <${p.tag}> is not a PathWrap`);
    const method = spelled(p, 'method', parseWrapMethod, 'hybrid');
    const range = optChild(p, 'range') ? pair(p, 'range') : ([-1, -1] as [number, number]);
    return { wrapObject: text(p, 'wrap_object'), method, range };
  });
}
