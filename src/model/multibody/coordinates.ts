// Every model coordinate read back from the body poses (the general form of ragdoll/jointState.ts): per joint,
// the child's M frame in the parent's F frame, X_FM = (X_G,parent X_parent,F)^-1 X_G,child X_child,M, and the
// joint's free coordinates that reproduce it through the joint's own SpatialTransform (kinematics/joint.ts),
// by Gauss-Newton from the last values (one or two iterations a step: the bodies moved a little). The
// rotation's residual is the rotation vector of R_meas R(q)^T, the translation's is p_meas - p(q), and the
// Jacobian's columns are the joint's motion per unit rate of each coordinate (jointRates). A joint whose
// translations all follow coordinates that also turn it (a knee) is fitted on its rotation alone: its
// translation is where the engine's joint keeps it (the instantaneous-centre hinge), and its angle is the
// rotation's. A joint the engine holds to one axis (revolute, prismatic) is read directly instead: theta is the
// turn about (or the shift along) x between its two engine frames, and q solves f(q) = theta by Newton from the
// last value (one division for a linear function). Held coordinates keep their initial values; dependent ones
// (CoordinateCouplerConstraint) follow their independent coordinates, read first.

import { POSE_STRIDE } from '../kinematics/layout.ts';
import { applyCouplers, type KinematicTree } from '../kinematics/tree.ts';
import { atan2 } from '../math/libm.ts';
import { axisAngleInto, type Mat3, multiplyInto } from '../math/mat3.ts';
import { fromMat3, quatToMatrix, rotateInto, toMat3 } from '../math/quat.ts';
import { IDENTITY_TRANSFORM, type Transform } from '../math/transform.ts';
import { normalize } from '../math/vec3.ts';
import type { MultibodyDescription, MultibodyJoint } from './description.ts';

const MAX_ITERATIONS = 8;
/** rad or m: a Gauss-Newton step below this ends the solve (double precision's reach on these sizes). */
const TOLERANCE = 1e-13;
/** rad or m: a Gauss-Newton step this small is the last one needed (its square is below TOLERANCE). */
const CONVERGED = 1e-7;

interface JointFit {
  readonly joint: number;
  /** Free coordinates (tree indices). */
  readonly coordinates: readonly number[];
  /** Fit the translation residual too. */
  readonly translation: boolean;
  readonly parentBody: number;
  readonly childBody: number;
  /** The engine joint holding it to one axis (revolute, prismatic), read directly; null: fitted. */
  readonly axial: MultibodyJoint | null;
  /** The axial joint's frames in their bodies: translation and quaternion (POSE_STRIDE each). */
  readonly frame1: Float64Array;
  readonly frame2: Float64Array;
  /** The rotation axes as fromAxisAngle turns about them (normalised once more, as it does): 3 x 3. */
  readonly turnAxes: Float64Array;
}

/** frame (translation, quaternion) of body b (-1: ground) in ground, into out[o..o+6]. */
function frameInGround(
  poses: Float64Array,
  b: number,
  frame: Float64Array,
  out: Float64Array,
  o: number,
): void {
  const fx = frame[3]!;
  const fy = frame[4]!;
  const fz = frame[5]!;
  const fw = frame[6]!;
  if (b < 0) {
    out.set(frame, o);
    return;
  }
  const k = POSE_STRIDE * b;
  const px = poses[k + 3]!;
  const py = poses[k + 4]!;
  const pz = poses[k + 5]!;
  const pw = poses[k + 6]!;
  rotateInto(px, py, pz, pw, frame[0]!, frame[1]!, frame[2]!, out, o);
  out[o] = out[o]! + poses[k]!;
  out[o + 1] = out[o + 1]! + poses[k + 1]!;
  out[o + 2] = out[o + 2]! + poses[k + 2]!;
  out[o + 3] = pw * fx + px * fw + py * fz - pz * fy;
  out[o + 4] = pw * fy - px * fz + py * fw + pz * fx;
  out[o + 5] = pw * fz + px * fy - py * fx + pz * fw;
  out[o + 6] = pw * fw - px * fx - py * fy - pz * fz;
}

function packFrame(t: Transform): Float64Array {
  const r = fromMat3(t.rotation);
  return Float64Array.of(t.translation.x, t.translation.y, t.translation.z, r.x, r.y, r.z, r.w);
}

