// The ConstraintSet: CoordinateCouplerConstraints (a dependent coordinate as a function of one independent one),
// PointConstraints, WeldConstraints, PointOnLineConstraints and ConstantDistanceConstraints (body constraints). Any other enforced constraint changes the motion and
// is refused; one with isEnforced false is read past. Older documents' body_1 / location_body_1 ... are brought
// to 4.6's sockets and frames first (upgrade.ts).
import type { BodyConstraint, Coupler } from '../schema.ts';
import { coordinateName } from './coordinateNames.ts';
import type { FrameOf } from './forces.ts';
import { readFunctionIn } from './functions.ts';
import { bool, child, nameOf, number, OsimError, optChild, vec3, type XmlNode } from './xml.ts';

export interface Constraints {
  readonly couplers: Coupler[];
  readonly bodyConstraints: BodyConstraint[];
}

export function readConstraints(set: XmlNode | undefined, frameOf: FrameOf): Constraints {
  const couplers: Coupler[] = [];
  const bodyConstraints: BodyConstraint[] = [];
  for (const c of optChild(set ?? emptyNode, 'objects')?.children ?? []) {
    // OpenSim 4's isEnforced (OpenSim 3's isDisabled is its negation).
    const enforced = optChild(c, 'isEnforced')
      ? bool(c, 'isEnforced')
      : !(optChild(c, 'isDisabled') && bool(c, 'isDisabled'));
    if (!enforced) continue;
    if (c.tag === 'CoordinateCouplerConstraint') couplers.push(readCoupler(c));
    else if (c.tag === 'PointConstraint') bodyConstraints.push(readPoint(c, frameOf));
    else if (c.tag === 'WeldConstraint') bodyConstraints.push(readWeld(c, frameOf));
    else if (c.tag === 'PointOnLineConstraint') bodyConstraints.push(readPointOnLine(c, frameOf));
    else if (c.tag === 'ConstantDistanceConstraint') bodyConstraints.push(readDistance(c, frameOf));
    else throw new OsimError(`${c.where}: ${c.tag} '${c.attrs.name ?? ''}' is not supported`);
  }
  return { couplers, bodyConstraints };
}

/** An unnamed constraint's name: its class in lower case, as OpenSim 4.6 names it (measured: "pointconstraint"). */
function constraintName(c: XmlNode): string {
  return c.attrs.name ? c.attrs.name : c.tag.toLowerCase();
}

function socketOf(c: XmlNode, socket: string, frameOf: FrameOf): ReturnType<FrameOf> {
  if (!optChild(c, socket) || child(c, socket).text.trim() === '')
    throw new OsimError(`${c.where}: ${c.tag} '${constraintName(c)}': missing <${socket}>`);
  return frameOf(c, socket);
}

/**
 * PointConstraint: socket_body_1 / socket_body_2 and location_body_1 / location_body_2 (default the origins).
 * Simbody's Ball takes the points in the sockets' mobilized bodies (PointConstraint::extendAddToSystem), so on a
 * socket naming an offset frame the location stays in its body's frame, as OpenSim 4.6 reads it.
 */
function readPoint(c: XmlNode, frameOf: FrameOf): BodyConstraint {
  return { kind: 'point', name: constraintName(c), ...bodiesAndLocations(c, frameOf) };
}

/** socket_body_1 / socket_body_2 and location_body_1 / location_body_2 in them (default the origins). */
function bodiesAndLocations(
  c: XmlNode,
  frameOf: FrameOf,
): { body1: string; point1: [number, number, number]; body2: string; point2: [number, number, number] } {
  const at = (n: string): [number, number, number] =>
    optChild(c, `location_body_${n}`) ? vec3(c, `location_body_${n}`) : [0, 0, 0];
  return {
    body1: socketOf(c, 'socket_body_1', frameOf).body,
    point1: at('1'),
    body2: socketOf(c, 'socket_body_2', frameOf).body,
    point2: at('2'),
  };
}

/**
 * WeldConstraint (a TwoFrameLinker): socket_frame1 / socket_frame2, a body, the ground or a PhysicalOffsetFrame of
 * the constraint's <frames> or of the model; Simbody's Weld takes each frame in its base body
 * (findTransformInBaseFrame).
 */
function readWeld(c: XmlNode, frameOf: FrameOf): BodyConstraint {
  const one = socketOf(c, 'socket_frame1', frameOf);
  const two = socketOf(c, 'socket_frame2', frameOf);
  return {
    kind: 'weld',
    name: constraintName(c),
    body1: one.body,
    frame1: one.frame,
    body2: two.body,
    frame2: two.frame,
  };
}

/**
 * PointOnLineConstraint: socket_line_body / socket_follower_body, line_direction_vec and point_on_line in the line
 * body's frame, point_on_follower in the follower's (each required here); Simbody's PointOnLine takes them in the
 * sockets' mobilized bodies, the direction made a unit vector.
 */
function readPointOnLine(c: XmlNode, frameOf: FrameOf): BodyConstraint {
  const at = (tag: string): [number, number, number] => vec3(c, tag);
  const direction = at('line_direction_vec');
  if (!direction.some((x) => x !== 0))
    throw new OsimError(
      `${c.where}: PointOnLineConstraint '${constraintName(c)}': a zero line_direction_vec`,
    );
  return {
    kind: 'pointOnLine',
    name: constraintName(c),
    body1: socketOf(c, 'socket_line_body', frameOf).body,
    point1: at('point_on_line'),
    direction,
    body2: socketOf(c, 'socket_follower_body', frameOf).body,
    point2: at('point_on_follower'),
  };
}

/**
 * ConstantDistanceConstraint: socket_body_1 / socket_body_2, location_body_1 / location_body_2 (default the
 * origins) in the sockets' bodies and constant_distance (no default: OpenSim's is NaN); Simbody's Rod, as
 * ConstantDistanceConstraint::extendAddToSystem makes it, takes the points in the sockets' mobilized bodies.
 */
function readDistance(c: XmlNode, frameOf: FrameOf): BodyConstraint {
  if (!optChild(c, 'constant_distance'))
    throw new OsimError(
      `${c.where}: ConstantDistanceConstraint '${constraintName(c)}': missing <constant_distance>`,
    );
  const distance = number(c, 'constant_distance');
  if (!(distance > 0))
    throw new OsimError(
      `${c.where}: ConstantDistanceConstraint '${constraintName(c)}': constant_distance ${distance} is not a positive length`,
    );
  return {
    kind: 'distance',
    name: constraintName(c),
    ...bodiesAndLocations(c, frameOf),
    distance,
  };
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
    independent: coordinateName(independent[0]!),
    dependent: coordinateName(child(c, 'dependent_coordinate_name').text),
    function: readFunctionIn(child(c, 'coupled_coordinates_function')),
    scaleFactor: optChild(c, 'scale_factor') ? number(c, 'scale_factor') : 1,
  };
}
