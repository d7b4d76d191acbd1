// Coordinates read back from body poses, and joint torques written as body torques, allocation-free (the
// physics step calls both every step).
// A ball joint's relative rotation R_FM = R(a1, q1) R(a2, q2) R(a3, q3) (OpenSim CustomJoint: body-fixed
// sequence about the joint's axes, here signed unit axes such as hip_l's z, -x, -y). With B = [a1 a2 a3] a
// proper signed permutation, B^T R_FM B = Rx(q1) Ry(q2) Rz(q3), decomposed as a standard X-Y-Z sequence.
// A hinge's angle is the relative rotation's angle about its axis. Joint frames F and M are parallel to their
// bodies (checked in world.ts), so R_FM = R_parent^T R_child.

import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import { asin, atan2, hypot3, sincosInto } from '../math/libm.ts';
import { rotateInto } from '../math/quat.ts';
import type { Vec3 } from '../math/vec3.ts';
import { jointTensors, type RagdollJointSpec, type RagdollSpec } from './spec.ts';

/** Below this |cos q2| a ball joint is near gimbal lock: rates and torques use the clamped value. */
const MIN_COS = 0.05;

interface BallLayout {
  /** Per axis: which body axis (0 x, 1 y, 2 z) and its sign. */
  readonly perm: Int32Array;
  readonly sign: Float64Array;
  /** The third axis was negated to make B proper; its coordinate flips sign too. */
  readonly flip3: number;
}

function ballLayout(j: RagdollJointSpec): BallLayout {
  const perm = new Int32Array(3);
  const sign = new Float64Array(3);
  j.axes.forEach((a: Vec3, i) => {
    const c = [a.x, a.y, a.z];
    const k = c.findIndex((v) => Math.abs(Math.abs(v) - 1) < 1e-9);
    if (k < 0 || c.some((v, m) => m !== k && Math.abs(v) > 1e-9)) {
      throw new Error(`ragdoll: joint ${j.name} axis ${i} is not a coordinate axis`);
    }
    perm[i] = k;
    sign[i] = Math.sign(c[k]!);
  });
  if (new Set(perm).size !== 3) throw new Error(`ragdoll: joint ${j.name} axes are not orthogonal`);
  // det(B) = sign(permutation) * s1 s2 s3
  const even = (perm[1]! - perm[0]! + 3) % 3 === 1;
  const det = (even ? 1 : -1) * sign[0]! * sign[1]! * sign[2]!;
  let flip3 = 1;
  if (det < 0) {
    sign[2] = -sign[2]!;
    flip3 = -1;
  }
  return { perm, sign, flip3 };
}

export class JointState {
  readonly coordinates: readonly string[];
  /** Coordinate values and rates, in `coordinates` order (the pelvis's six first). */
  readonly q: Float64Array;
  readonly qdot: Float64Array;
  /**
   * Per joint (9 numbers, row-major): G = J W J^T, how generalized torques on the joint's coordinates
   * (addJointTorque) change their rates (qdot = J w_F), with W the two bodies' inverse inertia tensors about
   * the joint centre (the parent's left out when it is held fixed). It treats the two bodies as if pinned only
   * to each other: more mobile than they are in the ragdoll, so implicit joint torques built on it stay stable.
   * It follows the pose, which matters where an axis turns onto a body's long axis (a raised arm's flexion)
   * and where a ball joint's axes stop being orthogonal. Hinges use G[0]. Filled by updateMobility(j).
   */
  readonly mobility: Float64Array;
  /** Per joint: the relative rotation q_rel (x, y, z, w) of the last update. */
  private readonly relative: Float64Array;
  /** Per ball joint: J (row-major 3x3), qdot = J w_F, at the last update. */
  private readonly jacobians: Float64Array;
  /** Per joint: inverse tensors of parent and child about the joint centre, in their own frames. */
  private readonly inverseTensors: Float64Array;
  private readonly parentFixed: Uint8Array;
  private readonly joints: readonly RagdollJointSpec[];
  private readonly offsets: Int32Array;
  private readonly layouts: readonly (BallLayout | null)[];
  /** Per joint: sin/cos of q1, q2 (ball), for the torque mapping. */
  private readonly trig: Float64Array;
  /** Per hinge joint: axis in F. */
  private readonly axis: Float64Array;

