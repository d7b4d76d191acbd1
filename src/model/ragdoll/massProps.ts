// Rigid-body mass properties: combining bodies (parallel-axis theorem), moving them between frames, scaling
// them, and the principal axes Rapier wants (setAdditionalMassProperties takes principal moments + a frame).

import type { Mat3 } from '../math/mat3.ts';
import * as m3 from '../math/mat3.ts';
import { fromMat3, type Quat } from '../math/quat.ts';
import type { Transform } from '../math/transform.ts';
import { transformPoint } from '../math/transform.ts';
import type { Vec3 } from '../math/vec3.ts';
import { addScaled, scale, sub, ZERO } from '../math/vec3.ts';
import type { Body } from '../schema.ts';

export interface MassProps {
  readonly mass: number;
  /** Centre of mass in the body frame. */
  readonly com: Vec3;
  /** Inertia about the centre of mass, in body-frame axes (symmetric, row-major). */
  readonly inertia: Mat3;
}

/** OpenSim's [Ixx, Iyy, Izz, Ixy, Ixz, Iyz] as a symmetric matrix. */
export function fromModelBody(body: Body): MassProps {
  const [xx, yy, zz, xy, xz, yz] = body.inertia;
  return {
    mass: body.mass,
    com: { x: body.massCenter[0], y: body.massCenter[1], z: body.massCenter[2] },
    inertia: [xx, xy, xz, xy, yy, yz, xz, yz, zz],
  };
}

/** A body of mass m with principal radii of gyration (rx, ry, rz) along the frame's axes, centred at com. */
export function fromGyration(mass: number, com: Vec3, rx: number, ry: number, rz: number): MassProps {
  return { mass, com, inertia: [mass * rx * rx, 0, 0, 0, mass * ry * ry, 0, 0, 0, mass * rz * rz] };
}

/** The same body described in frame A, given X_AB (B the frame `props` is expressed in). */
export function expressIn(ab: Transform, props: MassProps): MassProps {
  const r = ab.rotation;
  return {
    mass: props.mass,
    com: transformPoint(ab, props.com),
    inertia: m3.multiply(m3.multiply(r, props.inertia), m3.transpose(r)),
  };
}

/** Masses and inertias times `factor` (centres unchanged): the `seed` preset's uniform mass scaling. */
export function scaleMass(props: MassProps, factor: number): MassProps {
  return {
    mass: props.mass * factor,
    com: props.com,
    inertia: props.inertia.map((v) => v * factor) as never,
  };
}

/** Several bodies, all expressed in one frame, as one rigid body (parallel-axis theorem about the joint COM). */
export function combine(parts: readonly MassProps[]): MassProps {
  const mass = parts.reduce((s, p) => s + p.mass, 0);
  if (!(mass > 0)) throw new Error('combined body has no mass');
  let com = ZERO;
  for (const p of parts) com = addScaled(com, p.com, p.mass / mass);
  const inertia = new Array<number>(9).fill(0);
  for (const p of parts) {
    const d = sub(p.com, com);
    const d2 = d.x * d.x + d.y * d.y + d.z * d.z;
    const dd = [d.x, d.y, d.z];
    for (let i = 0; i < 3; i++) {
      for (let j = 0; j < 3; j++) {
        inertia[3 * i + j]! += p.inertia[3 * i + j]! + p.mass * ((i === j ? d2 : 0) - dd[i]! * dd[j]!);
      }
    }
  }
  return { mass, com, inertia: inertia as unknown as Mat3 };
}

/**
 * The centre of mass of what is left of `whole` without `parts` (all in one frame), so the parts and that
 * rest together keep the whole's mass and centre of mass.
 */
export function remainderCom(whole: MassProps, parts: readonly MassProps[]): Vec3 {
  let moment = scale(whole.com, whole.mass);
  let mass = whole.mass;
  for (const p of parts) {
    moment = addScaled(moment, p.com, -p.mass);
    mass -= p.mass;
  }
  if (!(mass > 0)) throw new Error('the parts weigh more than the whole');
  return scale(moment, 1 / mass);
}

export interface Principal {
  /** Principal moments, along the columns of `frame`. */
  readonly moments: Vec3;
  /** Rotation from the principal axes to the body frame. */
  readonly frame: Quat;
}

/** Principal moments and axes of a symmetric inertia (cyclic Jacobi rotations; exact for diagonal input). */
export function principal(inertia: Mat3): Principal {
  const a = [...inertia];
  const v = [1, 0, 0, 0, 1, 0, 0, 0, 1];
  for (let sweep = 0; sweep < 50; sweep++) {
    const off = Math.abs(a[1]!) + Math.abs(a[2]!) + Math.abs(a[5]!);
    if (off < 1e-15 * (Math.abs(a[0]!) + Math.abs(a[4]!) + Math.abs(a[8]!))) break;
    for (const [p, q] of [
      [0, 1],
      [0, 2],
      [1, 2],
    ] as const) {
      const apq = a[3 * p + q]!;
      if (apq === 0) continue;
      const theta = (a[3 * q + q]! - a[3 * p + p]!) / (2 * apq);
      const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
      const c = 1 / Math.sqrt(t * t + 1);
      const s = t * c;
      for (let k = 0; k < 3; k++) {
        const akp = a[3 * k + p]!;
        const akq = a[3 * k + q]!;
        a[3 * k + p] = c * akp - s * akq;
        a[3 * k + q] = s * akp + c * akq;
      }
      for (let k = 0; k < 3; k++) {
        const apk = a[3 * p + k]!;
        const aqk = a[3 * q + k]!;
        a[3 * p + k] = c * apk - s * aqk;
        a[3 * q + k] = s * apk + c * aqk;
      }
      for (let k = 0; k < 3; k++) {
        const vkp = v[3 * k + p]!;
        const vkq = v[3 * k + q]!;
        v[3 * k + p] = c * vkp - s * vkq;
        v[3 * k + q] = s * vkp + c * vkq;
      }
    }
  }
  // Columns of v are the principal axes; make it a proper rotation before turning it into a quaternion.
  const det = m3Det(v);
  if (det < 0) for (let k = 0; k < 3; k++) v[3 * k + 2] = -v[3 * k + 2]!;
  return { moments: { x: a[0]!, y: a[4]!, z: a[8]! }, frame: fromMat3(v as unknown as Mat3) };
}

function m3Det(m: readonly number[]): number {
  return (
    m[0]! * (m[4]! * m[8]! - m[5]! * m[7]!) -
    m[1]! * (m[3]! * m[8]! - m[5]! * m[6]!) +
    m[2]! * (m[3]! * m[7]! - m[4]! * m[6]!)
  );
}
