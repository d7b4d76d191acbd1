// Older .osim files (OpenSim 2.x and 3.x, and the 4.0 development versions, Version 20000 to 30516) brought to
// the shape OpenSim 4.6 writes, on the element tree, before the readers see them. It follows opensim-core's
// updateFromXMLNode chain for the elements the readers use:
// - Model.cpp: joints move out of their bodies into a JointSet, the ground body becomes <Ground>, FrameSet's frames
//   become components;
// - Joint.cpp: location/orientation (in parent and child) become PhysicalOffsetFrames, CoordinateSet becomes
//   <coordinates>, <reverse>;
// - Body.cpp (inertia), PhysicalFrame.cpp (VisibleObject -> attached_geometry Mesh), Coordinate.cpp (motion_type);
// - AbstractPathPoint.cpp, ConditionalPathPoint.cpp, MovingPathPoint.cpp (bodies and coordinates as sockets),
//   Muscle.cpp (GeometryPath, pennation_angle, control bounds), Force.cpp and Constraint.cpp (isDisabled);
//   PointToPointSpring.cpp, TwoFrameLinker.h and PrescribedForce.cpp (a spring's bodies, a BushingForce's frames,
//   a PrescribedForce's body);
// - Component.cpp (connectors -> sockets, names), RegisterTypes_osimSimulation.cpp and _osimCommon.cpp (renamed
//   types), Object.cpp (a file's <defaults> fill what its objects leave out).
import { lastSegment, OsimError, optChild, readXml, vec3, type XmlNode } from './xml.ts';

/**
 * The oldest file OpenSim 4.6 reads (Model.cpp: "unsupported file format" before it): 1.9.1, whose
 * SimbodyEngine layout (a BodySet of bodies with their joints) is 2.x's.
 */
export const OLDEST_VERSION = 10901;

/** OpenSim 4.6's XMLDocument::LatestVersion. */
export const LATEST_VERSION = 40600;

/** Old type names OpenSim still reads, as Object::renameType registers them (RegisterTypes_osim*.cpp). */
const RENAMED_TYPES: Readonly<Record<string, string>> = {
  ActuatorSet: 'ForceSet',
  GeneralizedForce: 'CoordinateActuator',
  MuscleWrap: 'PathWrap',
  MuscleWrapSet: 'PathWrapSet',
  MusclePoint: 'PathPoint',
  MuscleViaPoint: 'ConditionalPathPoint',
  MovingMusclePoint: 'MovingPathPoint',
  MusclePointSet: 'PathPointSet',
  NaturalCubicSpline: 'SimmSpline',
  natCubicSpline: 'SimmSpline',
};

const PATH_POINTS = new Set(['PathPoint', 'ConditionalPathPoint', 'MovingPathPoint']);

/** Reads an .osim file and brings it to OpenSim 4.6's shape (upgradeOsim). */
export function readOsimXml(xml: string): XmlNode {
  return upgradeOsim(readXml(xml));
}

/** The file's Version attribute (OpenSim writes 40600 for 4.6); a file without one counts as the latest. */
export function documentVersion(doc: XmlNode): number {
  const v = doc.attrs.Version;
  if (v === undefined) return LATEST_VERSION;
  const n = Number(v);
  if (!Number.isInteger(n) || n <= 0)
    throw new OsimError(`${doc.where}: Version "${v}" is not a version number`);
  return n;
}

/**
 * Rewrites an <OpenSimDocument> tree in place into the shape OpenSim 4.6 writes and returns it. A 4.x file
 * only gets its <defaults> applied. OpenSim 1.x files (before 20000) are refused.
 */
