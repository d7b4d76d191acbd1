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

import { jointRates, jointTransform } from '../kinematics/joint.ts';
import { POSE_STRIDE } from '../kinematics/layout.ts';
import { applyCouplers, type KinematicTree } from '../kinematics/tree.ts';
import { atan2 } from '../math/libm.ts';
import type { Mat3 } from '../math/mat3.ts';
import * as m3 from '../math/mat3.ts';
import { fromMat3, rotateInto, toMat3 } from '../math/quat.ts';
import { compose, IDENTITY_TRANSFORM, inverse, type Transform } from '../math/transform.ts';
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
    const parent = fit.parentBody < 0 ? IDENTITY_TRANSFORM : poseOf(poses, fit.parentBody);
    const child = poseOf(poses, fit.childBody);
    const measured = compose(inverse(compose(parent, j.parentOffset)), compose(child, j.childOffset));
    const q = this.q;
    const n = fit.coordinates.length;
    const rows = fit.translation ? 6 : 3;
    const jac = new Float64Array(rows * n);
    const r = new Float64Array(rows);
    for (let it = 0; it < MAX_ITERATIONS; it++) {
      const at = jointTransform(j, q);
      rotationVector(m3.multiply(measured.rotation, m3.transpose(at.rotation)), r);
      if (fit.translation) {
        r[3] = measured.translation.x - at.translation.x;
        r[4] = measured.translation.y - at.translation.y;
        r[5] = measured.translation.z - at.translation.z;
      }
      fit.coordinates.forEach((c, col) => {
        const { angular, linear } = jointRates(j, q, c);
        jac[col] = angular.x;
        jac[n + col] = angular.y;
        jac[2 * n + col] = angular.z;
        if (fit.translation) {
          jac[3 * n + col] = linear.x;
          jac[4 * n + col] = linear.y;
          jac[5 * n + col] = linear.z;
        }
      });
      const step = leastSquares(jac, r, rows, n);
      let largest = 0;
      fit.coordinates.forEach((c, col) => {
        q[c] = q[c]! + step[col]!;
        largest = Math.max(largest, Math.abs(step[col]!));
      });
      // The fit has no residual at the solution (the joint's own motion reproduces the pose it is fitted to,
      // rotation alone where the translation is the engine's), so Gauss-Newton converges quadratically: a step
      // below CONVERGED leaves an error of its square's order, far below TOLERANCE.
      if (largest < CONVERGED) break;
    }
  }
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
export function rotationVector(r: Mat3, out: Float64Array): void {
  const vx = (r[7] - r[5]) / 2;
  const vy = (r[2] - r[6]) / 2;
  const vz = (r[3] - r[1]) / 2;
  const s = Math.sqrt(vx * vx + vy * vy + vz * vz);
  const c = (r[0] + r[4] + r[8] - 1) / 2;
  const k = s < 1e-300 ? 1 : atan2(s, c) / s;
  out[0] = vx * k;
  out[1] = vy * k;
  out[2] = vz * k;
}

/** The least-squares solution of J x = r (J rows x n, row-major) through the normal equations. */
function leastSquares(jac: Float64Array, r: Float64Array, rows: number, n: number): Float64Array {
  const b = new Float64Array(n);
  for (let i = 0; i < n; i++) for (let k = 0; k < rows; k++) b[i] = b[i]! + jac[k * n + i]! * r[k]!;
  return solveSquare(normalMatrix(jac, rows, n), b, n);
}

/** J^T J of a rows x n Jacobian (row-major). */
export function normalMatrix(jac: Float64Array, rows: number, n: number): Float64Array {
  const a = new Float64Array(n * n);
  for (let i = 0; i < n; i++) {
    for (let m = 0; m < n; m++) {
      let s = 0;
      for (let k = 0; k < rows; k++) s += jac[k * n + i]! * jac[k * n + m]!;
      a[i * n + m] = s;
    }
  }
  return a;
}

/** x with a x = b (a n x n row-major, both overwritten): Gaussian elimination with partial pivoting, n <= 6. */
export function solveSquare(a: Float64Array, b: Float64Array, n: number): Float64Array {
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
  const x = new Float64Array(n);
  for (let row = n - 1; row >= 0; row--) {
    let s = b[row]!;
    for (let m = row + 1; m < n; m++) s -= a[row * n + m]! * x[m]!;
    const d = a[row * n + row]!;
    x[row] = Math.abs(d) < 1e-300 ? 0 : s / d;
  }
  return x;
}