const TWO_PI = 2 * Math.PI;

export class MultibodyCoordinates {
  /** Coordinate values, tree order. */
  readonly q: Float64Array;
  private readonly fits: readonly JointFit[];
  private readonly scratch = new Float64Array(17);
  /** Scratch of the fits (a joint has at most six coordinates): transforms (offsets W_*), J, r, J^T J, J^T r, x. */
  private readonly work = new Float64Array(W_SIZE);
  private readonly product = new Float64Array(9);
  private readonly jac = new Float64Array(36);
  private readonly residual = new Float64Array(6);
  private readonly normal = new Float64Array(36);
  private readonly rhs = new Float64Array(6);
  private readonly step = new Float64Array(6);

  constructor(private readonly description: MultibodyDescription) {
    const { tree, held } = description;
    this.q = Float64Array.from(description.initial);
    this.fits = tree.joints.flatMap((j, k) => {
      // Dependent coordinates follow their couplers (update), not the poses.
      const coordinates = [...new Set(j.coordinates.filter((c) => c >= 0 && !held[c] && !tree.dependent[c]))];
      if (coordinates.length === 0) return [];
      const turning = new Set(j.coordinates.slice(0, 3).filter((c) => c >= 0 && !held[c]));
      const translation = j.coordinates.slice(3).some((c) => c >= 0 && !held[c] && !turning.has(c));
      const engine = description.engineJoint[k]!;
      const made = engine < 0 ? null : description.joints[engine]!;
      const axial = made !== null && (made.kind === 'revolute' || made.kind === 'prismatic') ? made : null;
      return [
        {
          joint: k,
          coordinates,
          translation: translation || turning.size === 0,
          parentBody: tree.bodyIndex.get(j.parent)! - 1,
          childBody: tree.bodyIndex.get(j.child)! - 1,
          axial,
          frame1: packFrame(axial?.frame1 ?? IDENTITY_TRANSFORM),
          frame2: packFrame(axial?.frame2 ?? IDENTITY_TRANSFORM),
          turnAxes: Float64Array.from(
            j.axes.slice(0, 3).flatMap((a) => {
              const u = normalize(a);
              return [u.x, u.y, u.z];
            }),
          ),
        },
      ];
    });
  }

  get tree(): KinematicTree {
    return this.description.tree;
  }

  /** Reads every free coordinate from the bodies' poses (POSE_STRIDE a body, description.bodies order). */
  update(poses: Float64Array): void {
    for (const fit of this.fits) {
      if (fit.axial !== null) this.readAxial(fit, fit.axial, poses);
      else this.fitJoint(fit, poses);
    }
    applyCouplers(this.description.tree.couplers, this.q);
  }

  private readAxial(fit: JointFit, made: MultibodyJoint, poses: Float64Array): void {
    const j = this.description.tree.joints[fit.joint]!;
    const t = this.scratch;
    // The engine frames in ground: A = X_G,parent frame1, B = X_G,child frame2 (quaternions, allocation-free).
    frameInGround(poses, fit.parentBody, fit.frame1, t, 0);
    frameInGround(poses, fit.childBody, fit.frame2, t, 7);
    const ax = t[3]!;
    const ay = t[4]!;
    const az = t[5]!;
    const aw = t[6]!;
    const f = j.functions[made.axis]!;
    const c = made.coordinate;
    let theta: number;
    if (made.kind === 'revolute') {
      const bx = t[10]!;
      const by = t[11]!;
      const bz = t[12]!;
      const bw = t[13]!;
      // conj(A) B: a turn about x by theta (its x and w parts; y and z are the engine's joint error).
      const rx = aw * bx - ax * bw - ay * bz + az * by;
      const rw = aw * bw + ax * bx + ay * by + az * bz;
      theta = 2 * atan2(rx, rw);
      // The engine's angle is taken within a turn of the last theta (an angle may go past half a turn).
      const last = f.value(this.q[c]!);
      theta += TWO_PI * Math.round((last - theta) / TWO_PI);
    } else {
      rotateInto(-ax, -ay, -az, aw, t[7]! - t[0]!, t[8]! - t[1]!, t[9]! - t[2]!, t, 14);
      theta = t[14]!;
    }
    let q = this.q[c]!;
    for (let it = 0; it < MAX_ITERATIONS; it++) {
      const step = (f.value(q) - theta) / f.derivative(q);
      q -= step;
      if (!(Math.abs(step) >= TOLERANCE)) break;
    }
    this.q[c] = q;
  }