export function upgradeOsim(doc: XmlNode): XmlNode {
  if (doc.tag !== 'OpenSimDocument') return doc;
  const version = documentVersion(doc);
  if (version < OLDEST_VERSION) {
    throw new OsimError(
      `${doc.where}: an OpenSim file of Version ${version} is not supported (OpenSim 4.6 reads ${OLDEST_VERSION} and later); open and save it in OpenSim 3.3 first`,
    );
  }
  const model = optChild(doc, 'Model');
  if (!model) return doc;
  if (version < LATEST_VERSION) walk(model, renameType);
  applyDefaults(model);
  if (version >= 30517) return doc;
  if (version < 30501) moveJointsOutOfBodies(model);
  if (version < 30500) {
    if (!model.attrs.name) model.attrs.name = 'model';
    walk(model, componentNames);
  }
  if (version < 30512) moveFrameSet(model);
  walk(model, (n) => {
    if (version < 30517) socketsOf(n, version);
    if (/Joint$/.test(n.tag) && n.tag !== 'Joint' && optChild(n, 'socket_parent_frame'))
      upgradeJoint(n, version);
    else if (n.tag === 'Coordinate' && version < 30514) removeChild(n, 'motion_type');
    else if (n.tag === 'Body') upgradeBody(n, version);
    else if (PATH_POINTS.has(n.tag)) upgradePathPoint(n, version);
    else if (n.tag === 'TransformAxis') unwrapFunction(n);
  });
  for (const f of optChild(optChild(model, 'ForceSet') ?? EMPTY, 'objects')?.children ?? [])
    upgradeForce(f, version);
  for (const c of optChild(optChild(model, 'ConstraintSet') ?? EMPTY, 'objects')?.children ?? []) {
    if (version < 30509) renameNegated(c, 'isDisabled', 'isEnforced');
    if ((c.tag === 'PointConstraint' || c.tag === 'ConstantDistanceConstraint') && version < 30500) {
      // PointConstraint's and ConstantDistanceConstraint's updateFromXMLNode: body_1 and body_2 become sockets
      // (updateConnecteePath30517).
      for (const n of ['1', '2']) {
        const b = removeChild(c, `body_${n}`);
        if (b) c.children.push(element(`socket_body_${n}`, b.where, bodyPath(b.text)));
      }
    }
    if (c.tag === 'WeldConstraint' && version < 30505) linkerFrames(c);
    if (c.tag === 'PointOnLineConstraint') {
      // PointOnLineConstraint: the older line_body and follower_body properties are 4.6's sockets.
      for (const n of ['line_body', 'follower_body']) {
        if (optChild(c, `socket_${n}`)) continue;
        const b = removeChild(c, n);
        if (b) c.children.push(element(`socket_${n}`, b.where, bodyPath(b.text)));
      }
    }
  }
  return doc;
}

const EMPTY: XmlNode = { tag: '', attrs: {}, children: [], text: '', where: '' };

function walk(node: XmlNode, visit: (n: XmlNode) => void): void {
  visit(node);
  for (const c of node.children) walk(c, visit);
}

function element(tag: string, where: string, text = '', children: XmlNode[] = [], attrs = {}): XmlNode {
  return { tag, attrs, children, text, where };
}

function removeChild(node: XmlNode, tag: string): XmlNode | undefined {
  const i = node.children.findIndex((c) => c.tag === tag);
  if (i < 0) return undefined;
  return node.children.splice(i, 1)[0];
}

function renameChild(node: XmlNode, from: string, to: string): void {
  const c = optChild(node, from);
  if (c) c.tag = to;
}

function clone(node: XmlNode): XmlNode {
  return { ...node, attrs: { ...node.attrs }, children: node.children.map(clone) };
}

/** C++'s `ostream << double` at its default precision (6 significant digits), as OpenSim writes converted values. */
// JavaScript's toPrecision breaks exact decimal ties upwards where printf rounds them to even; a double is almost
// never an exact tie at the seventh digit.
export function streamed(x: number): string {
  return String(Number(x.toPrecision(6)));
}

function renameType(n: XmlNode): void {
  const renamed = RENAMED_TYPES[n.tag];
  if (renamed !== undefined) n.tag = renamed;
}

/**
 * Component::updateFromXMLNode and finalizeFromProperties: names lose their whitespace, an object of a set without
 * a name is named by its lower-case type, and a repeated name in a set becomes name_0, name_1, ...
 */
