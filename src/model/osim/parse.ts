// OpenSim 4 .osim (XML) -> the project's model. Pure TypeScript: runs in Node and in the browser.
import { parseAnyModel } from '../load.ts';
import * as m3 from '../math/mat3.ts';
import { compose, fromFrame, IDENTITY_TRANSFORM, type Transform, transformPoint } from '../math/transform.ts';
import { fromTuple, type Vec3 } from '../math/vec3.ts';
import {
  type AnyJoint,
  type AnyModel,
  AXIS_NAMES,
  type Body,
  type Coordinate,
  type Frame,
  MOBILITIES,
  type MobilizerJointType,
  MobilizerJointTypes,
  type MuscleGroup,
  type OsimFunction,
  type TransformAxis,
} from '../schema.ts';
import { readConstraints } from './constraints.ts';
import { readContactGeometry } from './contact.ts';
import { qualifyCoordinates } from './coordinateNames.ts';
import { FUNCTION_TAGS, readFunctionIn } from './functions.ts';
import { groupOfObjectGroup } from './labels.ts';
import { readForces } from './muscles.ts';
import { stationDefinedFrame } from './stationFrame.ts';
import { readOsimXml } from './upgrade.ts';
import { readWrapObjects } from './wrap.ts';
import {
  bool,
  child,
  lastSegment,
  nameOf,
  number,
  numbers,
  OsimError,
  optChild,
  optNumber,
  pair,
  path,
  text,
  vec3,
  type XmlNode,
} from './xml.ts';

export { OsimError } from './xml.ts';

/**
 * Parses an OpenSim model file (4.x as it is; 2.x and 3.x brought to 4.6's shape first, upgrade.ts); `sourceFile`
 * (a path or file name) is recorded by its base name.
 * Reads every Body; CustomJoint, PinJoint, SliderJoint, UniversalJoint, GimbalJoint, BallJoint, PlanarJoint,
 * FreeJoint and WeldJoint with their offset frames (PhysicalOffsetFrames, StationDefinedFrames); coordinate names
 * repeated across joints, named "<joint>/<coordinate>" (coordinateNames.ts); CoordinateCouplerConstraints; Thelen2003Muscle,
 * Millard2012EquilibriumMuscle, DeGrooteFregly2016Muscle and Schutte1993Muscle_Deprecated with their paths and path
 * wraps; CoordinateActuators;
 * WrapCylinder, WrapSphere, WrapEllipsoid and WrapTorus (a model of Thelen muscles on CustomJoints only is a
 * Model, as the app loads it: isThelenModel). Throws OsimError for what it cannot read or does not support
 * (naming the element), ModelError (from parseAnyModel, which checks the result) for bad values.
 * HuntCrossleyForces on the ContactGeometrySet's ContactSpheres and ContactHalfSpaces (contact.ts; the set is
 * kept only when a force uses it). SmoothSphereHalfSpaceForces on a ContactSphere and a
 * ContactHalfSpace (contact.ts), ElasticFoundationForces on ContactMeshes (their files named, read by the caller:
 * src/model/mesh/contactMesh.ts) and the spheres and half-spaces they touch (contact.ts), PointToPointSprings,
 * BushingForces and PrescribedForces (forces.ts), Ligaments and PathSprings on their GeometryPaths (muscles.ts),
 * PointActuators, PointToPointActuators and PistonActuators (actuators.ts). Read past, as they do not change the
 * dynamics computed here: markers, display
 * geometry and appearance, probes (measurements) and controllers (the app and the CLI give the excitations).
 */