  private fitJoint(fit: JointFit, poses: Float64Array): void {
    const j = this.description.tree.joints[fit.joint]!;
    const w = this.work;
    // measured = (X_G,parent X_parent,F)^-1 X_G,child X_child,M: transform.ts's compose and inverse, written
    // out (the same operations in the same order, an absent parent as IDENTITY_TRANSFORM), into w.
    offsetInGround(poses, fit.parentBody, j.parentOffset, w, W_A);
    offsetInGround(poses, fit.childBody, j.childOffset, w, W_C);
    // inverse(A): rt = A^T, t = -(rt A.t).
    for (let row = 0; row < 3; row++)
      for (let col = 0; col < 3; col++) w[W_RT + 3 * row + col] = w[W_A + 3 * col + row]!;
    applyInto(w, W_RT, w[W_A + 9]!, w[W_A + 10]!, w[W_A + 11]!, w, W_T);
    w[W_T] = w[W_T]! * -1;
    w[W_T + 1] = w[W_T + 1]! * -1;
    w[W_T + 2] = w[W_T + 2]! * -1;
    // compose(inverse(A), C).
    multiplyInto(w, W_RT, w, W_C, w, W_MEAS);
    applyInto(w, W_RT, w[W_C + 9]!, w[W_C + 10]!, w[W_C + 11]!, w, W_MEAS + 9);
    w[W_MEAS + 9] = w[W_MEAS + 9]! + w[W_T]!;
    w[W_MEAS + 10] = w[W_MEAS + 10]! + w[W_T + 1]!;
    w[W_MEAS + 11] = w[W_MEAS + 11]! + w[W_T + 2]!;
    const q = this.q;
    const n = fit.coordinates.length;
    const rows = fit.translation ? 6 : 3;
    const jac = this.jac;
    const r = this.residual;
    const turn = fit.turnAxes;
    for (let it = 0; it < MAX_ITERATIONS; it++) {
      // jointTransform's rotation, keeping the rotations before each axis (jointRates' `before`): b_0 = I,
      // b_(i+1) = b_i R(axis i, f_i(q)); b_3 is R_FM.
      for (let i = 0; i < 9; i++) w[W_BEFORE + i] = i % 4 === 0 ? 1 : 0;
      for (let i = 0; i < 3; i++) {
        const c = j.coordinates[i]!;
        const angle = j.functions[i]!.value(c < 0 ? 0 : q[c]!);
        axisAngleInto(turn[3 * i]!, turn[3 * i + 1]!, turn[3 * i + 2]!, angle, w, W_TURN);
        multiplyInto(w, W_BEFORE + 9 * i, w, W_TURN, w, W_BEFORE + 9 * i + 9);
      }
      // rotationVector(measured R * R_FM^T).
      const at = W_BEFORE + 27;
      for (let row = 0; row < 3; row++)
        for (let col = 0; col < 3; col++)
          this.product[3 * row + col] =
            w[W_MEAS + 3 * row]! * w[at + 3 * col]! +
            w[W_MEAS + 3 * row + 1]! * w[at + 3 * col + 1]! +
            w[W_MEAS + 3 * row + 2]! * w[at + 3 * col + 2]!;
      rotationVector(this.product, r);
      if (fit.translation) {
        // jointTransform's translation: ZERO, then addScaled along each translation axis.
        let tx = 0;
        let ty = 0;
        let tz = 0;
        for (let i = 3; i < 6; i++) {
          const c = j.coordinates[i]!;
          const v = j.functions[i]!.value(c < 0 ? 0 : q[c]!);
          const a = j.axes[i]!;
          tx = tx + a.x * v;
          ty = ty + a.y * v;
          tz = tz + a.z * v;
        }
        r[3] = w[W_MEAS + 9]! - tx;
        r[4] = w[W_MEAS + 10]! - ty;
        r[5] = w[W_MEAS + 11]! - tz;
      }
      for (let col = 0; col < n; col++) {
        const c = fit.coordinates[col]!;
        // jointRates(j, q, c): the angular rate sums each driven rotation axis carried by the ones before it.
        let wx = 0;
        let wy = 0;
        let wz = 0;
        for (let i = 0; i < 3; i++) {
          const rate = j.coordinates[i] === c ? j.functions[i]!.derivative(q[c]!) : 0;
          if (rate === 0) continue;
          const a = j.axes[i]!;
          const o = W_BEFORE + 9 * i;
          wx = wx + (w[o]! * a.x + w[o + 1]! * a.y + w[o + 2]! * a.z) * rate;
          wy = wy + (w[o + 3]! * a.x + w[o + 4]! * a.y + w[o + 5]! * a.z) * rate;
          wz = wz + (w[o + 6]! * a.x + w[o + 7]! * a.y + w[o + 8]! * a.z) * rate;
        }
        jac[col] = wx;
        jac[n + col] = wy;
        jac[2 * n + col] = wz;
        if (fit.translation) {
          let vx = 0;
          let vy = 0;
          let vz = 0;
          for (let i = 3; i < 6; i++) {
            const rate = j.coordinates[i] === c ? j.functions[i]!.derivative(q[c]!) : 0;
            const a = j.axes[i]!;
            vx = vx + a.x * rate;
            vy = vy + a.y * rate;
            vz = vz + a.z * rate;
          }
          jac[3 * n + col] = vx;
          jac[4 * n + col] = vy;
          jac[5 * n + col] = vz;
        }
      }
      // The least-squares step through the normal equations: (J^T J) x = J^T r.
      const b = this.rhs;
      for (let i = 0; i < n; i++) {
        b[i] = 0;
        for (let k = 0; k < rows; k++) b[i] = b[i]! + jac[k * n + i]! * r[k]!;
      }
      const step = solveSquare(normalMatrix(jac, rows, n, this.normal), b, n, this.step);
      let largest = 0;
      for (let col = 0; col < n; col++) {
        const c = fit.coordinates[col]!;
        q[c] = q[c]! + step[col]!;
        largest = Math.max(largest, Math.abs(step[col]!));
      }
      // The fit has no residual at the solution (the joint's own motion reproduces the pose it is fitted to,
      // rotation alone where the translation is the engine's), so Gauss-Newton converges quadratically: a step
      // below CONVERGED leaves an error of its square's order, far below TOLERANCE.
      if (largest < CONVERGED) break;
    }
  }
}

