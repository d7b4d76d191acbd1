// The ForceSet's forces between two bodies: PointToPointSpring (OpenSim PointToPointSpring.cpp) and BushingForce
// (OpenSim BushingForce.cpp, a TwoFrameLinker of two PhysicalFrames), and PrescribedForce (PrescribedForce.cpp:
// functions of time on one frame), with OpenSim 4.6's defaults for what the file leaves out. Older documents' body_1 / location_body_1 ... are brought to 4.6's sockets and frames first
// (upgrade.ts).
import type { BushingForce, Frame, OsimFunction, PointToPointSpring, PrescribedForce } from '../schema.ts';
import { FUNCTION_TAGS, readFunction } from './functions.ts';
import { bool, nameOf, OsimError, optChild, optNumber, text, vec3, type XmlNode } from './xml.ts';

/** A force's frame socket resolved to the body it stands on and its offset there (parse.ts socketFrame). */
export type FrameOf = (node: XmlNode, socket: string) => { body: string; frame: Frame };

type Vec3 = [number, number, number];

function optVec3(n: XmlNode, tag: string, fallback: Vec3): Vec3 {
  return optChild(n, tag) ? vec3(n, tag) : fallback;
}

function isIdentity(f: Frame): boolean {
  return f.translation.every((x) => x === 0) && f.orientation.every((x) => x === 0);
}

/**
 * PointToPointSpring: socket_body1 / socket_body2, point1 and point2 (default the bodies' origins), stiffness
 * (default 1) and rest_length (default 0). Simbody's spring acts on the sockets' mobilized bodies at the points
 * given in those bodies' frames, so a socket naming an offset frame is refused rather than read otherwise.
 */
export function readPointToPointSpring(f: XmlNode, frameOf: FrameOf): PointToPointSpring {
  const body = (socket: string) => {
    if (!optChild(f, socket))
      throw new OsimError(`${f.where}: PointToPointSpring '${nameOf(f)}': missing <${socket}>`);
    const r = frameOf(f, socket);
    if (!isIdentity(r.frame)) {
      throw new OsimError(
        `${f.where}/${socket}: PointToPointSpring '${nameOf(f)}' on an offset frame is not supported (name its body)`,
      );
    }
    return r.body;
  };
  return {
    name: nameOf(f),
    body1: body('socket_body1'),
    body2: body('socket_body2'),
    point1: optVec3(f, 'point1', [0, 0, 0]),
    point2: optVec3(f, 'point2', [0, 0, 0]),
    stiffness: optNumber(f, 'stiffness') ?? 1,
    restLength: optNumber(f, 'rest_length') ?? 0,
  };
}

/**
 * BushingForce: socket_frame1 / socket_frame2 (a body, the ground, or a PhysicalOffsetFrame of the force's
 * <frames> or of the model), its stiffnesses and dampings (OpenSim 4.6's defaults 0).
 */
export function readBushingForce(f: XmlNode, frameOf: FrameOf): BushingForce {
  const frame = (socket: string) => {
    if (!optChild(f, socket))
      throw new OsimError(`${f.where}: BushingForce '${nameOf(f)}': missing <${socket}>`);
    return frameOf(f, socket);
  };
  const one = frame('socket_frame1');
  const two = frame('socket_frame2');
  const nonNegative = (tag: string): Vec3 => {
    const v = optVec3(f, tag, [0, 0, 0]);
    if (v.some((x) => x < 0))
      throw new OsimError(
        `${f.where}/${tag}: BushingForce '${nameOf(f)}' needs values >= 0 (Simbody's bushing)`,
      );
    return v;
  };
  return {
    name: nameOf(f),
    body1: one.body,
    frame1: one.frame,
    body2: two.body,
    frame2: two.frame,
    rotationalStiffness: nonNegative('rotational_stiffness'),
    translationalStiffness: nonNegative('translational_stiffness'),
    rotationalDamping: nonNegative('rotational_damping'),
    translationalDamping: nonNegative('translational_damping'),
  };
}

/**
 * PrescribedForce (OpenSim PrescribedForce.cpp): socket_frame (a body, the ground or an offset frame; an older
 * file's <body> is brought to it, upgrade.ts), the FunctionSets forceFunctions, pointFunctions and
 * torqueFunctions (three functions of time each, or none: PrescribedForce::updateFromXMLNode refuses another
 * count), forceIsGlobal (default true) and pointIsGlobal (default false).
 */
export function readPrescribedForce(
  f: XmlNode,
  frameOf: FrameOf,
  bodies: ReadonlySet<string>,
): PrescribedForce {
  const what = `PrescribedForce '${nameOf(f)}'`;
  if (!optChild(f, 'socket_frame')) throw new OsimError(`${f.where}: ${what}: missing <socket_frame>`);
  const on = frameOf(f, 'socket_frame');
  if (!bodies.has(on.body)) {
    throw new OsimError(
      `${f.where}/socket_frame: ${what} is on "${text(f, 'socket_frame')}", which names no body or frame of the model`,
    );
  }
  const set = (name: 'forceFunctions' | 'pointFunctions' | 'torqueFunctions') => {
    const node =
      f.children.find((c) => c.tag === 'FunctionSet' && c.attrs.name === name) ??
      optChild(f, name)?.children.find((c) => c.tag === 'FunctionSet');
    const fns = (node && optChild(node, 'objects')?.children) ?? [];
    if (fns.length === 0) return undefined;
    if (fns.length !== 3) {
      throw new OsimError(
        `${node!.where}: ${what}: ${name} has ${fns.length} functions; three (x, y, z) or none are needed`,
      );
    }
    return fns.map((fn) => {
      if (!FUNCTION_TAGS.includes(fn.tag))
        throw new OsimError(`${fn.where}: ${what}: ${name} <${fn.tag}> is not supported`);
      return readFunction(fn);
    }) as [OsimFunction, OsimFunction, OsimFunction];
  };
  const force = set('forceFunctions');
  const point = set('pointFunctions');
  const torque = set('torqueFunctions');
  return {
    name: nameOf(f),
    body: on.body,
    frame: on.frame,
    ...(force ? { force } : {}),
    ...(point ? { point } : {}),
    ...(torque ? { torque } : {}),
    // PrescribedForce::constructProperties.
    forceIsGlobal: optChild(f, 'forceIsGlobal') ? bool(f, 'forceIsGlobal') : true,
    pointIsGlobal: optChild(f, 'pointIsGlobal') ? bool(f, 'pointIsGlobal') : false,
  };
}