function componentNames(n: XmlNode): void {
  const name = n.attrs.name;
  if (name !== undefined && /\s/.test(name)) n.attrs.name = name.replace(/\s+/g, '');
  if (n.tag !== 'objects') return;
  const seen = new Set<string>();
  for (const o of n.children) {
    const base = (o.attrs.name ?? '').replace(/\s+/g, '') || o.tag.toLowerCase();
    let unique = base;
    for (let count = 0; seen.has(unique); count++) unique = `${base}_${count}`;
    o.attrs.name = unique;
    seen.add(unique);
  }
}

/**
 * The Model's <defaults>: each element there is the default object of its type, so an object of that type takes
 * every property it leaves out from it (Object::updateDefaultObjectsFromXMLNode).
 */
function applyDefaults(model: XmlNode): void {
  const defaults = removeChild(model, 'defaults');
  if (!defaults || defaults.children.length === 0) return;
  const byType = new Map(defaults.children.map((d) => [d.tag, d]));
  walk(model, (n) => {
    const d = byType.get(n.tag);
    if (!d) return;
    for (const p of d.children) if (!optChild(n, p.tag)) n.children.push(clone(p));
  });
}

/** Model.cpp, Version < 30501: the ground body becomes <Ground>, each body's joint goes to the JointSet. */
function moveJointsOutOfBodies(model: XmlNode): void {
  const bodySet = optChild(model, 'BodySet');
  const bodies = optChild(bodySet ?? EMPTY, 'objects');
  if (!bodySet || !bodies) return;
  const groundAt = bodies.children.findIndex((b) => b.tag === 'Body' && b.attrs.name === 'ground');
  if (groundAt >= 0) {
    const ground = bodies.children.splice(groundAt, 1)[0]!;
    const kept = ground.children.filter((c) =>
      ['WrapObjectSet', 'VisibleObject', 'geometry'].includes(c.tag),
    );
    const g = element('Ground', ground.where, '', kept, { name: 'ground' });
    model.children.splice(model.children.indexOf(bodySet), 0, g);
  }
  const joints: XmlNode[] = [];
  for (const b of bodies.children) {
    const holder = removeChild(b, 'Joint');
    const joint = holder?.children[0];
    if (!joint) continue;
    const parentBody = removeChild(joint, 'parent_body');
    if (!parentBody || parentBody.text === '') throw new OsimError(`${joint.where}: missing <parent_body>`);
    joint.children.push(
      element('socket_parent_frame', joint.where, `../${parentBody.text}`),
      element('socket_child_frame', joint.where, `../${b.attrs.name ?? ''}`),
    );
    joints.push(joint);
  }
  const jointSet = element('JointSet', bodySet.where, '', [element('objects', bodySet.where, '', joints)]);
  model.children.splice(model.children.indexOf(bodySet) + 1, 0, jointSet);
}

/** Model.cpp, Version < 30512: the FrameSet's frames become the model's components. */
function moveFrameSet(model: XmlNode): void {
  const frameSet = removeChild(model, 'FrameSet');
  const frames = optChild(frameSet ?? EMPTY, 'objects')?.children ?? [];
  if (frames.length === 0) return;
  let components = optChild(model, 'components');
  if (!components) {
    components = element('components', model.where);
    model.children.push(components);
  }
  components.children.push(...frames);
}

/**
 * Component.cpp and Joint.cpp: <connectors> (Version < 30508), connector_X_connectee_name (< 30510) and
 * socket_X_connectee_name (< 30517) all become socket_X; a joint's parent_body / child_body sockets are its
 * parent_frame / child_frame.
 */
function socketsOf(n: XmlNode, version: number): void {
  const connectors = optChild(n, 'connectors');
  if (connectors) {
    n.children.splice(n.children.indexOf(connectors), 1);
    for (const c of connectors.children) {
      const value = optChild(c, 'connectee_name')?.text ?? '';
      n.children.push(element(`socket_${c.attrs.name ?? ''}`, c.where, value));
    }
  }
  for (const c of n.children) {
    const m = /^(?:connector|socket)_(.+)_connectee_name$/.exec(c.tag);
    if (m) c.tag = `socket_${m[1]}`;
  }
  if (version < 30505) {
    renameChild(n, 'socket_parent_body', 'socket_parent_frame');
    renameChild(n, 'socket_child_body', 'socket_child_frame');
  }
}

