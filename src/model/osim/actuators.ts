// The ForceSet's body actuators: actuators of one control whose force acts on bodies, not on a coordinate.
// PointActuator (opensim-core OpenSim/Actuators/PointActuator.cpp), PointToPointActuator
// (OpenSim/Actuators/PointToPointActuator.cpp) and PistonActuator (OpenSim/Examples/CustomActuatorExample/
// PistonActuator.cpp: the same law as PointToPointActuator, its two bodies PhysicalFrame sockets; and its
// ControllableSpring.h, a PistonActuator whose control is a stiffness, of a rest_length, default 1) and
// TorqueActuator (OpenSim/Actuators/TorqueActuator.cpp), with OpenSim 4.6's defaults for what the file leaves out.
import { fromFrame, transformPoint } from '../math/transform.ts';
import type { BodyActuator } from '../schema.ts';
import type { FrameOf } from './forces.ts';
import {
  bool,
  definedOnly,
  lastSegment,
  nameOf,
  OsimError,
  optChild,
  optControl,
  optNumber,
  text,
  vec3,
  type XmlNode,
} from './xml.ts';

type Vec3 = [number, number, number];

/** The tags of the body actuators the reader takes. */
export const BODY_ACTUATOR_TAGS = [
  'PointActuator',
  'PointToPointActuator',
  'PistonActuator',
  'ControllableSpring',
  'TorqueActuator',
];

/** Actuator's control bounds: unbounded by default (absent here, like an infinite one in the file). */
function controls(a: XmlNode): { minControl?: number; maxControl?: number } {
  return definedOnly({
    minControl: optControl(a, 'min_control', undefined),
    maxControl: optControl(a, 'max_control', undefined),
  });
}

function optVec3(n: XmlNode, tag: string, fallback: Vec3): Vec3 {
  return optChild(n, tag) ? vec3(n, tag) : fallback;
}

function optBool(n: XmlNode, tag: string, fallback: boolean): boolean {
  return optChild(n, tag) ? bool(n, tag) : fallback;
}

/**
 * PointActuator, PointToPointActuator, PistonActuator, ControllableSpring or TorqueActuator; `bodies` are the model's bodies (not the ground: the
 * first two name a body of the BodySet, as their extendConnectToModel looks it up).
 */
export function readBodyActuator(a: XmlNode, frameOf: FrameOf, bodies: ReadonlySet<string>): BodyActuator {
  const what = `${a.tag} '${nameOf(a)}'`;
  // A body property: a name of the BodySet (PointActuator::extendConnectToModel refuses any other).
  const bodyNamed = (tag: string): string => {
    const b = optChild(a, tag)?.text ?? '';
    if (b === '') throw new OsimError(`${a.where}: ${what}: missing <${tag}>`);
    if (!bodies.has(b)) throw new OsimError(`${a.where}/${tag}: ${what}: "${b}" is no body of the model`);
    return b;
  };
  const optimalForce = optNumber(a, 'optimal_force') ?? 1;
  if (!(optimalForce > 0))
    throw new OsimError(`${a.where}/optimal_force: ${what} needs an optimal force above 0`);
  if (a.tag === 'PointActuator') {
    const direction = optVec3(a, 'direction', [1, 0, 0]);
    // Its force is along SimTK::UnitVec3(direction), which a zero vector does not have.
    if (direction.every((x) => x === 0))
      throw new OsimError(`${a.where}/direction: ${what}: a zero direction`);
    return {
      kind: 'point',
      name: nameOf(a),
      body: bodyNamed('body'),
      point: optVec3(a, 'point', [0, 0, 0]),
      pointIsGlobal: optBool(a, 'point_is_global', false),
      direction,
      forceIsGlobal: optBool(a, 'force_is_global', false),
      optimalForce,
      ...controls(a),
    };
  }
  if (a.tag === 'TorqueActuator') {
    // TorqueActuator::extendConnectToModel: both bodies named (a body, or the ground: a frame of the model).
    const frame = (tag: string): string => {
      const b = lastSegment(optChild(a, tag)?.text ?? '');
      if (b === '') throw new OsimError(`${a.where}: ${what}: missing <${tag}>`);
      if (b !== 'ground' && !bodies.has(b))
        throw new OsimError(`${a.where}/${tag}: ${what}: "${text(a, tag)}" is no body of the model`);
      return b;
    };
    const axis = optVec3(a, 'axis', [0, 0, 1]);
    if (axis.every((x) => x === 0)) throw new OsimError(`${a.where}/axis: ${what}: a zero axis`);
    return {
      kind: 'torque',
      name: nameOf(a),
      bodyA: frame('bodyA'),
      bodyB: frame('bodyB'),
      axis,
      torqueIsGlobal: optBool(a, 'torque_is_global', true),
      optimalForce,
      ...controls(a),
    };
  }
  const pointsAreGlobal = optBool(a, 'points_are_global', false);
  // A PistonActuator's frames (4.x sockets, on an offset frame too) or bodies (older files' bodyA / bodyB); a
  // point given in an offset frame is kept in its body (consumePointForce takes it there, X_BF * point).
  const end = (which: 'A' | 'B'): { body: string; point: Vec3 } => {
    const point = optVec3(a, `point${which}`, [0, 0, 0]);
    const socket = `socket_frame${which}`;
    if (a.tag === 'PointToPointActuator' || !optChild(a, socket))
      return { body: bodyNamed(`body${which}`), point };
    const on = frameOf(a, socket);
    if (on.body !== 'ground' && !bodies.has(on.body)) {
      throw new OsimError(
        `${a.where}/${socket}: ${what} is on "${text(a, socket)}", which names no body or frame of the model`,
      );
    }
    if (pointsAreGlobal) return { body: on.body, point };
    const p = transformPoint(fromFrame(on.frame), { x: point[0], y: point[1], z: point[2] });
    return { body: on.body, point: [p.x, p.y, p.z] };
  };
  const A = end('A');
  const B = end('B');
  return {
    kind: 'twoPoints',
    className: a.tag === 'PointToPointActuator' ? 'PointToPointActuator' : (a.tag as 'PistonActuator'),
    ...(a.tag === 'ControllableSpring' ? { restLength: optNumber(a, 'rest_length') ?? 1 } : {}),
    name: nameOf(a),
    bodyA: A.body,
    pointA: A.point,
    bodyB: B.body,
    pointB: B.point,
    pointsAreGlobal,
    optimalForce,
    ...controls(a),
  };
}