export function parseOsim(xml: string, sourceFile: string): AnyModel {
  const doc = readOsimXml(xml);
  if (doc.tag !== 'OpenSimDocument')
    throw new OsimError(`root element is <${doc.tag}>, not <OpenSimDocument>`);
  const model = qualifyCoordinates(child(doc, 'Model'));
  // OpenSim reads a string property with its runs of whitespace (line breaks of an old file) as one space.
  const words = (tag: string) => (optChild(model, tag)?.text ?? '').replace(/\s+/g, ' ');
  const credits = words('credits');
  const bodySet = path(model, 'BodySet', 'objects');
  const jointSet = path(model, 'JointSet', 'objects');
  if (bodySet.children.length === 0)
    throw new OsimError(`${bodySet.where}: the model has no Body besides the ground, so nothing can move`);
  if (!jointSet.children.some((j) => (optChild(j, 'coordinates')?.children.length ?? 0) > 0))
    throw new OsimError(`${jointSet.where}: no joint of the model has a coordinate, so nothing can move`);
  const forceSet = forcesOf(model);
  const frames = modelFrames(model);
  const contact = readContactGeometry(model);
  const forces = readForces(
    forceSet,
    readGroups(forceSet),
    contact.unsupported,
    (n, socket) => socketFrame(n, socket, frames),
    new Set(bodySet.children.map((b) => b.attrs.name ?? '')),
  );
  const ground = optChild(model, 'Ground');
  const { couplers: constraints, bodyConstraints } = readConstraints(
    optChild(model, 'ConstraintSet'),
    (n, socket) => socketFrame(n, socket, frames),
  );
  const wrapObjects = [
    ...(ground ? readWrapObjects(ground, 'ground') : []),
    ...bodySet.children.flatMap((b) => readWrapObjects(b, nameOf(b))),
  ];
  return parseAnyModel({
    format: 'musclepose-model',
    version: 1,
    source: { file: baseName(sourceFile), modelName: nameOf(model) },
    credits: credits === '' ? 'not stated in the model' : credits,
    publications: words('publications'),
    license: licenseOf(credits),
    gravity: optChild(model, 'gravity') ? vec3(model, 'gravity') : [0, -9.80665, 0],
    bodies: bodySet.children.map(readBody),
    joints: jointSet.children.map((j) => readJoint(j, frames)),
    coordinates: jointSet.children.flatMap(readCoordinates),
    muscles: forces.muscles,
    ...(constraints.length > 0 ? { constraints } : {}),
    ...(bodyConstraints.length > 0 ? { bodyConstraints } : {}),
    ...(forces.actuators.length > 0 ? { actuators: forces.actuators } : {}),
    ...(forces.limitForces.length > 0 ? { limitForces: forces.limitForces } : {}),
    ...(forces.contactForces.length > 0 || forces.smoothContacts.length > 0 || forces.elasticForces.length > 0
      ? { contactGeometry: contact.geometry }
      : {}),
    ...(forces.contactForces.length > 0 ? { contactForces: forces.contactForces } : {}),
    ...(forces.elasticForces.length > 0 ? { elasticForces: forces.elasticForces } : {}),
    ...(forces.smoothContacts.length > 0 ? { smoothContacts: forces.smoothContacts } : {}),
    ...(forces.springs.length > 0 ? { springs: forces.springs } : {}),
    ...(forces.bushings.length > 0 ? { bushings: forces.bushings } : {}),
    ...(forces.pathForces.length > 0 ? { pathForces: forces.pathForces } : {}),
    ...(forces.prescribedForces.length > 0 ? { prescribedForces: forces.prescribedForces } : {}),
    ...(forces.bodyActuators.length > 0 ? { bodyActuators: forces.bodyActuators } : {}),
    ...(wrapObjects.length > 0 ? { wrapObjects } : {}),
  });
}

/**
 * What a model's own <components> may hold besides forces: frames (modelFrames), and what does not move it
 * (markers, stations, IMUs, Moco's metabolics, which only report). Anything else there is read as a force.
 */
const NOT_FORCES = new Set([
  'PhysicalOffsetFrame',
  'StationDefinedFrame',
  'Marker',
  'Station',
  'IMU',
  'Bhargava2004SmoothedMuscleMetabolics',
]);

/**
 * The ForceSet with the forces the model lists in its own <components> after its objects (Moco's 2D_gait keeps
 * its SmoothSphereHalfSpaceForces and a CoordinateActuator there; OpenSim adds every Force component to the
 * system), so none is read past.
 */
function forcesOf(model: XmlNode): XmlNode {
  const set = optChild(model, 'ForceSet');
  const own = (optChild(model, 'components')?.children ?? []).filter((c) => !NOT_FORCES.has(c.tag));
  const objects = [...((set && optChild(set, 'objects')?.children) ?? []), ...own];
  const base = set ?? {
    tag: 'ForceSet',
    attrs: {},
    children: [],
    text: '',
    where: `${model.where}/ForceSet`,
  };
  return {
    ...base,
    children: [
      ...base.children.filter((c) => c.tag !== 'objects'),
      { tag: 'objects', attrs: {}, children: objects, text: '', where: `${base.where}/objects` },
    ],
  };
}

