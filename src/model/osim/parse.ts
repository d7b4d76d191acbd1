// OpenSim 4 .osim (XML) -> the project's Model. Pure TypeScript: runs in Node and in the browser.
import { parseAnyModel } from '../load.ts';
import type { AnyModel, Body, Coordinate, Frame, Joint, MuscleGroup, TransformAxis } from '../schema.ts';
import { readFunctionIn } from './functions.ts';
import { groupOfObjectGroup } from './labels.ts';
import { readMuscles } from './muscles.ts';
import {
  bool,
  child,
  lastSegment,
  nameOf,
  number,
  numbers,
  OsimError,
  optChild,
  pair,
  path,
  readXml,
  text,
  vec3,
  type XmlNode,
} from './xml.ts';

export { OsimError } from './xml.ts';

const AXIS_NAMES = [
  'rotation1',
  'rotation2',
  'rotation3',
  'translation1',
  'translation2',
  'translation3',
] as const;

/**
 * Parses an OpenSim 4 model file; `sourceFile` (a path or file name) is recorded by its base name.
 * Reads Thelen2003Muscle, Millard2012EquilibriumMuscle and DeGrooteFregly2016Muscle (a model of Thelen muscles
 * only is a Model, as the app loads it: isThelenModel). Throws OsimError for what it cannot read, ModelError (from
 * parseAnyModel, which checks the result) for bad values.
 */
export function parseOsim(xml: string, sourceFile: string): AnyModel {
  const doc = readXml(xml);
  if (doc.tag !== 'OpenSimDocument')
    throw new OsimError(`root element is <${doc.tag}>, not <OpenSimDocument>`);
  const model = child(doc, 'Model');
  const credits = text(model, 'credits');
  const jointSet = path(model, 'JointSet', 'objects');
  const forceSet = child(model, 'ForceSet');
  return parseAnyModel({
    format: 'musclepose-model',
    version: 1,
    source: { file: baseName(sourceFile), modelName: nameOf(model) },
    credits,
    publications: optChild(model, 'publications')?.text ?? '',
    license: licenseOf(credits),
    gravity: vec3(model, 'gravity'),
    bodies: path(model, 'BodySet', 'objects').children.map(readBody),
    joints: jointSet.children.map(readJoint),
    coordinates: jointSet.children.flatMap(readCoordinates),
    muscles: readMuscles(forceSet, readGroups(forceSet)),
  });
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
  if (b.tag !== 'Body') throw new OsimError(`${b.where}: unsupported body <${b.tag}>`);
  const i = numbers(b, 'inertia');
  if (i.length !== 6) throw new OsimError(`${b.where}/inertia: expected 6 numbers, found ${i.length}`);
  return {
    name: nameOf(b),
    mass: number(b, 'mass'),
    massCenter: vec3(b, 'mass_center'),
    inertia: [i[0]!, i[1]!, i[2]!, i[3]!, i[4]!, i[5]!],
  };
}

function readJoint(j: XmlNode): Joint {
  if (j.tag !== 'CustomJoint') throw new OsimError(`${j.where}: unsupported joint <${j.tag}>`);
  const parent = socketFrame(j, 'socket_parent_frame');
  const child_ = socketFrame(j, 'socket_child_frame');
  const axes = child(j, 'SpatialTransform').children;
  return {
    name: nameOf(j),
    type: 'CustomJoint',
    parent: parent.body,
    child: child_.body,
    parentFrame: parent.frame,
    childFrame: child_.frame,
    spatialTransform: AXIS_NAMES.map((axisName) => {
      const axis = axes.find((a) => a.tag === 'TransformAxis' && a.attrs.name === axisName);
      if (!axis) throw new OsimError(`${j.where}/SpatialTransform: missing TransformAxis ${axisName}`);
      return readAxis(axis, axisName);
    }),
  };
}

/**
 * Resolves a joint's socket frame: a PhysicalOffsetFrame in the joint's <frames> (named by the socket's last
 * segment), whose socket_parent names the body; or, if no such frame, the body itself with an identity offset.
 */
function socketFrame(j: XmlNode, socket: string): { body: string; frame: Frame } {
  const target = lastSegment(text(j, socket));
  const frames = optChild(j, 'frames')?.children ?? [];
  const f = frames.find((fr) => fr.tag === 'PhysicalOffsetFrame' && fr.attrs.name === target);
  if (!f) return { body: target, frame: { translation: [0, 0, 0], orientation: [0, 0, 0] } };
  return {
    body: lastSegment(text(f, 'socket_parent')),
    frame: { translation: vec3(f, 'translation'), orientation: vec3(f, 'orientation') },
  };
}

function readAxis(a: XmlNode, name: TransformAxis['name']): TransformAxis {
  const coords = optChild(a, 'coordinates')?.text ?? '';
  return {
    name,
    axis: vec3(a, 'axis'),
    coordinates: coords === '' ? [] : coords.split(/\s+/),
    function: readFunctionIn(a),
  };
}

function readCoordinates(j: XmlNode): Coordinate[] {
  const joint = nameOf(j);
  const axes = child(j, 'SpatialTransform').children;
  const usedBy = (c: string, kind: string) =>
    axes.some(
      (a) =>
        a.attrs.name?.startsWith(kind) && (optChild(a, 'coordinates')?.text ?? '').split(/\s+/).includes(c),
    );
  return (optChild(j, 'coordinates')?.children ?? []).map((c) => {
    const name = nameOf(c);
    return {
      name,
      joint,
      motionType: motionType(c, usedBy(name, 'rotation'), usedBy(name, 'translation')),
      defaultValue: number(c, 'default_value'),
      range: pair(c, 'range'),
      clamped: bool(c, 'clamped'),
      locked: bool(c, 'locked'),
    };
  });
}

/**
 * `<motion_type>` when the file has it (OpenSim 3); otherwise as OpenSim 4's CustomJoint infers it: rotational if
 * any rotation axis uses the coordinate, translational if only translation axes do.
 */
function motionType(c: XmlNode, rotates: boolean, translates: boolean): Coordinate['motionType'] {
  const stated = optChild(c, 'motion_type')?.text.toLowerCase();
  if (stated === 'rotational' || stated === 'translational') return stated;
  if (stated !== undefined) throw new OsimError(`${c.where}/motion_type: unsupported "${stated}"`);
  if (rotates) return 'rotational';
  if (translates) return 'translational';
  throw new OsimError(`${c.where}: no transform axis of its joint uses this coordinate`);
}

/** The ForceSet's ObjectGroups as muscle name -> groups, in the file's group order. */
function readGroups(forceSet: XmlNode): Map<string, MuscleGroup[]> {
  const out = new Map<string, MuscleGroup[]>();
  for (const g of optChild(forceSet, 'groups')?.children ?? []) {
    if (g.tag !== 'ObjectGroup') continue;
    const group = groupOfObjectGroup(nameOf(g));
    if (!group) throw new OsimError(`${g.where}: unknown ObjectGroup name (add it to labels.ts)`);
    const members = optChild(g, 'members')?.text ?? '';
    for (const m of members === '' ? [] : members.split(/\s+/)) out.set(m, [...(out.get(m) ?? []), group]);
  }
  return out;
}