/** Joint.cpp: offset frames (Version < 30505), coordinates (< 30507), reverse (< 30514); its axes' functions. */
function upgradeJoint(j: XmlNode, version: number): void {
  if (version < 30505) {
    if (version < 30500) {
      renameChild(j, 'location', 'location_in_child');
      renameChild(j, 'orientation', 'orientation_in_child');
    }
    const frames = [
      offsetFrame(j, 'socket_parent_frame', 'location_in_parent', 'orientation_in_parent'),
      offsetFrame(j, 'socket_child_frame', 'location_in_child', 'orientation_in_child'),
    ];
    const own = optChild(j, 'frames');
    if (own) own.children.push(...frames);
    else j.children.unshift(element('frames', j.where, '', frames));
  }
  if (version < 30507) {
    const set = removeChild(j, 'CoordinateSet');
    const coordinates = optChild(set ?? EMPTY, 'objects')?.children ?? [];
    if (coordinates.length > 0) j.children.push(element('coordinates', set!.where, '', coordinates));
  }
  if (version < 30514) {
    const reverse = removeChild(j, 'reverse');
    if (reverse && reverse.text.toLowerCase() === 'true') reverseJoint(j, reverse);
  }
}

/**
 * A reversible mobilizer as a CustomJoint's six axes (kinematics/joint.ts MOBILIZER_AXES), its one moving axis
 * turned over: PinJoint's z (a rotation), SliderJoint's x (a translation).
 */
const REVERSED: Readonly<Record<string, { moving: string; axes: readonly string[] }>> = {
  PinJoint: { moving: 'rotation1', axes: ['0 0 -1', '1 0 0', '0 1 0', '1 0 0', '0 1 0', '0 0 1'] },
  SliderJoint: { moving: 'translation1', axes: ['1 0 0', '0 1 0', '0 0 1', '-1 0 0', '0 1 0', '0 0 1'] },
};
const AXIS_ORDER = ['rotation1', 'rotation2', 'rotation3', 'translation1', 'translation2', 'translation3'];

/**
 * Joint.cpp (Version < 30514) swaps a reversed joint's parent and child frames: the frame on the child moves, by
 * the joint's transform X_FM(q), to the one on the parent. For one axis that is the joint the other way round with
 * its axis turned over (X_FM(q)^-1 = X_FM(-q)), which the readers take: the frames as the file gives them and a
 * CustomJoint of that axis reversed, the same coordinate, the same poses. A weld reversed is the same weld.
 */
function reverseJoint(j: XmlNode, reverse: XmlNode): void {
  if (j.tag === 'WeldJoint') return;
  const one = REVERSED[j.tag];
  if (!one) {
    throw new OsimError(
      `${reverse.where}: a reversed ${j.tag} (<reverse>true</reverse>) is not supported (a reversed PinJoint, SliderJoint or WeldJoint is)`,
    );
  }
  const coordinate = optChild(optChild(j, 'coordinates') ?? EMPTY, 'Coordinate')?.attrs.name ?? '';
  const axes = AXIS_ORDER.map((name, i) => {
    const moves = name === one.moving;
    return element(
      'TransformAxis',
      j.where,
      '',
      [
        element('coordinates', j.where, moves ? coordinate : ''),
        element('axis', j.where, one.axes[i]!),
        moves
          ? element('LinearFunction', j.where, '', [element('coefficients', j.where, '1 0')], {
              name: 'function',
            })
          : element('Constant', j.where, '', [element('value', j.where, '0')], { name: 'function' }),
      ],
      { name },
    );
  });
  j.tag = 'CustomJoint';
  j.children.push(element('SpatialTransform', j.where, '', axes));
}

/**
 * XMLDocument::addPhysicalOffsetFrame30505_30517: the joint's socket `socket` now names a new frame
 * "<frame>_offset" on that frame, at the joint's location and orientation there (as OpenSim streams them).
 */
