// Rigid transforms X = (R, p): a point given in frame B has coordinates R * v + p in frame A (X_AB).
import type { Frame } from '../schema.ts';
import type { Mat3 } from './mat3.ts';
import * as m3 from './mat3.ts';
import type { Vec3 } from './vec3.ts';
import { add, fromTuple, scale } from './vec3.ts';

export interface Transform {
  readonly rotation: Mat3;
  readonly translation: Vec3;
}

export const IDENTITY_TRANSFORM: Transform = { rotation: m3.IDENTITY, translation: { x: 0, y: 0, z: 0 } };

/** X_AC = X_AB * X_BC */
export function compose(ab: Transform, bc: Transform): Transform {
  return {
    rotation: m3.multiply(ab.rotation, bc.rotation),
    translation: add(m3.apply(ab.rotation, bc.translation), ab.translation),
  };
}

/** X_BA from X_AB. */
export function inverse(ab: Transform): Transform {
  const rt = m3.transpose(ab.rotation);
  return { rotation: rt, translation: scale(m3.apply(rt, ab.translation), -1) };
}

/** A point given in B, in A. */
export function transformPoint(ab: Transform, p: Vec3): Vec3 {
  return add(m3.apply(ab.rotation, p), ab.translation);
}

/** A direction given in B, in A. */
export function transformVector(ab: Transform, v: Vec3): Vec3 {
  return m3.apply(ab.rotation, v);
}

/** A PhysicalOffsetFrame in its body: translation, then the body-fixed X-Y-Z orientation. */
export function fromFrame(frame: Frame): Transform {
  const [a, b, c] = frame.orientation;
  return { rotation: m3.fromBodyFixedXYZ(a, b, c), translation: fromTuple(frame.translation) };
}
