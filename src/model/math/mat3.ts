// 3x3 rotation matrices, row-major in a 9-tuple: m[3 * row + col].
import { asin, atan2, cos, sin, sincosInto } from './libm.ts';
import type { Vec3 } from './vec3.ts';
import { cross, normalize, vec3 } from './vec3.ts';

export type Mat3 = readonly [number, number, number, number, number, number, number, number, number];

export const IDENTITY: Mat3 = [1, 0, 0, 0, 1, 0, 0, 0, 1];

export function multiply(a: Mat3, b: Mat3): Mat3 {
  const out = new Array<number>(9);
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++) {
      out[3 * r + c] = a[3 * r]! * b[c]! + a[3 * r + 1]! * b[3 + c]! + a[3 * r + 2]! * b[6 + c]!;
    }
  }
  return out as unknown as Mat3;
}

export function transpose(m: Mat3): Mat3 {
  return [m[0], m[3], m[6], m[1], m[4], m[7], m[2], m[5], m[8]];
}

export function apply(m: Mat3, v: Vec3): Vec3 {
  return {
    x: m[0] * v.x + m[1] * v.y + m[2] * v.z,
    y: m[3] * v.x + m[4] * v.y + m[5] * v.z,
    z: m[6] * v.x + m[7] * v.y + m[8] * v.z,
  };
}

/** Rotation by `angle` (right hand) about `axis`, which is normalised first (Rodrigues' formula). */
export function fromAxisAngle(axis: Vec3, angle: number): Mat3 {
  const { x, y, z } = normalize(axis);
  const c = cos(angle);
  const s = sin(angle);
  const t = 1 - c;
  return [
    t * x * x + c,
    t * x * y - s * z,
    t * x * z + s * y,
    t * x * y + s * z,
    t * y * y + c,
    t * y * z - s * x,
    t * x * z - s * y,
    t * y * z + s * x,
    t * z * z + c,
  ];
}

/**
 * A body-fixed X-Y-Z sequence: rotate about x by a, then about the new y by b, then the new z by c, so
 * R = Rx(a) * Ry(b) * Rz(c). This is how OpenSim reads a PhysicalOffsetFrame's `orientation`.
 */
export function fromBodyFixedXYZ(a: number, b: number, c: number): Mat3 {
  return multiply(
    multiply(fromAxisAngle({ x: 1, y: 0, z: 0 }, a), fromAxisAngle({ x: 0, y: 1, z: 0 }, b)),
    fromAxisAngle({ x: 0, y: 0, z: 1 }, c),
  );
}

/**
 * The body-fixed X-Y-Z angles (a, b, c) of a rotation, fromBodyFixedXYZ's inverse: b in [-pi/2, pi/2]; at
 * b = +-pi/2 (gimbal lock) a takes the whole turn about x and c is 0.
 */
export function toBodyFixedXYZ(r: Mat3): [number, number, number] {
  // R = Rx(a) Ry(b) Rz(c): R02 = sin b, R12 = -sin a cos b, R22 = cos a cos b, R01 = -cos b sin c, R00 = cos b cos c.
  const sb = Math.max(-1, Math.min(1, r[2]!));
  const b = asin(sb);
  if (Math.abs(sb) > 1 - 1e-12) return [atan2(r[7]!, r[4]!), b, 0];
  return [atan2(-r[5]!, r[8]!), b, atan2(-r[1]!, r[0]!)];
}

/** multiply of a[ao..ao+8] and b[bo..bo+8] into out[o..o+8] (out apart from both). */
export function multiplyInto(
  a: Float64Array,
  ao: number,
  b: Float64Array,
  bo: number,
  out: Float64Array,
  o: number,
): void {
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++) {
      out[o + 3 * r + c] =
        a[ao + 3 * r]! * b[bo + c]! +
        a[ao + 3 * r + 1]! * b[bo + 3 + c]! +
        a[ao + 3 * r + 2]! * b[bo + 6 + c]!;
    }
  }
}

/** axisAngleInto's cos and sin. */
const cosSin = new Float64Array(2);

/** fromAxisAngle of a unit axis (x, y, z) into out[o..o+8]: Rodrigues' formula, the same operations. */
export function axisAngleInto(
  x: number,
  y: number,
  z: number,
  angle: number,
  out: Float64Array,
  o: number,
): void {
  // cos and sin of the angle from one libm call (the same doubles; no double returned)
  sincosInto(angle, cosSin, 0);
  const c = cosSin[0]!;
  const s = cosSin[1]!;
  const t = 1 - c;
  out[o] = t * x * x + c;
  out[o + 1] = t * x * y - s * z;
  out[o + 2] = t * x * z + s * y;
  out[o + 3] = t * x * y + s * z;
  out[o + 4] = t * y * y + c;
  out[o + 5] = t * y * z - s * x;
  out[o + 6] = t * x * z - s * y;
  out[o + 7] = t * y * z + s * x;
  out[o + 8] = t * z * z + c;
}

/** A rotation whose first column is the unit vector u (so it takes x onto u). */
export function alignX(u: Vec3): Mat3 {
  const x = normalize(u);
  // The coordinate axis least aligned with u completes the basis.
  const ax = Math.abs(x.x);
  const ay = Math.abs(x.y);
  const az = Math.abs(x.z);
  const pick = ax <= ay && ax <= az ? vec3(1, 0, 0) : ay <= az ? vec3(0, 1, 0) : vec3(0, 0, 1);
  const y = normalize(cross(pick, x));
  const z = cross(x, y);
  return [x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z];
}