function offsetFrame(j: XmlNode, socket: string, location: string, orientation: string): XmlNode {
  const s = optChild(j, socket);
  if (!s || s.text === '') throw new OsimError(`${j.where}: missing <${socket}>`);
  const frame = lastSegment(s.text);
  const at = (tag: string) => (optChild(j, tag) ? vec3(j, tag).map(streamed).join(' ') : '0 0 0');
  const parentPath = frame === 'ground' ? '/ground' : `/bodyset/${frame}`;
  s.text = `${frame}_offset`;
  return element(
    'PhysicalOffsetFrame',
    j.where,
    '',
    [
      element('socket_parent', j.where, parentPath),
      element('translation', j.where, at(location)),
      element('orientation', j.where, at(orientation)),
    ],
    { name: `${frame}_offset` },
  );
}

/** 3.x wrote a TransformAxis' function inside <function>; 4.x writes the function element itself. */
function unwrapFunction(axis: XmlNode): void {
  const wrapper = optChild(axis, 'function');
  if (!wrapper) return;
  axis.children.splice(axis.children.indexOf(wrapper), 1, ...wrapper.children);
}

const INERTIA_TAGS = ['inertia_xx', 'inertia_yy', 'inertia_zz', 'inertia_xy', 'inertia_xz', 'inertia_yz'];

/** Body.cpp (Version < 30500): the six inertia_xx... become one <inertia>; PhysicalFrame.cpp (< 30502): meshes. */
function upgradeBody(b: XmlNode, version: number): void {
  if (version < 30500 && !optChild(b, 'inertia')) {
    // Body.cpp starts from (1, 1, 1, 0, 0, 0) for the components the file leaves out.
    const inertia = [1, 1, 1, 0, 0, 0];
    INERTIA_TAGS.forEach((tag, i) => {
      const c = removeChild(b, tag);
      if (!c) return;
      const x = Number(c.text);
      if (c.text === '' || !Number.isFinite(x))
        throw new OsimError(`${c.where}: "${c.text}" is not a number`);
      inertia[i] = x;
    });
    b.children.push(element('inertia', b.where, inertia.map(streamed).join(' ')));
  }
  if (version < 30502) attachedGeometry(b, version);
}

function vec(node: XmlNode, tag: string, n: number, fallback: number): number[] {
  const c = optChild(node, tag);
  if (!c || c.text === '') return new Array<number>(n).fill(fallback);
  const xs = c.text.split(/\s+/).map(Number);
  if (xs.length !== n || !xs.every(Number.isFinite))
    throw new OsimError(`${c.where}: expected ${n} numbers, found "${c.text}"`);
  return xs;
}

/**
 * PhysicalFrame.cpp (Version < 30502): a body's VisibleObject becomes attached_geometry Meshes, each scaled by its
 * own and the VisibleObject's scale factors. A mesh whose DisplayGeometry or VisibleObject transform (three
 * body-fixed XYZ angles, then a translation) is not the identity hangs on a PhysicalOffsetFrame of the body placed
 * by it, as OpenSim streams it. Where both are set (OpenSim composes them into one frame and found no model that
 * does this), the VisibleObject's frame carries the DisplayGeometry's.
 */