/** Offsets into MultibodyCoordinates' fitting scratch: transforms as rotation (9, row-major) then translation. */
const W_A = 0;
const W_C = 12;
const W_RT = 24;
const W_T = 33;
const W_MEAS = 36;
const W_BEFORE = 48;
const W_TURN = 84;
const W_SIZE = 93;

/**
 * compose(poseOf(poses, b) or IDENTITY_TRANSFORM for b < 0, offset) into out[o..o+11]: the same operations as
 * transform.ts's compose of quat.ts's toMat3, without allocating.
 */
export function offsetInGround(
  poses: Float64Array,
  b: number,
  offset: Transform,
  out: Float64Array,
  o: number,
): void {
  // The body's rotation (identity for ground) and origin, in locals: out[o..o+8] is overwritten by the product.
  let p0 = 1;
  let p1 = 0;
  let p2 = 0;
  let p3 = 0;
  let p4 = 1;
  let p5 = 0;
  let p6 = 0;
  let p7 = 0;
  let p8 = 1;
  let px = 0;
  let py = 0;
  let pz = 0;
  if (b >= 0) {
    const k = POSE_STRIDE * b;
    quatToMatrix(poses, k + 3, out, o);
    p0 = out[o]!;
    p1 = out[o + 1]!;
    p2 = out[o + 2]!;
    p3 = out[o + 3]!;
    p4 = out[o + 4]!;
    p5 = out[o + 5]!;
    p6 = out[o + 6]!;
    p7 = out[o + 7]!;
    p8 = out[o + 8]!;
    px = poses[k]!;
    py = poses[k + 1]!;
    pz = poses[k + 2]!;
  }
  const f = offset.rotation;
  for (let c = 0; c < 3; c++) {
    const f0 = f[c]!;
    const f1 = f[3 + c]!;
    const f2 = f[6 + c]!;
    out[o + c] = p0 * f0 + p1 * f1 + p2 * f2;
    out[o + 3 + c] = p3 * f0 + p4 * f1 + p5 * f2;
    out[o + 6 + c] = p6 * f0 + p7 * f1 + p8 * f2;
  }
  const t = offset.translation;
  out[o + 9] = p0 * t.x + p1 * t.y + p2 * t.z + px;
  out[o + 10] = p3 * t.x + p4 * t.y + p5 * t.z + py;
  out[o + 11] = p6 * t.x + p7 * t.y + p8 * t.z + pz;
}