  constructor(
    spec: RagdollSpec,
    pelvisCoordinates: readonly string[],
    parentFixed: (joint: number) => boolean = () => false,
  ) {
    this.joints = spec.joints;
    const names = [...pelvisCoordinates];
    const offsets = new Int32Array(spec.joints.length);
    spec.joints.forEach((j, i) => {
      offsets[i] = names.length;
      names.push(...j.coordinates);
    });
    this.coordinates = names;
    this.offsets = offsets;
    this.q = new Float64Array(names.length);
    this.qdot = new Float64Array(names.length);
    this.mobility = new Float64Array(9 * spec.joints.length);
    this.jacobians = new Float64Array(9 * spec.joints.length);
    this.relative = new Float64Array(4 * spec.joints.length);
    this.inverseTensors = new Float64Array(18 * spec.joints.length);
    this.parentFixed = Uint8Array.from(spec.joints, (_, j) => (parentFixed(j) ? 1 : 0));
    spec.joints.forEach((_, j) => {
      const t = jointTensors(spec, j);
      this.inverseTensors.set(invert3(t.parent), 18 * j);
      this.inverseTensors.set(invert3(t.child), 18 * j + 9);
    });
    this.layouts = spec.joints.map((j) => (j.kind === 'ball' ? ballLayout(j) : null));
    this.trig = new Float64Array(4 * spec.joints.length);
    this.axis = new Float64Array(3 * spec.joints.length);
    spec.joints.forEach((j, i) => {
      if (j.kind !== 'hinge') return;
      const a = j.axes[0]!;
      const n = hypot3(a.x, a.y, a.z);
      this.axis[3 * i] = a.x / n;
      this.axis[3 * i + 1] = a.y / n;
      this.axis[3 * i + 2] = a.z / n;
    });
    // Hinges: G = a^T (Tp^-1 + Tc^-1) a whatever the angle (updateMobility).
    spec.joints.forEach((joint, j) => {
      if (joint.kind !== 'hinge') return;
      const ax = this.axis[3 * j]!;
      const ay = this.axis[3 * j + 1]!;
      const az = this.axis[3 * j + 2]!;
      const child = quadratic(this.inverseTensors, 18 * j + 9, ax, ay, az);
      const parent = this.parentFixed[j] ? 0 : quadratic(this.inverseTensors, 18 * j, ax, ay, az);
      this.mobility[9 * j] = parent + child;
    });
  }

  /** cos of ball joint j's second coordinate at the last update() (1 for hinges). */
  cosSecond(j: number): number {
    return this.layouts[j] ? this.trig[4 * j + 3]! : 1;
  }

  /** Index of joint j's first coordinate in q. */
  offset(j: number): number {
    return this.offsets[j]!;
  }

  /** Reads every coordinate and rate from ragdoll body poses and velocities (POSE/VELOCITY_STRIDE layouts). */
  update(poses: Float64Array, velocities: Float64Array): void {
    this.readPelvis(poses, velocities);
    for (let j = 0; j < this.joints.length; j++) {
      const spec = this.joints[j]!;
      const p = POSE_STRIDE * spec.parent;
      const c = POSE_STRIDE * spec.child;
      // q_rel = conj(q_parent) * q_child
      const ax = -poses[p + 3]!;
      const ay = -poses[p + 4]!;
      const az = -poses[p + 5]!;
      const aw = poses[p + 6]!;
      const bx = poses[c + 3]!;
      const by = poses[c + 4]!;
      const bz = poses[c + 5]!;
      const bw = poses[c + 6]!;
      let rx = aw * bx + ax * bw + ay * bz - az * by;
      let ry = aw * by - ax * bz + ay * bw + az * bx;
      let rz = aw * bz + ax * by - ay * bx + az * bw;
      let rw = aw * bw - ax * bx - ay * by - az * bz;
      if (rw < 0) {
        rx = -rx;
        ry = -ry;
        rz = -rz;
        rw = -rw;
      }
      // Relative angular velocity in F (the parent frame): R_parent^T (w_child - w_parent), rotating by the
      // conjugate (ax, ay, az, aw) of the parent's orientation.
      const vp = VELOCITY_STRIDE * spec.parent;
      const vc = VELOCITY_STRIDE * spec.child;
      const wx = velocities[vc + 3]! - velocities[vp + 3]!;
      const wy = velocities[vc + 4]! - velocities[vp + 4]!;
      const wz = velocities[vc + 5]! - velocities[vp + 5]!;
      rotateInto(ax, ay, az, aw, wx, wy, wz, scratch, 0);
      const o = this.offsets[j]!;
      const layout = this.layouts[j];
      if (layout) {
        this.readBall(j, layout, rx, ry, rz, rw, scratch[0]!, scratch[1]!, scratch[2]!, o);
      } else {
        const ux = this.axis[3 * j]!;
        const uy = this.axis[3 * j + 1]!;
        const uz = this.axis[3 * j + 2]!;
        this.q[o] = 2 * atan2(rx * ux + ry * uy + rz * uz, rw);
        this.qdot[o] = scratch[0]! * ux + scratch[1]! * uy + scratch[2]! * uz;
      }
    }
  }

