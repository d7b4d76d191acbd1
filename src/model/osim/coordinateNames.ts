// Coordinate names that repeat across joints. OpenSim 4.6 names a coordinate by its path
// (/jointset/<joint>/<coordinate>), so two joints may each have an "rx" (opensim-core's
// StationDefinedFrames_Advanced.osim: two FreeJoints of rx, rz, tx, ty, tz); the project names coordinates by
// name alone (links, the CLI's columns, the sliders). Such a coordinate is named by the tail of its path,
// "<joint>/<coordinate>", every other keeps its name. A reference to it elsewhere in the file (couplers,
// actuators, limit forces, path points: elements whose tag names a coordinate) by a path names its joint's; by
// the bare name, the first joint's in the JointSet, as OpenSim 4.6 finds a name in the model's CoordinateSet
// (Set::get: the first of that name; a CoordinateActuator's or a coupler's coordinate is such a name).
import { lastSegment, nameOf, OsimError, optChild, path, type XmlNode } from './xml.ts';

/**
 * Marks a reference rewritten to a qualified name, so that coordinateName takes it whole (lastSegment would cut
 * "<joint>/<coordinate>" to its coordinate). XML 1.0 text cannot hold U+0000, so no file's reference starts so.
 */
const QUALIFIED = '\u0000';

/** The coordinate a reference names: its path's last segment, or a repeated name's qualified one. */
export function coordinateName(reference: string): string {
  return reference.startsWith(QUALIFIED) ? reference.slice(QUALIFIED.length) : lastSegment(reference);
}

/** The model element with every repeated coordinate name qualified (the element itself where none repeats). */
export function qualifyCoordinates(model: XmlNode): XmlNode {
  const jointSet = optChild(model, 'JointSet');
  const joints = jointSet ? (optChild(jointSet, 'objects')?.children ?? []) : [];
  const owners = new Map<string, string[]>();
  for (const j of joints)
    for (const c of optChild(j, 'coordinates')?.children ?? [])
      owners.set(nameOf(c), [...(owners.get(nameOf(c)) ?? []), nameOf(j)]);
  const repeated = new Set([...owners].filter(([, js]) => js.length > 1).map(([n]) => n));
  if (repeated.size === 0) return model;
  const objects = path(model, 'JointSet', 'objects');
  const rewritten = (node: XmlNode): XmlNode => {
    if (node === objects) return { ...node, children: node.children.map(qualifiedJoint) };
    if (node.children.length === 0 && /coordinate/i.test(node.tag) && node.text !== '')
      return {
        ...node,
        text: node.text
          .split(/\s+/)
          .map((r) => reference(r, node))
          .join(' '),
      };
    return node.children.length === 0 ? node : { ...node, children: node.children.map(rewritten) };
  };
  // Within a joint its coordinates are named bare (its Coordinates and its TransformAxes' <coordinates>).
  const qualifiedJoint = (j: XmlNode): XmlNode => {
    const joint = nameOf(j);
    const own = new Set(
      (optChild(j, 'coordinates')?.children ?? []).map(nameOf).filter((n) => repeated.has(n)),
    );
    if (own.size === 0) return j;
    const inJoint = (node: XmlNode, inAxis: boolean): XmlNode => {
      if (node.tag === 'Coordinate' && own.has(nameOf(node)))
        return { ...node, attrs: { ...node.attrs, name: `${joint}/${nameOf(node)}` } };
      if (inAxis && node.tag === 'coordinates' && node.children.length === 0) {
        const names = node.text.split(/\s+/).map((n) => (own.has(n) ? `${joint}/${n}` : n));
        return { ...node, text: names.join(' ') };
      }
      const axis = inAxis || node.tag === 'TransformAxis';
      return node.children.length === 0
        ? node
        : { ...node, children: node.children.map((c) => inJoint(c, axis)) };
    };
    return inJoint(j, false);
  };
  const reference = (r: string, node: XmlNode): string => {
    const segments = r.split('/').filter((s) => s !== '');
    const name = segments[segments.length - 1] ?? '';
    if (!repeated.has(name)) return r;
    const joint = segments.length > 1 ? segments[segments.length - 2]! : owners.get(name)![0]!;
    if (!owners.get(name)!.includes(joint))
      throw new OsimError(`${node.where}: "${r}" names no coordinate (joint ${joint} has no ${name})`);
    return `${QUALIFIED}${joint}/${name}`;
  };
  return rewritten(model);
}
