// OpenSim's EllipsoidJoint and ScapulothoracicJoint, whose child slides on an ellipsoid as it turns. Both are
// Simbody's Ellipsoid mobilizer (Simbody RigidBodyNodeSpec_Ellipsoid.h): R_FM the body-fixed X-Y-Z rotation of
// its three coordinates, M's origin the point (a n_x, b n_y, c n_z) of the ellipsoid of semi-axes (a, b, c) about
// F's origin, n = M's z axis in F; its generalized speeds are w_FM in F (as a Ball's), so M's origin moves at
// diag(a, b, c) (w x n). The ScapulothoracicJoint (OpenSim 4.6 ScapulothoracicJoint.cpp) puts that mobilizer on
// its parent frame turned pi/2 about z, the thoracic radii swapped x <-> y, a massless body on its M turned back by
// -pi/2 about z, and on that body a pin about the winging axis (direction (-sin d, cos d, 0) through (x0, y0, 0))
// by its fourth coordinate; the child frame stands on the pin's body. The massless bodies carry nothing: the
// joint is the composition.
import { cos, sin } from '../math/libm.ts';
import type { Mat3 } from '../math/mat3.ts';
import * as m3 from '../math/mat3.ts';
import type { Transform } from '../math/transform.ts';
import type { Vec3 } from '../math/vec3.ts';
import { add, cross, sub, vec3 } from '../math/vec3.ts';

export interface SurfaceJoint {
  /** The mobilizer's semi-axes along its frame's x, y, z (m). */
  readonly radii: Vec3;
  /** The mobilizer's frame in the joint's F (the scapulothoracic's turned pi/2 about z), or null: F itself. */
  readonly turn: Mat3 | null;
  /**
   * The scapulothoracic's winging pin in the frame on the mobilizer's M turned back (its axis, unit, and a point
   * on it), turned by the joint's fourth coordinate; null for an EllipsoidJoint.
   */
  readonly wing: { readonly axis: Vec3; readonly origin: Vec3 } | null;
}

/** Rz(pi/2) and its inverse, exactly (Simbody's cos(pi/2) is 6.1e-17: 1e-17 m on these joints). */
const QUARTER: Mat3 = [0, -1, 0, 1, 0, 0, 0, 0, 1];
const BACK: Mat3 = [0, 1, 0, -1, 0, 0, 0, 0, 1];

/** An EllipsoidJoint of these semi-axes. */
export function ellipsoidJoint(radii: Vec3): SurfaceJoint {
  return { radii, turn: null, wing: null };
}

/** A ScapulothoracicJoint: the thorax's ellipsoid radii (x, y, z in the parent frame), the winging axis's origin and direction. */
export function scapulothoracicJoint(
  thoracic: Vec3,
  wingingOrigin: readonly [number, number],
  wingingDirection: number,
): SurfaceJoint {
  return {
    radii: vec3(thoracic.y, thoracic.x, thoracic.z),
    turn: QUARTER,
    wing: {
      axis: vec3(-sin(wingingDirection), cos(wingingDirection), 0),
      origin: vec3(wingingOrigin[0], wingingOrigin[1], 0),
    },
  };
}

/** The mobilizer's rotation, M's origin on the ellipsoid, and the rest's offset of the joint's M from it. */
interface Parts {
  readonly rotation: Mat3;
  readonly onSurface: Vec3;
  readonly normal: Vec3;
  /** After the mobilizer's M (in it): the rotation and the joint's M origin. */
  readonly afterRotation: Mat3;
  readonly afterOrigin: Vec3;
}

function parts(s: SurfaceJoint, angles: readonly number[]): Parts {
  const rotation = m3.fromBodyFixedXYZ(angles[0]!, angles[1]!, angles[2]!);
  const normal = vec3(rotation[2], rotation[5], rotation[8]);
  const onSurface = vec3(s.radii.x * normal.x, s.radii.y * normal.y, s.radii.z * normal.z);
  if (s.wing === null)
    return { rotation, onSurface, normal, afterRotation: m3.IDENTITY, afterOrigin: vec3(0, 0, 0) };
  // Turned back, then the pin: a rotation about the winging axis through its origin.
  const pin = m3.fromAxisAngle(s.wing.axis, angles[3]!);
  const o = s.wing.origin;
  return {
    rotation,
    onSurface,
    normal,
    afterRotation: m3.multiply(BACK, pin),
    afterOrigin: m3.apply(BACK, sub(o, m3.apply(pin, o))),
  };
}

/** X_FM of the joint at its coordinates' values (angles: three, or four with the winging). */
export function surfaceTransform(s: SurfaceJoint, angles: readonly number[]): Transform {
  const p = parts(s, angles);
  const rotation = m3.multiply(p.rotation, p.afterRotation);
  const translation = add(p.onSurface, m3.apply(p.rotation, p.afterOrigin));
  if (s.turn === null) return { rotation, translation };
  return { rotation: m3.multiply(s.turn, rotation), translation: m3.apply(s.turn, translation) };
}

/**
 * M's motion in F (angular velocity, M origin's velocity) per unit rate of coordinate k (0..3) or, `perSpeed`,
 * per unit generalized speed (the mobilizer's: w_FM along its frame's axis k; the winging's: its rate).
 */
export function surfaceRates(
  s: SurfaceJoint,
  angles: readonly number[],
  k: number,
  perSpeed: boolean,
): { angular: Vec3; linear: Vec3 } {
  const p = parts(s, angles);
  const origin = add(p.onSurface, m3.apply(p.rotation, p.afterOrigin));
  let angular: Vec3;
  let linear: Vec3;
  if (k < 3) {
    // The body-fixed sequence's axis k carried by the turns before it, or (per speed) the frame's own axis.
    const unit = [vec3(1, 0, 0), vec3(0, 1, 0), vec3(0, 0, 1)][k]!;
    const before =
      perSpeed || k === 0
        ? m3.IDENTITY
        : k === 1
          ? m3.fromAxisAngle(vec3(1, 0, 0), angles[0]!)
          : m3.multiply(
              m3.fromAxisAngle(vec3(1, 0, 0), angles[0]!),
              m3.fromAxisAngle(vec3(0, 1, 0), angles[1]!),
            );
    angular = m3.apply(before, unit);
    const slide = cross(angular, p.normal);
    const onSurface = vec3(s.radii.x * slide.x, s.radii.y * slide.y, s.radii.z * slide.z);
    linear = add(onSurface, cross(angular, sub(origin, p.onSurface)));
  } else {
    const wing = s.wing!;
    angular = m3.apply(p.rotation, m3.apply(BACK, wing.axis));
    const point = add(p.onSurface, m3.apply(p.rotation, m3.apply(BACK, wing.origin)));
    linear = cross(angular, sub(origin, point));
  }
  if (s.turn === null) return { angular, linear };
  return { angular: m3.apply(s.turn, angular), linear: m3.apply(s.turn, linear) };
}