  /** ground_pelvis: rotations about z, x, y (tilt, list, rotation), then translations x, y, z. */
  private readPelvis(poses: Float64Array, velocities: Float64Array): void {
    const qx = poses[3]!;
    const qy = poses[4]!;
    const qz = poses[5]!;
    const qw = poses[6]!;
    // Pelvis rotation = Rz(tilt) Rx(list) Ry(rotation): in the basis (z, x, y) it is X-Y-Z.
    rotationMatrix(qx, qy, qz, qw, mat);
    decomposeXYZ(permuted(mat, PELVIS_PERM, PELVIS_SIGN), angles);
    this.q[0] = angles[0]!;
    this.q[1] = angles[1]!;
    this.q[2] = angles[2]!;
    this.q[3] = poses[0]!;
    this.q[4] = poses[1]!;
    this.q[5] = poses[2]!;
    const wx = velocities[3]!;
    const wy = velocities[4]!;
    const wz = velocities[5]!;
    // w in ground = w in F (ground): rates of the X-Y-Z sequence in the permuted basis.
    ratesXYZ(angles, wz, wx, wy, rates);
    this.qdot[0] = rates[0]!;
    this.qdot[1] = rates[1]!;
    this.qdot[2] = rates[2]!;
    this.qdot[3] = velocities[0]!;
    this.qdot[4] = velocities[1]!;
    this.qdot[5] = velocities[2]!;
  }

  private readBall(
    j: number,
    layout: BallLayout,
    rx: number,
    ry: number,
    rz: number,
    rw: number,
    wx: number,
    wy: number,
    wz: number,
    o: number,
  ): void {
    rotationMatrix(rx, ry, rz, rw, mat);
    decomposeXYZ(permuted(mat, layout.perm, layout.sign), angles);
    omegaF[0] = wx;
    omegaF[1] = wy;
    omegaF[2] = wz;
    const s = layout.sign;
    const pm = layout.perm;
    const w0 = s[0]! * omegaF[pm[0]!]!;
    const w1 = s[1]! * omegaF[pm[1]!]!;
    const w2 = s[2]! * omegaF[pm[2]!]!;
    ratesXYZ(angles, w0, w1, w2, rates);
    this.q[o] = angles[0]!;
    this.q[o + 1] = angles[1]!;
    this.q[o + 2] = layout.flip3 * angles[2]!;
    this.qdot[o] = rates[0]!;
    this.qdot[o + 1] = rates[1]!;
    this.qdot[o + 2] = layout.flip3 * rates[2]!;
    const t = 4 * j;
    // The sines and cosines ratesXYZ took of these angles.
    const ca = sincos[0]!;
    const sa = sincos[1]!;
    const cb = sincos[2]!;
    const sb = sincos[3]!;
    this.trig[t] = sa;
    this.trig[t + 1] = ca;
    this.trig[t + 2] = sb;
    this.trig[t + 3] = cb;
    // J: qdot = J w_F, i.e. U'^-1 B^T with U'^-1 the X-Y-Z sequence's rate matrix (ratesXYZ) and the third
    // row flipped with its coordinate. G = J W J^T is then the mobility in coordinate space.
    let cbs = cb;
    if (Math.abs(cbs) < MIN_COS) cbs = cbs < 0 ? -MIN_COS : MIN_COS;
    const inv = rateRows;
    inv[0] = 1;
    inv[1] = (sb * sa) / cbs;
    inv[2] = (-sb * ca) / cbs;
    inv[3] = 0;
    inv[4] = ca;
    inv[5] = sa;
    inv[6] = 0;
    inv[7] = -sa / cbs;
    inv[8] = ca / cbs;
    for (let i = 0; i < 3; i++) {
      const f = i === 2 ? layout.flip3 : 1;
      for (let m = 0; m < 3; m++) jac[3 * i + pm[m]!] = f * inv[3 * i + m]! * s[m]!;
    }
    const jo = 9 * j;
    this.jacobians.set(jac, jo);
    this.relative[4 * j] = rx;
    this.relative[4 * j + 1] = ry;
    this.relative[4 * j + 2] = rz;
    this.relative[4 * j + 3] = rw;
  }

