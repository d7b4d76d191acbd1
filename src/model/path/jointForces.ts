// Generalized forces on a kinematic tree simulated body for body, without allocating: the generalized forces of
// wrenches on its bodies (the work of a wrapped path's point forces per unit speed of each coordinate, from each
// body's subtree wrench and each joint's motion), and generalized forces put back as one wrench pair per joint
// (the least torque and force at M's origin doing their work along the joint's motions).
// The joints' motions are kinematics/joint.ts's jointRates and jointSpeedRates, the same operations in the same
// order (so the same doubles), with the per-axis rotations made once a step per joint rather than once per
// coordinate, and nothing allocated.

import { POSE_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import type { KinematicTree } from '../kinematics/tree.ts';
import { axisAngleInto } from '../math/mat3.ts';
import { quatToMatrix } from '../math/quat.ts';
import { normalize } from '../math/vec3.ts';
import { solveSquare } from '../multibody/coordinates.ts';

/** The most coordinates one joint takes (its six axes). */
const MAX_JOINT_COORDINATES = 6;

export class JointForces {
  private readonly tree: KinematicTree;
  /** Per joint: its child's and parent's body index (bodies of the pose arrays: tree index - 1; -1 ground). */
  private readonly child: Int32Array;
  private readonly parent: Int32Array;
  /** Per joint: the coordinates it moves, held ones left out (tree indices; offsets into `coordinates`). */
  private readonly coordinateStart: Int32Array;
  private readonly coordinates: Int32Array;
  /** Per joint: its offsets' rotations (9, row-major) and the child offset's translation (3). */
  private readonly parentRotation: Float64Array;
  private readonly childTranslation: Float64Array;
  /** Per joint, per rotation axis: the axis fromAxisAngle turns about (normalised once more, as it does). */
  private readonly turnAxes: Float64Array;
  /** Scratch: one joint's motions, per coordinate angular then linear (6 x n, row-major: jac[r * n + col]). */
  private readonly rateJac = new Float64Array(6 * MAX_JOINT_COORDINATES);
  private readonly speedJac = new Float64Array(6 * MAX_JOINT_COORDINATES);
  private readonly normal = new Float64Array(MAX_JOINT_COORDINATES * MAX_JOINT_COORDINATES);
  private readonly rhs = new Float64Array(MAX_JOINT_COORDINATES);
  private readonly solution = new Float64Array(MAX_JOINT_COORDINATES);
  private readonly wrench = new Float64Array(6);
  /** Scratch: the rotations before each rotation axis (3 x 9), one axis rotation, a body's rotation. */
  private readonly before = new Float64Array(27);
  private readonly turn = new Float64Array(9);
  private readonly bodyRotation = new Float64Array(9);
  private readonly frameF = new Float64Array(9);
  private readonly at = new Float64Array(3);
  /** Per body: the wrenches summed over its subtree, torque about ground's origin. */
  private readonly subtree: Float64Array;
  /**
   * What addGeneralizedForces placed and moved per joint (F's rotation, M's origin, the motions per unit speed),
   * kept with the inputs it saw: applyGeneralizedForces at the same q and poses (the next thing a step does)
   * takes them instead of computing them again, the same doubles.
   */
  private readonly keptFrame: Float64Array;
  private readonly keptAt: Float64Array;
  private readonly keptSpeedJac: Float64Array;
  private readonly keptStamp: Int32Array;
  private stamp = 0;
  private readonly keptQ: Float64Array;
  private keptPoses = new Float64Array(0);

  /** `held[c]`: coordinate c is held, so no generalized force acts along it. */
  constructor(tree: KinematicTree, held: ArrayLike<number | boolean>) {
    this.tree = tree;
    const joints = tree.joints;
    this.child = Int32Array.from(joints, (j) => tree.bodyIndex.get(j.child)! - 1);
    this.parent = Int32Array.from(joints, (j) => tree.bodyIndex.get(j.parent)! - 1);
    const lists = joints.map((j) => [...new Set(j.coordinates.filter((c) => c >= 0 && !held[c]))]);
    this.coordinateStart = new Int32Array(joints.length + 1);
    lists.forEach((cs, k) => {
      this.coordinateStart[k + 1] = this.coordinateStart[k]! + cs.length;
    });
    this.coordinates = Int32Array.from(lists.flat());
    this.parentRotation = new Float64Array(9 * joints.length);
    this.childTranslation = new Float64Array(3 * joints.length);
    this.turnAxes = new Float64Array(9 * joints.length);
    joints.forEach((j, k) => {
      this.parentRotation.set(j.parentOffset.rotation, 9 * k);
      const t = j.childOffset.translation;
      this.childTranslation.set([t.x, t.y, t.z], 3 * k);
      for (let i = 0; i < 3; i++) {
        const a = normalize(j.axes[i]!);
        this.turnAxes.set([a.x, a.y, a.z], 9 * k + 3 * i);
      }
    });
    this.subtree = new Float64Array(WRENCH_STRIDE * (tree.bodies.length - 1));
    this.keptFrame = new Float64Array(9 * joints.length);
    this.keptAt = new Float64Array(3 * joints.length);
    this.keptSpeedJac = new Float64Array(6 * MAX_JOINT_COORDINATES * joints.length);
    this.keptStamp = new Int32Array(joints.length);
    this.keptQ = new Float64Array(tree.coordinates.length).fill(Number.NaN);
  }

  /** The unheld coordinates joint k moves (tree indices), as a view. */
  jointCoordinates(k: number): Int32Array {
    return this.coordinates.subarray(this.coordinateStart[k]!, this.coordinateStart[k + 1]!);
  }

  /**
   * Adds to `out` (per tree coordinate) the generalized force per unit speed of the wrenches on the bodies
   * (`wrenches`: WRENCH_STRIDE per body of `poses`, force then torque about the body's origin, in ground): per
   * unheld coordinate, the power of every body's wrench in the motion a unit speed gives it, i.e. the subtree
   * wrench beyond the coordinate's joint (torque about M's origin) against the joint's motion (jointSpeedRates).
   */
  addGeneralizedForces(
    poses: Float64Array,
    q: ArrayLike<number>,
    wrenches: Float64Array,
    out: Float64Array,
  ): void {
    const sub = this.subtree;
    const nb = sub.length / WRENCH_STRIDE;
    this.keep(poses, q);
    const stamp = this.stamp;
    for (let b = 0; b < nb; b++) {
      const o = WRENCH_STRIDE * b;
      const p = POSE_STRIDE * b;
      const fx = wrenches[o]!;
      const fy = wrenches[o + 1]!;
      const fz = wrenches[o + 2]!;
      sub[o] = fx;
      sub[o + 1] = fy;
      sub[o + 2] = fz;
      sub[o + 3] = wrenches[o + 3]! + poses[p + 1]! * fz - poses[p + 2]! * fy;
      sub[o + 4] = wrenches[o + 4]! + poses[p + 2]! * fx - poses[p]! * fz;
      sub[o + 5] = wrenches[o + 5]! + poses[p]! * fy - poses[p + 1]! * fx;
    }
    // Joints come parent first: walked backwards, a body's subtree is complete before it joins its parent's.
    const nj = this.child.length;
    for (let k = nj - 1; k >= 0; k--) {
      const parent = this.parent[k]!;
      if (parent < 0) continue;
      const c = WRENCH_STRIDE * this.child[k]!;
      const p = WRENCH_STRIDE * parent;
      for (let i = 0; i < WRENCH_STRIDE; i++) sub[p + i] = sub[p + i]! + sub[c + i]!;
    }
    const jac = this.speedJac;
    const at = this.at;
    const r = this.frameF;
    for (let k = 0; k < nj; k++) {
      const n = this.coordinateStart[k + 1]! - this.coordinateStart[k]!;
      if (n === 0) continue;
      const o = WRENCH_STRIDE * this.child[k]!;
      const fx = sub[o]!;
      const fy = sub[o + 1]!;
      const fz = sub[o + 2]!;
      if (fx === 0 && fy === 0 && fz === 0 && sub[o + 3] === 0 && sub[o + 4] === 0 && sub[o + 5] === 0)
        continue;
      this.placeJoint(k, poses);
      // The subtree's torque about M's origin, then torque and force in F.
      const tx = sub[o + 3]! - (at[1]! * fz - at[2]! * fy);
      const ty = sub[o + 4]! - (at[2]! * fx - at[0]! * fz);
      const tz = sub[o + 5]! - (at[0]! * fy - at[1]! * fx);
      const tfx = r[0]! * tx + r[3]! * ty + r[6]! * tz;
      const tfy = r[1]! * tx + r[4]! * ty + r[7]! * tz;
      const tfz = r[2]! * tx + r[5]! * ty + r[8]! * tz;
      const ffx = r[0]! * fx + r[3]! * fy + r[6]! * fz;
      const ffy = r[1]! * fx + r[4]! * fy + r[7]! * fz;
      const ffz = r[2]! * fx + r[5]! * fy + r[8]! * fz;
      this.motions(k, q, jac, true);
      for (let i = 0; i < 9; i++) this.keptFrame[9 * k + i] = r[i]!;
      for (let i = 0; i < 3; i++) this.keptAt[3 * k + i] = at[i]!;
      const kj = 6 * MAX_JOINT_COORDINATES * k;
      for (let i = 0; i < 6 * n; i++) this.keptSpeedJac[kj + i] = jac[i]!;
      this.keptStamp[k] = stamp;
      const cs = this.coordinateStart[k]!;
      for (let col = 0; col < n; col++) {
        const c = this.coordinates[cs + col]!;
        out[c] =
          out[c]! +
          (jac[col]! * tfx +
            jac[n + col]! * tfy +
            jac[2 * n + col]! * tfz +
            jac[3 * n + col]! * ffx +
            jac[4 * n + col]! * ffy +
            jac[5 * n + col]! * ffz);
      }
    }
  }

  /**
   * Generalized forces (byRate: per unit coordinate rate; bySpeed: per unit speed, which differ for a Ball's or
   * Free's rotations) as one wrench pair per joint added to `wrenches` (WRENCH_STRIDE per body, torque about the
   * body's origin): on the child a torque T and a force F at M's origin, the opposite on the parent, with the
   * joint's motions J (in F) doing the work asked, J^T W = tau, the least W that does (W = J (J^T J)^-1 tau), so
   * a ball joint's three coordinates share one torque. Held coordinates' entries are dropped. Clears both.
   */
  applyGeneralizedForces(
    poses: Float64Array,
    q: ArrayLike<number>,
    byRate: Float64Array,
    bySpeed: Float64Array,
    wrenches: Float64Array,
  ): void {
    const nj = this.child.length;
    // this stamp's joints were placed and moved at these very inputs
    const kept = this.stillKept(poses, q) ? this.stamp : -1;
    for (let k = 0; k < nj; k++) {
      const start = this.coordinateStart[k]!;
      const n = this.coordinateStart[k + 1]! - start;
      let rate = false;
      let speed = false;
      for (let col = 0; col < n; col++) {
        const c = this.coordinates[start + col]!;
        if (byRate[c] !== 0) rate = true;
        if (bySpeed[c] !== 0) speed = true;
      }
      if (!rate && !speed) continue;
      const reuse = this.keptStamp[k] === kept;
      if (reuse) {
        for (let i = 0; i < 9; i++) this.frameF[i] = this.keptFrame[9 * k + i]!;
        for (let i = 0; i < 3; i++) this.at[i] = this.keptAt[3 * k + i]!;
      } else this.placeJoint(k, poses);
      // Rate-based and speed-based entries differ only for a Ball's or Free's rotations: solve each set apart.
      // per unit rate the motions are the per-speed ones but for a Ball's or Free's rotations
      const rateKept = reuse && !this.tree.joints[k]!.angularVelocitySpeeds;
      if (rate) this.solveWrench(k, q, byRate, this.rateJac, false, poses, wrenches, rateKept);
      if (speed) this.solveWrench(k, q, bySpeed, this.speedJac, true, poses, wrenches, reuse);
    }
    byRate.fill(0);
    bySpeed.fill(0);
  }

  private solveWrench(
    k: number,
    q: ArrayLike<number>,
    tau: Float64Array,
    jac: Float64Array,
    perSpeed: boolean,
    poses: Float64Array,
    wrenches: Float64Array,
    kept: boolean,
  ): void {
    const start = this.coordinateStart[k]!;
    const n = this.coordinateStart[k + 1]! - start;
    if (kept) {
      const kj = 6 * MAX_JOINT_COORDINATES * k;
      for (let i = 0; i < 6 * n; i++) jac[i] = this.keptSpeedJac[kj + i]!;
    } else this.motions(k, q, jac, perSpeed);
    const a = this.normal;
    for (let i = 0; i < n; i++) {
      for (let m = 0; m < n; m++) {
        let s = 0;
        for (let r = 0; r < 6; r++) s += jac[r * n + i]! * jac[r * n + m]!;
        a[i * n + m] = s;
      }
    }
    const b = this.rhs;
    for (let col = 0; col < n; col++) b[col] = tau[this.coordinates[start + col]!]!;
    const x = solveSquare(a, b, n, this.solution);
    const wf = this.wrench;
    for (let r = 0; r < 6; r++) {
      let s = 0;
      for (let col = 0; col < n; col++) s = s + jac[r * n + col]! * x[col]!;
      wf[r] = s;
    }
    this.addJointWrench(k, wf, poses, wrenches);
  }

  /** A new stamp for what addGeneralizedForces keeps, with the inputs it is kept for. */
  private keep(poses: Float64Array, q: ArrayLike<number>): void {
    this.stamp = (this.stamp + 1) | 0;
    if (this.keptPoses.length !== poses.length) this.keptPoses = new Float64Array(poses.length);
    this.keptPoses.set(poses);
    const kq = this.keptQ;
    for (let i = 0; i < kq.length; i++) kq[i] = q[i]!;
  }

  /** Whether q and poses are the kept ones, bit for bit. */
  private stillKept(poses: Float64Array, q: ArrayLike<number>): boolean {
    const kp = this.keptPoses;
    if (kp.length !== poses.length) return false;
    for (let i = 0; i < kp.length; i++) if (!Object.is(kp[i], poses[i])) return false;
    const kq = this.keptQ;
    for (let i = 0; i < kq.length; i++) if (!Object.is(kq[i], q[i])) return false;
    return true;
  }

  /** Joint k's F rotation in ground (frameF) and M's origin in ground (at), from the bodies' poses. */
  private placeJoint(k: number, poses: Float64Array): void {
    const parent = this.parent[k]!;
    const po = this.parentRotation;
    const r = this.frameF;
    if (parent < 0) for (let i = 0; i < 9; i++) r[i] = po[9 * k + i]!;
    else {
      const g = this.bodyRotation;
      quatToMatrix(poses, POSE_STRIDE * parent + 3, g, 0);
      for (let row = 0; row < 3; row++)
        for (let col = 0; col < 3; col++)
          r[3 * row + col] =
            g[3 * row]! * po[9 * k + col]! +
            g[3 * row + 1]! * po[9 * k + 3 + col]! +
            g[3 * row + 2]! * po[9 * k + 6 + col]!;
    }
    const child = this.child[k]!;
    const g = this.bodyRotation;
    const p = POSE_STRIDE * child;
    quatToMatrix(poses, p + 3, g, 0);
    const tx = this.childTranslation[3 * k]!;
    const ty = this.childTranslation[3 * k + 1]!;
    const tz = this.childTranslation[3 * k + 2]!;
    this.at[0] = g[0]! * tx + g[1]! * ty + g[2]! * tz + poses[p]!;
    this.at[1] = g[3]! * tx + g[4]! * ty + g[5]! * tz + poses[p + 1]!;
    this.at[2] = g[6]! * tx + g[7]! * ty + g[8]! * tz + poses[p + 2]!;
  }

  /** A wrench in joint k's F frame (torque, force at M's origin) on its child, and its opposite on its parent. */
  private addJointWrench(k: number, wf: Float64Array, poses: Float64Array, out: Float64Array): void {
    const r = this.frameF;
    const tx = r[0]! * wf[0]! + r[1]! * wf[1]! + r[2]! * wf[2]!;
    const ty = r[3]! * wf[0]! + r[4]! * wf[1]! + r[5]! * wf[2]!;
    const tz = r[6]! * wf[0]! + r[7]! * wf[1]! + r[8]! * wf[2]!;
    const fx = r[0]! * wf[3]! + r[1]! * wf[4]! + r[2]! * wf[5]!;
    const fy = r[3]! * wf[3]! + r[4]! * wf[4]! + r[5]! * wf[5]!;
    const fz = r[6]! * wf[3]! + r[7]! * wf[4]! + r[8]! * wf[5]!;
    const at = this.at;
    for (let side = 0; side < 2; side++) {
      const b = side === 0 ? this.child[k]! : this.parent[k]!;
      if (b < 0) continue;
      const sign = side === 0 ? 1 : -1;
      // The force acts at M's origin: its torque about the body's origin adds to T.
      const o = POSE_STRIDE * b;
      const rx = at[0]! - poses[o]!;
      const ry = at[1]! - poses[o + 1]!;
      const rz = at[2]! - poses[o + 2]!;
      const w = WRENCH_STRIDE * b;
      out[w] = out[w]! + sign * fx;
      out[w + 1] = out[w + 1]! + sign * fy;
      out[w + 2] = out[w + 2]! + sign * fz;
      out[w + 3] = out[w + 3]! + sign * (tx + ry * fz - rz * fy);
      out[w + 4] = out[w + 4]! + sign * (ty + rz * fx - rx * fz);
      out[w + 5] = out[w + 5]! + sign * (tz + rx * fy - ry * fx);
    }
  }

  /**
   * Joint k's motions in F per unit rate (perSpeed false: jointRates) or speed (jointSpeedRates) of each of its
   * unheld coordinates into jac (6 x n): the same operations as joint.ts, so the same doubles.
   */
  motions(k: number, q: ArrayLike<number>, jac: Float64Array, perSpeed: boolean): void {
    const j = this.tree.joints[k]!;
    const start = this.coordinateStart[k]!;
    const n = this.coordinateStart[k + 1]! - start;
    // The rotations before each rotation axis: before[0] = I, before[i + 1] = before[i] * R(axis i, f_i(q)).
    const before = this.before;
    const turn = this.turn;
    const ta = this.turnAxes;
    for (let i = 0; i < 9; i++) before[i] = i % 4 === 0 ? 1 : 0;
    for (let i = 0; i < 2; i++) {
      const c = j.coordinates[i]!;
      const angle = j.functions[i]!.value(c < 0 ? 0 : q[c]!);
      axisAngleInto(ta[9 * k + 3 * i]!, ta[9 * k + 3 * i + 1]!, ta[9 * k + 3 * i + 2]!, angle, turn, 0);
      const o = 9 * i;
      for (let row = 0; row < 3; row++)
        for (let col = 0; col < 3; col++)
          before[o + 9 + 3 * row + col] =
            before[o + 3 * row]! * turn[col]! +
            before[o + 3 * row + 1]! * turn[3 + col]! +
            before[o + 3 * row + 2]! * turn[6 + col]!;
    }
    for (let col = 0; col < n; col++) {
      const c = this.coordinates[start + col]!;
      let wx = 0;
      let wy = 0;
      let wz = 0;
      let vx = 0;
      let vy = 0;
      let vz = 0;
      let own = -1;
      if (perSpeed && j.angularVelocitySpeeds)
        for (let i = 0; i < 3; i++)
          if (j.coordinates[i] === c) {
            own = i;
            break;
          }
      if (own >= 0) {
        const a = j.axes[own]!;
        wx = a.x;
        wy = a.y;
        wz = a.z;
      } else {
        for (let i = 0; i < 3; i++) {
          const rate = j.coordinates[i] === c ? j.functions[i]!.derivative(q[c]!) : 0;
          if (rate === 0) continue;
          const a = j.axes[i]!;
          const o = 9 * i;
          // addScaled(angular, apply(before, axis), rate), as jointRates sums it.
          wx = wx + (before[o]! * a.x + before[o + 1]! * a.y + before[o + 2]! * a.z) * rate;
          wy = wy + (before[o + 3]! * a.x + before[o + 4]! * a.y + before[o + 5]! * a.z) * rate;
          wz = wz + (before[o + 6]! * a.x + before[o + 7]! * a.y + before[o + 8]! * a.z) * rate;
        }
        for (let i = 3; i < 6; i++) {
          const rate = j.coordinates[i] === c ? j.functions[i]!.derivative(q[c]!) : 0;
          const a = j.axes[i]!;
          vx = vx + a.x * rate;
          vy = vy + a.y * rate;
          vz = vz + a.z * rate;
        }
      }
      jac[col] = wx;
      jac[n + col] = wy;
      jac[2 * n + col] = wz;
      jac[3 * n + col] = vx;
      jac[4 * n + col] = vy;
      jac[5 * n + col] = vz;
    }
  }
}