function baseName(file: string): string {
  return file.split(/[\\/]/).pop() || file;
}

/** gait2392's credits state "Creative Commons (CCBY 3.0) ... http://creativecommons.org/licenses/by/3.0/". */
function licenseOf(credits: string): string {
  const m = /creativecommons\.org\/licenses\/by\/(\d+\.\d+)/i.exec(credits);
  return m
    ? `CC BY ${m[1]} (http://creativecommons.org/licenses/by/${m[1]}/)`
    : 'not stated in the model credits';
}

function readBody(b: XmlNode): Body {
  if (b.tag !== 'Body')
    throw new OsimError(`${b.where}: <${b.tag}> '${b.attrs.name ?? ''}' is not supported`);
  // OpenSim 4.6's Body::constructProperties: mass_center 0 and inertia 0 where the file leaves them out.
  const i = optChild(b, 'inertia') ? numbers(b, 'inertia') : [0, 0, 0, 0, 0, 0];
  if (i.length !== 6) throw new OsimError(`${b.where}/inertia: expected 6 numbers, found ${i.length}`);
  return {
    name: nameOf(b),
    mass: number(b, 'mass'),
    massCenter: optChild(b, 'mass_center') ? vec3(b, 'mass_center') : [0, 0, 0],
    inertia: [i[0]!, i[1]!, i[2]!, i[3]!, i[4]!, i[5]!],
  };
}

/**
 * A PhysicalOffsetFrame or StationDefinedFrame outside the joints, or a Station, and the body that owns it ('' for
 * the model's own).
 */
interface ModelFrame {
  readonly node: XmlNode;
  readonly owner: string;
}

/**
 * The frames outside joints (PhysicalOffsetFrames and StationDefinedFrames in bodies' <components> and the model's
 * own and ComponentSet), by name, and the Stations there, which place StationDefinedFrames.
 */
interface ModelFrames {
  readonly frames: ReadonlyMap<string, ModelFrame>;
  readonly stations: ReadonlyMap<string, ModelFrame>;
  /** The joints' own <frames> by "<joint>/<frame>", for a path through the JointSet (/jointset/<joint>/<frame>). */
  readonly jointFrames: ReadonlyMap<string, ModelFrame>;
}

function modelFrames(model: XmlNode): ModelFrames {
  const frames = new Map<string, ModelFrame>();
  const stations = new Map<string, ModelFrame>();
  const add = (list: XmlNode | undefined, owner: string) => {
    for (const c of list?.children ?? []) {
      if (c.tag === 'PhysicalOffsetFrame' || c.tag === 'StationDefinedFrame')
        frames.set(nameOf(c), { node: c, owner });
      else if (c.tag === 'Station') stations.set(nameOf(c), { node: c, owner });
    }
  };
  for (const b of path(model, 'BodySet', 'objects').children) add(optChild(b, 'components'), nameOf(b));
  add(optChild(model, 'components'), '');
  const set = optChild(model, 'ComponentSet');
  if (set) {
    const objects = optChild(set, 'objects');
    for (const c of objects?.children ?? []) {
      // Frames serve joints; markers, stations and IMUs (sensors) do not change the motion.
      if (!['PhysicalOffsetFrame', 'StationDefinedFrame', 'Marker', 'Station', 'IMU'].includes(c.tag))
        throw new OsimError(`${c.where}: <${c.tag}> '${c.attrs.name ?? ''}' is not supported`);
    }
    add(objects, '');
  }
  const jointFrames = new Map<string, ModelFrame>();
  for (const j of path(model, 'JointSet', 'objects').children)
    for (const f of optChild(j, 'frames')?.children ?? [])
      if (f.tag === 'PhysicalOffsetFrame')
        jointFrames.set(`${nameOf(j)}/${nameOf(f)}`, { node: f, owner: '' });
  return { frames, stations, jointFrames };
}

/** A frame reference through the JointSet ("/jointset/<joint>/<frame>", or relative to it): "<joint>/<frame>". */
function jointFrameKey(reference: string): string | null {
  const segments = reference.split('/').filter((x) => x !== '');
  const k = segments.lastIndexOf('jointset');
  return k >= 0 && k === segments.length - 3 ? `${segments[k + 1]}/${segments[k + 2]}` : null;
}

