// Wrap objects on a body (or the ground) and a path's PathWrapSet, as OpenSim 4.6 reads them.
import type { PathWrap, Quadrant, WrapObject } from '../schema.ts';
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
    rotation: optChild(w, 'xyz_body_rotation')
      ? vec3(w, 'xyz_body_rotation')
      : ([0, 0, 0] as [number, number, number]),
    quadrant: quadrant(w),
    active: optChild(w, 'active') ? bool(w, 'active') : true,
  };
  switch (w.tag) {
    case 'WrapCylinder':
      return { type: 'WrapCylinder', ...common, radius: number(w, 'radius'), length: number(w, 'length') };
    case 'WrapSphere':
      return { type: 'WrapSphere', ...common, radius: number(w, 'radius') };
    case 'WrapEllipsoid': {
      const d = numbers(w, 'dimensions');
      if (d.length !== 3) throw new OsimError(`${w.where}/dimensions: expected 3 numbers, found ${d.length}`);
      return { type: 'WrapEllipsoid', ...common, dimensions: [d[0]!, d[1]!, d[2]!] };
    }
    case 'WrapTorus':
      return {
        type: 'WrapTorus',
        ...common,
        innerRadius: number(w, 'inner_radius'),
        outerRadius: number(w, 'outer_radius'),
      };
    default:
      throw new OsimError(`${w.where}: ${w.tag} '${w.attrs.name ?? ''}' is not supported`);
  }
}

/** WrapObject::setupQuadrant: "x", "+x", "X" mean the +x half; "-x" the -x half; "all" (default) everything. */
function quadrant(w: XmlNode): Quadrant {
  const q = optChild(w, 'quadrant') ? text(w, 'quadrant').toLowerCase() : 'all';
  if (q === 'all') return 'all';
  const m = /^([+-]?)([xyz])$/.exec(q);
  if (!m) throw new OsimError(`${w.where}/quadrant: "${q}" is not all, x, -x, y, -y, z or -z`);
  return `${m[1] === '-' ? '-' : '+'}${m[2]}` as Quadrant;
}

/** A GeometryPath's PathWrapSet (empty when it has none). */
export function readPathWraps(geometryPath: XmlNode): PathWrap[] {
  const set = optChild(geometryPath, 'PathWrapSet');
  const objects = set ? optChild(set, 'objects') : undefined;
  return (objects?.children ?? []).map((p) => {
    if (p.tag !== 'PathWrap') throw new OsimError(`${p.where}: <${p.tag}> is not a PathWrap`);
    const method = optChild(p, 'method') ? text(p, 'method').toLowerCase() : 'hybrid';
    if (method !== 'hybrid' && method !== 'midpoint' && method !== 'axial')
      throw new OsimError(`${p.where}/method: "${method}" is not hybrid, midpoint or axial`);
    const range = optChild(p, 'range') ? pair(p, 'range') : ([-1, -1] as [number, number]);
    return { wrapObject: text(p, 'wrap_object'), method, range };
  });
}