function attachedGeometry(b: XmlNode, version: number): void {
  const visible = removeChild(b, 'VisibleObject');
  if (!visible) return;
  const body = b.attrs.name ?? '';
  const at = visible.where;
  const outerScale = vec(visible, 'scale_factors', 3, 1);
  const meshes: XmlNode[] = [];
  const frames: XmlNode[] = [];
  const mesh = (name: string, file: string, scale: number[]) =>
    element(
      'Mesh',
      at,
      '',
      [
        element('socket_frame', at, '..'),
        element('scale_factors', at, scale.map(streamed).join(' ')),
        element('mesh_file', at, file),
      ],
      { name },
    );
  const frame = (name: string, parent: string, xform: number[], children: XmlNode[]) =>
    element(
      'PhysicalOffsetFrame',
      at,
      '',
      [
        element('socket_parent', at, parent),
        element('translation', at, xform.slice(3).map(streamed).join(' ')),
        element('orientation', at, xform.slice(0, 3).map(streamed).join(' ')),
        ...children,
      ],
      { name },
    );
  if (version < 20101) {
    const files = (optChild(visible, 'geometry_files')?.text ?? '').split(/\s+/).filter((f) => f !== '');
    for (const [i, file] of files.entries()) meshes.push(mesh(`${body}_geom_${i}`, file, outerScale));
  } else {
    const outer = vec(visible, 'transform', 6, 0);
    const isIdentity = (x: number[]) => x.every((v) => v === 0);
    const displays = optChild(optChild(visible, 'GeometrySet') ?? EMPTY, 'objects')?.children ?? [];
    for (const [i, d] of displays.entries()) {
      const file = optChild(d, 'geometry_file')?.text ?? '';
      if (file === '') continue;
      const inner = vec(d, 'transform', 6, 0);
      const scale = vec(d, 'scale_factors', 3, 1).map((s, k) => s * outerScale[k]!);
      const m = mesh(`${body}_geom_${i + 1}`, file, scale);
      const name = `${body}_geom_frame_${i + 1}`;
      const geometry = [element('attached_geometry', at, '', [m])];
      if (isIdentity(inner) && isIdentity(outer)) meshes.push(m);
      else if (isIdentity(inner) || isIdentity(outer))
        frames.push(frame(name, '..', isIdentity(inner) ? outer : inner, geometry));
      else {
        frames.push(frame(`${name}_outer`, '..', outer, []));
        frames.push(frame(name, `${name}_outer`, inner, geometry));
      }
    }
  }
  if (frames.length > 0) {
    const components = optChild(b, 'components') ?? element('components', b.where);
    if (!b.children.includes(components)) b.children.push(components);
    components.children.push(...frames);
  }
  if (meshes.length > 0) b.children.push(element('attached_geometry', at, '', meshes));
}

/** The path points' body and coordinates as sockets (Version < 30505), older spellings before that. */
function upgradePathPoint(p: XmlNode, version: number): void {
  if (p.tag === 'MovingPathPoint' && version < 30000) {
    for (const axis of ['X', 'Y', 'Z']) renameChild(p, `${axis}Attachment`, `${axis.toLowerCase()}_location`);
  }
  if (p.tag === 'ConditionalPathPoint' && version <= 20001) renameChild(p, 'coordinates', 'coordinate');
  if (version >= 30505) return;
  const body = removeChild(p, 'body');
  if (body) {
    const path = body.text === 'ground' ? '/ground' : `/bodyset/${body.text}`;
    p.children.push(element('socket_parent_frame', body.where, path));
  }
  const sockets =
    p.tag === 'ConditionalPathPoint'
      ? ['coordinate']
      : p.tag === 'MovingPathPoint'
        ? ['x_coordinate', 'y_coordinate', 'z_coordinate']
        : [];
  for (const tag of sockets) {
    const c = removeChild(p, tag);
    if (c) p.children.push(element(`socket_${tag}`, c.where, c.text));
  }
}