  /**
   * Computes joint j's mobility G (this.mobility[9 j ..]) for the state of the last update(); only the joints
   * whose limit or spring is acting need it.
   */
  updateMobility(j: number): void {
    // A hinge's rotation leaves its axis fixed, so a^T R Tc^-1 R^T a = a^T Tc^-1 a: constant, set at build.
    if (!this.layouts[j]) return;
    const r = this.relative;
    rotationMatrix(r[4 * j]!, r[4 * j + 1]!, r[4 * j + 2]!, r[4 * j + 3]!, mat);
    this.inverseInertiaInF(j, mat);
    const g = this.mobility;
    const jo = 9 * j;
    const jm = this.jacobians;
    for (let a = 0; a < 3; a++) {
      for (let b = 0; b < 3; b++) {
        let sum = 0;
        for (let i = 0; i < 3; i++) {
          let wj = 0;
          for (let c = 0; c < 3; c++) wj += wF[3 * i + c]! * jm[jo + 3 * b + c]!;
          sum += jm[jo + 3 * a + i]! * wj;
        }
        g[jo + 3 * a + b] = sum;
      }
    }
  }

  /** W = Tp^-1 + R Tc^-1 R^T into wF, with R = R_FM (the parent's part left out when it is fixed). */
  private inverseInertiaInF(j: number, r: Float64Array): void {
    const t = this.inverseTensors;
    const o = 18 * j;
    const fixed = this.parentFixed[j] === 1;
    for (let a = 0; a < 3; a++) {
      for (let b = 0; b < 3; b++) {
        let sum = fixed ? 0 : t[o + 3 * a + b]!;
        for (let m = 0; m < 3; m++) {
          for (let n = 0; n < 3; n++) sum += r[3 * a + m]! * t[o + 9 + 3 * m + n]! * r[3 * b + n]!;
        }
        wF[3 * a + b] = sum;
      }
    }
  }

  /**
   * Adds joint j's generalized torques (tau[k] on its k-th coordinate, N m) to the wrench array as a couple:
   * +T on the child, -T on the parent, with T chosen so its power is sum(tau_k qdot_k). Uses the rotation
   * state of the last update(); `poses` must be that update's.
   */
  addJointTorque(
    j: number,
    tau0: number,
    tau1: number,
    tau2: number,
    poses: Float64Array,
    wrenches: Float64Array,
  ): void {
    const layout = this.layouts[j];
    let tx: number;
    let ty: number;
    let tz: number;
    if (layout) {
      // T_F = J^T tau: the couple whose power is sum tau_k qdot_k (J at the last update).
      const jo = 9 * j;
      const jm = this.jacobians;
      tx = jm[jo]! * tau0 + jm[jo + 3]! * tau1 + jm[jo + 6]! * tau2;
      ty = jm[jo + 1]! * tau0 + jm[jo + 4]! * tau1 + jm[jo + 7]! * tau2;
      tz = jm[jo + 2]! * tau0 + jm[jo + 5]! * tau1 + jm[jo + 8]! * tau2;
    } else {
      tx = tau0 * this.axis[3 * j]!;
      ty = tau0 * this.axis[3 * j + 1]!;
      tz = tau0 * this.axis[3 * j + 2]!;
    }
    this.addCouple(j, tx, ty, tz, poses, wrenches);
  }

  /** A torque given in F (the parent's frame) as +T on joint j's child and -T on its parent, in ground. */
  private addCouple(
    j: number,
    tx: number,
    ty: number,
    tz: number,
    poses: Float64Array,
    wrenches: Float64Array,
  ): void {
    const spec = this.joints[j]!;
    const p = POSE_STRIDE * spec.parent;
    rotateInto(poses[p + 3]!, poses[p + 4]!, poses[p + 5]!, poses[p + 6]!, tx, ty, tz, scratch, 0);
    const c = WRENCH_STRIDE * spec.child + 3;
    const pa = WRENCH_STRIDE * spec.parent + 3;
    for (let k = 0; k < 3; k++) {
      wrenches[c + k] = wrenches[c + k]! + scratch[k]!;
      wrenches[pa + k] = wrenches[pa + k]! - scratch[k]!;
    }
  }
}