function readJoint(j: XmlNode, modelFrames: ModelFrames): AnyJoint {
  const parent = socketFrame(j, 'socket_parent_frame', modelFrames);
  const child_ = socketFrame(j, 'socket_child_frame', modelFrames);
  const common = {
    name: nameOf(j),
    parent: parent.body,
    child: child_.body,
    parentFrame: parent.frame,
    childFrame: child_.frame,
  };
  if ((MobilizerJointTypes as readonly string[]).includes(j.tag)) {
    const type = j.tag as MobilizerJointType;
    const coordinates = (optChild(j, 'coordinates')?.children ?? []).map(nameOf);
    if (coordinates.length !== MOBILITIES[type]) {
      throw new OsimError(
        `${j.where}: a ${type} has ${MOBILITIES[type]} coordinates, the file lists ${coordinates.length}`,
      );
    }
    if (type === 'EllipsoidJoint' || type === 'ScapulothoracicJoint')
      return { ...common, type, coordinates, ...surfaceOf(j) };
    return { ...common, type, coordinates };
  }
  if (j.tag !== 'CustomJoint')
    throw new OsimError(`${j.where}: ${j.tag} '${j.attrs.name ?? ''}' is not supported`);
  const axes = child(j, 'SpatialTransform').children;
  return {
    ...common,
    type: 'CustomJoint',
    spatialTransform: AXIS_NAMES.map((axisName) => {
      const axis = axes.find((a) => a.tag === 'TransformAxis' && a.attrs.name === axisName);
      if (!axis) throw new OsimError(`${j.where}/SpatialTransform: missing TransformAxis ${axisName}`);
      return readAxis(axis, axisName);
    }),
  };
}

/** An EllipsoidJoint's radii, or a ScapulothoracicJoint's thoracic radii and winging axis (surfaceJoint.ts). */
function surfaceOf(j: XmlNode): {
  radii: [number, number, number];
  wingingOrigin?: [number, number];
  wingingDirection?: number;
} {
  const tag = j.tag === 'EllipsoidJoint' ? 'radii_x_y_z' : 'thoracic_ellipsoid_radii_x_y_z';
  if (!optChild(j, tag)) throw new OsimError(`${j.where}: ${j.tag} '${nameOf(j)}' has no <${tag}>`);
  const radii = vec3(j, tag);
  if (!radii.every((r) => r > 0)) {
    throw new OsimError(`${j.where}/${tag}: the ellipsoid's radii must be positive, got ${radii.join(' ')}`);
  }
  if (j.tag === 'EllipsoidJoint') return { radii };
  // OpenSim's defaults (ScapulothoracicJoint::constructProperties): the axis through the origin along y.
  return {
    radii,
    wingingOrigin: optChild(j, 'scapula_winging_axis_origin')
      ? pair(j, 'scapula_winging_axis_origin')
      : [0, 0],
    wingingDirection: optNumber(j, 'scapula_winging_axis_direction') ?? 0,
  };
}

/** How many frames may stand on one another under a joint (a loop in the file otherwise). */
const MAX_FRAME_CHAIN = 16;

/**
 * Resolves a joint's (or a BushingForce's) socket frame: a PhysicalOffsetFrame in its <frames> (named by the socket's last
 * segment) or elsewhere in the model, on its socket_parent: a body, the ground, or another such frame (a chain is
 * composed down to the body and its rotation written back as OpenSim's body-fixed XYZ angles; one frame keeps the
 * file's numbers); a frame in a body's components whose socket_parent is ".." stands on that body; a
 * StationDefinedFrame stands on the body its stations do (stationFrame.ts). Without such a frame, the body itself
 * with an identity offset.
 */
function socketFrame(j: XmlNode, socket: string, model: ModelFrames): { body: string; frame: Frame } {
  const own = (optChild(j, 'frames')?.children ?? []).filter((fr) => fr.tag === 'PhysicalOffsetFrame');
  const lookup = (reference: string): ModelFrame | undefined => {
    const name = lastSegment(reference);
    const mine = own.find((fr) => fr.attrs.name === name);
    return mine ? { node: mine, owner: '' } : modelFrame(reference, model);
  };
  const { body, chain } = frameChain(text(j, socket), lookup, model, 0);
  if (chain.length === 0) return { body, frame: { translation: [0, 0, 0], orientation: [0, 0, 0] } };
  if (chain.length === 1) return { body, frame: chain[0]! };
  const t = composedChain(chain);
  return {
    body,
    frame: {
      translation: [t.translation.x, t.translation.y, t.translation.z],
      orientation: m3.toBodyFixedXYZ(t.rotation),
    },
  };
}

