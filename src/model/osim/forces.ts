// The ForceSet's forces between two bodies: PointToPointSpring (OpenSim PointToPointSpring.cpp) and BushingForce
// (OpenSim BushingForce.cpp, a TwoFrameLinker of two PhysicalFrames), with OpenSim 4.6's defaults for what the
// file leaves out. Older documents' body_1 / location_body_1 ... are brought to 4.6's sockets and frames first
// (upgrade.ts).
import type { BushingForce, Frame, PointToPointSpring } from '../schema.ts';
import { nameOf, OsimError, optChild, optNumber, vec3, type XmlNode } from './xml.ts';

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