/** Force.cpp and Muscle.cpp: isDisabled (< 30509), a muscle's GeometryPath and pennation (<= 20301), controls (< 30513). */
function upgradeForce(f: XmlNode, version: number): void {
  if (version < 30509) renameNegated(f, 'isDisabled', 'appliesForce');
  if (f.tag === 'PointToPointSpring' && version < 30500) {
    // PointToPointSpring::updateFromXMLNode: body1 and body2 become sockets (updateConnecteePath30517).
    for (const n of ['1', '2']) {
      const b = removeChild(f, `body${n}`);
      if (b) f.children.push(element(`socket_body${n}`, b.where, bodyPath(b.text)));
    }
  }
  if (f.tag === 'BushingForce' && version < 30505) linkerFrames(f);
  if (f.tag === 'PointActuator' && version < 10905) {
    // PointActuator.cpp (before 10905, a "Force"): its properties renamed, its force in ground, the other way.
    renameChild(f, 'body_B', 'body');
    renameChild(f, 'point_B', 'point');
    renameChild(f, 'direction_A', 'direction');
    // set_force_is_global(true) before the properties are read: a value in the file still wins.
    if (!optChild(f, 'force_is_global')) f.children.push(element('force_is_global', f.where, 'true'));
    const d = optChild(f, 'direction');
    if (d) d.text = negated(vec(f, 'direction', 3, 0));
  }
  if (f.tag === 'TorqueActuator' && version < 10905) {
    // TorqueActuator.cpp (before 10905, a "Force"): body_A is bodyB and body_B bodyA, its axis the other way.
    renameChild(f, 'body_A', 'bodyB_');
    renameChild(f, 'body_B', 'bodyA');
    renameChild(f, 'bodyB_', 'bodyB');
    renameChild(f, 'direction_A', 'axis');
    const axis = optChild(f, 'axis');
    if (axis) axis.text = negated(vec(f, 'axis', 3, 0));
  }
  if (f.tag === 'PrescribedForce' && version < 30506) {
    // PrescribedForce::updateFromXMLNode: its body becomes the socket frame (updateConnecteePath30517).
    const b = removeChild(f, 'body');
    if (b) f.children.push(element('socket_frame', b.where, bodyPath(b.text)));
  }
  if (version <= 20301) {
    if (!optChild(f, 'GeometryPath') && optChild(f, 'PathPointSet')) {
      const sets = ['PathPointSet', 'PathWrapSet'].flatMap((t) => removeChild(f, t) ?? []);
      f.children.push(element('GeometryPath', f.where, '', sets));
    }
    renameChild(f, 'pennation_angle', 'pennation_angle_at_optimal');
  }
  if (version < 30513 && optChild(f, 'GeometryPath')) {
    // A muscle's control bounds of 0 and 1 were written by mistake; the muscle's own defaults apply.
    if (Number(optChild(f, 'min_control')?.text) === 0) removeChild(f, 'min_control');
    if (Number(optChild(f, 'max_control')?.text) === 1) removeChild(f, 'max_control');
  }
}

/** A vector's numbers the other way, as text (each the exact negative). */
function negated(v: readonly number[]): string {
  return v.map((x) => String(-x)).join(' ');
}

/** XMLDocument::updateConnecteePath30517 for a body of the BodySet (or the ground). */
function bodyPath(body: string): string {
  return body === 'ground' ? '/ground' : `/bodyset/${body}`;
}

/**
 * TwoFrameLinker::updateFromXMLNode (Version < 30505): body_1 / body_2 become sockets frame1 / frame2, on a new
 * PhysicalOffsetFrame "<body>_offset" of the force's <frames> where location_body_N or orientation_body_N is
 * not zero (XMLDocument::addPhysicalOffsetFrame30505_30517, streamed at 6 digits), else on the body itself.
 */
function linkerFrames(f: XmlNode): void {
  const frames: XmlNode[] = [];
  for (const n of ['1', '2']) {
    const body = removeChild(f, `body_${n}`)?.text ?? '';
    const p = optChild(f, `location_body_${n}`) ? vec3(f, `location_body_${n}`) : [0, 0, 0];
    const o = optChild(f, `orientation_body_${n}`) ? vec3(f, `orientation_body_${n}`) : [0, 0, 0];
    removeChild(f, `location_body_${n}`);
    removeChild(f, `orientation_body_${n}`);
    let socket = bodyPath(body);
    if ([...p, ...o].some((x) => x !== 0)) {
      socket = `${body}_offset`;
      const parent = body === 'ground' ? '../../../ground' : `../../../bodyset/${body}`;
      frames.push(
        element(
          'PhysicalOffsetFrame',
          f.where,
          '',
          [
            element('socket_parent', f.where, parent),
            element('translation', f.where, p.map(streamed).join(' ')),
            element('orientation', f.where, o.map(streamed).join(' ')),
          ],
          { name: socket },
        ),
      );
    }
    f.children.push(element(`socket_frame${n}`, f.where, socket));
  }
  if (frames.length > 0) {
    const own = optChild(f, 'frames');
    if (own) own.children.push(...frames);
    else f.children.unshift(element('frames', f.where, '', frames));
  }
}

function renameNegated(n: XmlNode, from: string, to: string): void {
  const c = optChild(n, from);
  if (!c) return;
  c.tag = to;
  c.text = c.text.toLowerCase() === 'true' ? 'false' : 'true';
}