/** X_body_socket = X_body_fn ... X_f2_f1 of a chain listed from the socket's frame down. */
function composedChain(chain: readonly Frame[]): Transform {
  return chain.reduce((inner, f) => compose(fromFrame(f), inner), IDENTITY_TRANSFORM);
}

/** A frame outside the joint at hand: in the JointSet by its path, else in the model's frames by its name. */
function modelFrame(reference: string, model: ModelFrames): ModelFrame | undefined {
  const key = jointFrameKey(reference);
  return key === null ? model.frames.get(lastSegment(reference)) : model.jointFrames.get(key);
}

/**
 * The frame `reference` names (a body, or a frame `lookup` finds) as the body it stands on and the frames
 * between, the named one first; `depth` counts the frames already followed (stations' frames included).
 */
function frameChain(
  reference: string,
  lookup: (reference: string) => ModelFrame | undefined,
  model: ModelFrames,
  depth: number,
): { body: string; chain: Frame[] } {
  const chain: Frame[] = [];
  let target = reference;
  for (let f = lookup(target); f; f = lookup(target)) {
    if (depth + chain.length >= MAX_FRAME_CHAIN)
      throw new OsimError(`${f.node.where}: more than ${MAX_FRAME_CHAIN} frames stand on one another`);
    if (f.node.tag === 'StationDefinedFrame') {
      const placed = stationFrameIn(f.node, model, depth + chain.length + 1);
      chain.push({
        translation: [
          placed.transform.translation.x,
          placed.transform.translation.y,
          placed.transform.translation.z,
        ],
        orientation: m3.toBodyFixedXYZ(placed.transform.rotation),
      });
      target = placed.body;
      break;
    }
    chain.push({
      translation: optChild(f.node, 'translation') ? vec3(f.node, 'translation') : [0, 0, 0],
      orientation: optChild(f.node, 'orientation') ? vec3(f.node, 'orientation') : [0, 0, 0],
    });
    const parent = text(f.node, 'socket_parent');
    target = parent === '..' && f.owner !== '' ? f.owner : parent;
    if (lastSegment(target) === '..' || lastSegment(target) === '')
      throw new OsimError(`${f.node.where}/socket_parent: "${parent}" names no body or frame`);
  }
  return { body: lastSegment(target), chain };
}

/** A StationDefinedFrame's body and its transform there, from its four stations. */
function stationFrameIn(
  sdf: XmlNode,
  model: ModelFrames,
  depth: number,
): { body: string; transform: Transform } {
  let body: string | null = null;
  const point = (socket: string): Vec3 => {
    const name = lastSegment(text(sdf, socket));
    const station = model.stations.get(name);
    if (station === undefined)
      throw new OsimError(`${sdf.where}/${socket}: "${text(sdf, socket)}" names no Station of the model`);
    const parent = text(station.node, 'socket_parent_frame');
    const on = parent === '..' && station.owner !== '' ? station.owner : parent;
    const placed = frameChain(on, (r) => modelFrame(r, model), model, depth);
    if (body !== null && placed.body !== body) {
      throw new OsimError(
        `${sdf.where}/${socket}: station ${name} stands on ${placed.body}, the others on ${body} ` +
          "(a StationDefinedFrame's stations must share one base frame)",
      );
    }
    body = placed.body;
    const location = optChild(station.node, 'location') ? vec3(station.node, 'location') : [0, 0, 0];
    return transformPoint(composedChain(placed.chain), fromTuple(location as [number, number, number]));
  };
  const a = point('socket_point_a');
  const b = point('socket_point_b');
  const c = point('socket_point_c');
  const origin = point('socket_origin_point');
  const axis = (tag: string, fallback: string) => optChild(sdf, tag)?.text ?? fallback;
  return {
    body: body!,
    transform: stationDefinedFrame(
      sdf.where,
      a,
      b,
      c,
      origin,
      axis('ab_axis', '+x'),
      axis('ab_x_ac_axis', '+y'),
    ),
  };
}

function readAxis(a: XmlNode, name: TransformAxis['name']): TransformAxis {
  const coords = optChild(a, 'coordinates')?.text ?? '';
  const coordinates = coords === '' ? [] : coords.split(/\s+/);
  return { name, axis: vec3(a, 'axis'), coordinates, function: axisFunction(a, coordinates) };
}

