// Unit quaternions {x, y, z, w} (w the scalar part), the orientation form Rapier and three.js use.
import { cos, hypot3, hypot4, sin } from './libm.ts';
import type { Mat3 } from './mat3.ts';
import type { Vec3 } from './vec3.ts';

export interface Quat {
  readonly x: number;
  readonly y: number;
  readonly z: number;
  readonly w: number;
}

export function fromAxisAngle(axis: Vec3, angle: number): Quat {
  const n = hypot3(axis.x, axis.y, axis.z);
  if (!(n > 0)) throw new Error('rotation axis has zero length');
  const s = sin(angle / 2) / n;
  return { x: axis.x * s, y: axis.y * s, z: axis.z * s, w: cos(angle / 2) };
}

/** a * b: rotate by b, then by a. */
export function multiply(a: Quat, b: Quat): Quat {
  return {
    x: a.w * b.x + a.x * b.w + a.y * b.z - a.z * b.y,
    y: a.w * b.y - a.x * b.z + a.y * b.w + a.z * b.x,
    z: a.w * b.z + a.x * b.y - a.y * b.x + a.z * b.w,
    w: a.w * b.w - a.x * b.x - a.y * b.y - a.z * b.z,
  };
}

export function conjugate(q: Quat): Quat {
  return { x: -q.x, y: -q.y, z: -q.z, w: q.w };
}

export function rotate(q: Quat, v: Vec3): Vec3 {
  const out = new Float64Array(3);
  rotateInto(q.x, q.y, q.z, q.w, v.x, v.y, v.z, out, 0);
  return { x: out[0]!, y: out[1]!, z: out[2]! };
}

/**
 * Writes q * v * conj(q) into out[o..o+2], for a unit q. Allocation-free: the path code calls it for every
 * path point every physics step. Uses v' = v + w t + u x t with t = 2 u x v (u = the vector part).
 */
export function rotateInto(
  qx: number,
  qy: number,
  qz: number,
  qw: number,
  vx: number,
  vy: number,
  vz: number,
  out: Float64Array,
  o: number,
): void {
  const tx = 2 * (qy * vz - qz * vy);
  const ty = 2 * (qz * vx - qx * vz);
  const tz = 2 * (qx * vy - qy * vx);
  out[o] = vx + qw * tx + (qy * tz - qz * ty);
  out[o + 1] = vy + qw * ty + (qz * tx - qx * tz);
  out[o + 2] = vz + qw * tz + (qx * ty - qy * tx);
}

export function toMat3(q: Quat): Mat3 {
  const out = new Float64Array(9);
  quatToMatrix(Float64Array.of(q.x, q.y, q.z, q.w), 0, out, 0);
  return Array.from(out) as unknown as Mat3;
}

/** Writes the row-major rotation matrix of the unit quaternion q[o..o+3] (x, y, z, w) into out[r..r+8]. */
export function quatToMatrix(q: Float64Array, o: number, out: Float64Array, r: number): void {
  const x = q[o]!;
  const y = q[o + 1]!;
  const z = q[o + 2]!;
  const w = q[o + 3]!;
  out[r] = 1 - 2 * (y * y + z * z);
  out[r + 1] = 2 * (x * y - z * w);
  out[r + 2] = 2 * (x * z + y * w);
  out[r + 3] = 2 * (x * y + z * w);
  out[r + 4] = 1 - 2 * (x * x + z * z);
  out[r + 5] = 2 * (y * z - x * w);
  out[r + 6] = 2 * (x * z - y * w);
  out[r + 7] = 2 * (y * z + x * w);
  out[r + 8] = 1 - 2 * (x * x + y * y);
}

/** The unit quaternion of a rotation matrix (Shepperd's method: branch on the largest diagonal term). */
export function fromMat3(m: Mat3): Quat {
  const q = shepperd;
  fromMat3Into(m, 0, q, 0);
  return { x: q[0]!, y: q[1]!, z: q[2]!, w: q[3]! };
}

const shepperd = new Float64Array(4);

/**
 * fromMat3 of the row-major m[mo..mo+8] into out[o..o+3] (x, y, z, w), without objects: Shepperd's method,
 * then normalize's operations.
 */
export function fromMat3Into(m: ArrayLike<number>, mo: number, out: Float64Array, o: number): void {
  const m00 = m[mo]!;
  const m01 = m[mo + 1]!;
  const m02 = m[mo + 2]!;
  const m10 = m[mo + 3]!;
  const m11 = m[mo + 4]!;
  const m12 = m[mo + 5]!;
  const m20 = m[mo + 6]!;
  const m21 = m[mo + 7]!;
  const m22 = m[mo + 8]!;
  const trace = m00 + m11 + m22;
  let x: number;
  let y: number;
  let z: number;
  let w: number;
  if (trace > 0) {
    const s = 2 * Math.sqrt(1 + trace);
    w = s / 4;
    x = (m21 - m12) / s;
    y = (m02 - m20) / s;
    z = (m10 - m01) / s;
  } else if (m00 > m11 && m00 > m22) {
    const s = 2 * Math.sqrt(1 + m00 - m11 - m22);
    w = (m21 - m12) / s;
    x = s / 4;
    y = (m01 + m10) / s;
    z = (m02 + m20) / s;
  } else if (m11 > m22) {
    const s = 2 * Math.sqrt(1 + m11 - m00 - m22);
    w = (m02 - m20) / s;
    x = (m01 + m10) / s;
    y = s / 4;
    z = (m12 + m21) / s;
  } else {
    const s = 2 * Math.sqrt(1 + m22 - m00 - m11);
    w = (m10 - m01) / s;
    x = (m02 + m20) / s;
    y = (m12 + m21) / s;
    z = s / 4;
  }
  const n = hypot4(x, y, z, w);
  if (!(n > 0)) throw new Error('cannot normalize a zero quaternion');
  out[o] = x / n;
  out[o + 1] = y / n;
  out[o + 2] = z / n;
  out[o + 3] = w / n;
}

export function normalize(q: Quat): Quat {
  const n = hypot4(q.x, q.y, q.z, q.w);
  if (!(n > 0)) throw new Error('cannot normalize a zero quaternion');
  return { x: q.x / n, y: q.y / n, z: q.z / n, w: q.w / n };
}