/** mat3.apply of m[mo..mo+8] to (x, y, z) into out[o..o+2]. */
function applyInto(
  m: Float64Array,
  mo: number,
  x: number,
  y: number,
  z: number,
  out: Float64Array,
  o: number,
): void {
  out[o] = m[mo]! * x + m[mo + 1]! * y + m[mo + 2]! * z;
  out[o + 1] = m[mo + 3]! * x + m[mo + 4]! * y + m[mo + 5]! * z;
  out[o + 2] = m[mo + 6]! * x + m[mo + 7]! * y + m[mo + 8]! * z;
}

/** Body b's frame in ground from a pose array (POSE_STRIDE a body). */
export function poseOf(poses: Float64Array, b: number): Transform {
  const k = POSE_STRIDE * b;
  return {
    rotation: toMat3({ x: poses[k + 3]!, y: poses[k + 4]!, z: poses[k + 5]!, w: poses[k + 6]! }),
    translation: { x: poses[k]!, y: poses[k + 1]!, z: poses[k + 2]! },
  };
}

/** The rotation vector (axis times angle) of a rotation matrix, into out[0..2]. */
export function rotationVector(r: Mat3 | Float64Array, out: Float64Array): void {
  const vx = (r[7]! - r[5]!) / 2;
  const vy = (r[2]! - r[6]!) / 2;
  const vz = (r[3]! - r[1]!) / 2;
  const s = Math.sqrt(vx * vx + vy * vy + vz * vz);
  const c = (r[0]! + r[4]! + r[8]! - 1) / 2;
  const k = s < 1e-300 ? 1 : atan2(s, c) / s;
  out[0] = vx * k;
  out[1] = vy * k;
  out[2] = vz * k;
}

/** J^T J of a rows x n Jacobian (row-major), into out (n x n; a new array by default). */
export function normalMatrix(
  jac: Float64Array,
  rows: number,
  n: number,
  a: Float64Array = new Float64Array(n * n),
): Float64Array {
  for (let i = 0; i < n; i++) {
    for (let m = 0; m < n; m++) {
      let s = 0;
      for (let k = 0; k < rows; k++) s += jac[k * n + i]! * jac[k * n + m]!;
      a[i * n + m] = s;
    }
  }
  return a;
}

/**
 * x with a x = b (a n x n row-major, both overwritten) into out (a new array by default; its contents are not
 * read): Gaussian elimination with partial pivoting, n <= 6.
 */
export function solveSquare(
  a: Float64Array,
  b: Float64Array,
  n: number,
  x: Float64Array = new Float64Array(n),
): Float64Array {
  for (let col = 0; col < n; col++) {
    let pivot = col;
    for (let row = col + 1; row < n; row++) {
      if (Math.abs(a[row * n + col]!) > Math.abs(a[pivot * n + col]!)) pivot = row;
    }
    if (pivot !== col) {
      for (let m = 0; m < n; m++) {
        const t = a[col * n + m]!;
        a[col * n + m] = a[pivot * n + m]!;
        a[pivot * n + m] = t;
      }
      const t = b[col]!;
      b[col] = b[pivot]!;
      b[pivot] = t;
    }
    const d = a[col * n + col]!;
    if (Math.abs(d) < 1e-300) continue;
    for (let row = col + 1; row < n; row++) {
      const f = a[row * n + col]! / d;
      if (f === 0) continue;
      for (let m = col; m < n; m++) a[row * n + m] = a[row * n + m]! - f * a[col * n + m]!;
      b[row] = b[row]! - f * b[col]!;
    }
  }
  for (let row = n - 1; row >= 0; row--) {
    let s = b[row]!;
    for (let m = row + 1; m < n; m++) s -= a[row * n + m]! * x[m]!;
    const d = a[row * n + row]!;
    x[row] = Math.abs(d) < 1e-300 ? 0 : s / d;
  }
  return x;
}