/**
 * A TransformAxis's function; one the file leaves out is OpenSim 4.6's default (SpatialTransform::connectToJoint,
 * opensim-core SpatialTransform.cpp): LinearFunction (slope 1, intercept 0) of its one coordinate, Constant 0 with
 * none, an error with several.
 */
function axisFunction(a: XmlNode, coordinates: readonly string[]): OsimFunction {
  if (a.children.some((c) => FUNCTION_TAGS.includes(c.tag) || /Function$|Spline$/.test(c.tag)))
    return readFunctionIn(a);
  if (coordinates.length === 0) return { type: 'constant', value: 0 };
  if (coordinates.length === 1) return { type: 'linear', coefficients: [1, 0] };
  throw new OsimError(
    `${a.where}: TransformAxis of ${coordinates.length} coordinates (${coordinates.join(', ')}) and no function (several need one)`,
  );
}

/** OpenSim 4.6's Coordinate(): get_default_value() 0, get_range() -10..10, clamped and locked false. */
const COORDINATE_DEFAULTS = {
  defaultValue: 0,
  range: [-10, 10] as [number, number],
  clamped: false,
  locked: false,
};

function readCoordinates(j: XmlNode): Coordinate[] {
  const joint = nameOf(j);
  const list = optChild(j, 'coordinates')?.children ?? [];
  return list.map((c, index) => {
    const name = nameOf(c);
    const prescribed = optChild(c, 'prescribed');
    if (prescribed && bool(c, 'prescribed'))
      throw new OsimError(`${c.where}: a prescribed Coordinate '${name}' is not supported`);
    return {
      name,
      joint,
      motionType: motionType(j, c, index),
      // OpenSim 4.6's Coordinate() defaults where the file is silent (read with its Python package).
      defaultValue: optChild(c, 'default_value')
        ? number(c, 'default_value')
        : COORDINATE_DEFAULTS.defaultValue,
      range: optChild(c, 'range') ? pair(c, 'range') : COORDINATE_DEFAULTS.range,
      clamped: optChild(c, 'clamped') ? bool(c, 'clamped') : COORDINATE_DEFAULTS.clamped,
      locked: optChild(c, 'locked') ? bool(c, 'locked') : COORDINATE_DEFAULTS.locked,
      ...(optChild(c, 'is_free_to_satisfy_constraints') && bool(c, 'is_free_to_satisfy_constraints')
        ? { freeToSatisfyConstraints: true as const }
        : {}),
    };
  });
}

/**
 * A mobilizer joint's from its kind (Slider's, Planar's last two and Free's last three translate); a CustomJoint's
 * as OpenSim 4 infers it: rotational if any rotation axis uses the coordinate, translational if only translation
 * axes do. (OpenSim 4 reads past an old file's <motion_type>; upgrade.ts removes it.)
 */
function motionType(j: XmlNode, c: XmlNode, index: number): Coordinate['motionType'] {
  if (j.tag === 'SliderJoint') return 'translational';
  if (j.tag === 'PlanarJoint') return index === 0 ? 'rotational' : 'translational';
  if (j.tag === 'FreeJoint') return index < 3 ? 'rotational' : 'translational';
  if (j.tag !== 'CustomJoint') return 'rotational';
  const name = nameOf(c);
  const axes = child(j, 'SpatialTransform').children;
  const usedBy = (kind: string) =>
    axes.some(
      (a) =>
        a.attrs.name?.startsWith(kind) &&
        (optChild(a, 'coordinates')?.text ?? '').split(/\s+/).includes(name),
    );
  if (usedBy('rotation')) return 'rotational';
  if (usedBy('translation')) return 'translational';
  throw new OsimError(`${c.where}: no transform axis of its joint uses this coordinate`);
}

/** The ForceSet's ObjectGroups as muscle name -> groups, in the file's group order (other groups skipped). */
function readGroups(forceSet: XmlNode): Map<string, MuscleGroup[]> {
  const out = new Map<string, MuscleGroup[]>();
  for (const g of optChild(forceSet, 'groups')?.children ?? []) {
    if (g.tag !== 'ObjectGroup') continue;
    const group = groupOfObjectGroup(nameOf(g));
    if (!group) continue;
    const members = optChild(g, 'members')?.text ?? '';
    for (const m of members === '' ? [] : members.split(/\s+/)) out.set(m, [...(out.get(m) ?? []), group]);
  }
  return out;
}