// ground_pelvis axes z, x, y.
const PELVIS_PERM = Int32Array.of(2, 0, 1);
const PELVIS_SIGN = Float64Array.of(1, 1, 1);

const scratch = new Float64Array(3);
const rateRows = new Float64Array(9);
const jac = new Float64Array(9);
const wF = new Float64Array(9);

/** Inverse of a symmetric positive definite 3x3 (row-major), by cofactors. */
function invert3(m: Float64Array): Float64Array {
  const [a, b, c, d, e, f, g, h, i] = m as unknown as number[];
  const A = e! * i! - f! * h!;
  const B = -(d! * i! - f! * g!);
  const C = d! * h! - e! * g!;
  const det = a! * A + b! * B + c! * C;
  if (!(det > 0)) throw new Error('ragdoll: a joint body has a singular inertia about the joint');
  return Float64Array.of(
    A / det,
    -(b! * i! - c! * h!) / det,
    (b! * f! - c! * e!) / det,
    B / det,
    (a! * i! - c! * g!) / det,
    -(a! * f! - c! * d!) / det,
    C / det,
    -(a! * h! - b! * g!) / det,
    (a! * e! - b! * d!) / det,
  );
}

/** u^T T u for the 3x3 row-major tensor at t[o..o+8]. */
function quadratic(t: Float64Array, o: number, x: number, y: number, z: number): number {
  return (
    x * (t[o]! * x + t[o + 1]! * y + t[o + 2]! * z) +
    y * (t[o + 3]! * x + t[o + 4]! * y + t[o + 5]! * z) +
    z * (t[o + 6]! * x + t[o + 7]! * y + t[o + 8]! * z)
  );
}
const omegaF = new Float64Array(3);
const mat = new Float64Array(9);
const permutedMat = new Float64Array(9);
const angles = new Float64Array(3);
const rates = new Float64Array(3);
/** cos a, sin a, cos b, sin b of the last ratesXYZ call's angles. */
const sincos = new Float64Array(4);

/** Row-major rotation matrix of a unit quaternion. */
function rotationMatrix(x: number, y: number, z: number, w: number, out: Float64Array): void {
  out[0] = 1 - 2 * (y * y + z * z);
  out[1] = 2 * (x * y - z * w);
  out[2] = 2 * (x * z + y * w);
  out[3] = 2 * (x * y + z * w);
  out[4] = 1 - 2 * (x * x + z * z);
  out[5] = 2 * (y * z - x * w);
  out[6] = 2 * (x * z - y * w);
  out[7] = 2 * (y * z + x * w);
  out[8] = 1 - 2 * (x * x + y * y);
}

/** B^T R B for B's columns s_i e_{perm_i}. */
function permuted(r: Float64Array, perm: Int32Array, sign: Float64Array): Float64Array {
  for (let i = 0; i < 3; i++) {
    for (let k = 0; k < 3; k++) {
      permutedMat[3 * i + k] = sign[i]! * sign[k]! * r[3 * perm[i]! + perm[k]!]!;
    }
  }
  return permutedMat;
}

/** R = Rx(a) Ry(b) Rz(c). */
function decomposeXYZ(r: Float64Array, out: Float64Array): void {
  const s = Math.max(-1, Math.min(1, r[2]!));
  out[1] = asin(s);
  out[0] = atan2(-r[5]!, r[8]!);
  out[2] = atan2(-r[1]!, r[0]!);
}

/**
 * Rates of an X-Y-Z sequence from the angular velocity (wx, wy, wz) in its parent frame; leaves cos and sin of
 * the first two angles in `sincos` (cos a, sin a, cos b, sin b: the very doubles of libm's cos and sin).
 */
function ratesXYZ(ang: Float64Array, wx: number, wy: number, wz: number, out: Float64Array): void {
  sincosInto(ang[0]!, sincos, 0);
  sincosInto(ang[1]!, sincos, 2);
  const ca = sincos[0]!;
  const sa = sincos[1]!;
  let cb = sincos[2]!;
  const sb = sincos[3]!;
  if (Math.abs(cb) < MIN_COS) cb = cb < 0 ? -MIN_COS : MIN_COS;
  const c = (wz * ca - wy * sa) / cb;
  out[2] = c;
  out[1] = wy * ca + wz * sa;
  out[0] = wx - c * sb;
}
