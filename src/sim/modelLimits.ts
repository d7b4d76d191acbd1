// Clamped ranges of a model's multi-coordinate joints (the engine's universal and spherical joints, which
// Rapier's JS API cannot limit; its revolute and prismatic joints get Rapier's own limits, multibodyWorld.ts):
// past a bound, the ragdoll's limit torque (src/model/ragdoll/limits.ts, as its ball joints have it: a stiff
// spring and a damper ramped in over a transition, solved implicitly with the joint's mobility, never pulling
// the joint further out), here as a generalized force per unit rate of each clamped coordinate.
// The mobility G = J^T W J, W the two bodies' inverse inertia tensors about the joint centre (the parent's left
// out when it is ground or fixed), J the joint's angular motion per unit rate of each coordinate, in ground.
// OpenSim 4.6's forward dynamics holds no clamped range (description.ts); ModelSimulationOptions.limitClamped:
// false leaves these out too.

import { jointRatesInto } from '../model/kinematics/joint.ts';
import { POSE_STRIDE, VELOCITY_STRIDE } from '../model/kinematics/layout.ts';
import { cos } from '../model/math/libm.ts';
import { quatToMatrix } from '../model/math/quat.ts';
import { normalMatrix, offsetInGround, solveSquare } from '../model/multibody/coordinates.ts';
import type { MultibodyDescription } from '../model/multibody/description.ts';
import {
  gimbalWeight,
  implicitTorques,
  type LimitParams,
  limitDamping,
  overshoot,
  smoothStep,
} from '../model/ragdoll/limits.ts';
import { BALL_LIMIT } from '../model/ragdoll/spec.ts';
import type { AnyModel } from '../model/schema.ts';

interface LimitedJoint {
  /** The model joint (tree index). */
  readonly treeJoint: number;
  /** Its free rotation coordinates (tree indices), at most 3, in axis order. */
  readonly coordinates: readonly number[];
  readonly lo: Float64Array;
  readonly hi: Float64Array;
  /** Body indices (-1: ground); the parent's inertia is left out when it is ground or fixed. */
  readonly parent: number;
  /** The body whose engine body the joint hangs from (a welded parent's host), whose inertia the limit feels. */
  readonly engineParent: number;
  readonly parentMoves: boolean;
  readonly child: number;
  /** Three rotations, one coordinate each in axis order: the first and third lose meaning near gimbal lock. */
  readonly gimbal: boolean;
}

export class ModelLimits {
  private readonly k = new Float64Array(3);
  private readonly c = new Float64Array(3);
  private readonly f = new Float64Array(3);
  private readonly v = new Float64Array(3);
  private readonly g = new Float64Array(9);
  private readonly past = new Float64Array(3);
  private readonly tau = new Float64Array(3);
  // Scratch (no objects a step): the joint's frames and rates, the Jacobian, the least-squares rates.
  private readonly x = new Float64Array(X_SIZE);
  private readonly jac = new Float64Array(9);
  private readonly rel = new Float64Array(3);
  private readonly rhs = new Float64Array(3);
  private readonly normal = new Float64Array(9);
  private readonly rates = new Float64Array(3);
  private readonly rotation = new Float64Array(9);
  private readonly rotated = new Float64Array(9);
  private readonly inertia = new Float64Array(9);
  private readonly w = new Float64Array(9);
  private readonly wp = new Float64Array(9);

  private constructor(
    private readonly description: MultibodyDescription,
    private readonly joints: readonly LimitedJoint[],
    private readonly dt: number,
    private readonly params: LimitParams,
  ) {}

  /** The limits of a description's universal and spherical joints with a clamped coordinate; null if none. */
  static of(description: MultibodyDescription, model: AnyModel, dt: number): ModelLimits | null {
    const tree = description.tree;
    const joints: LimitedJoint[] = [];
    for (const e of description.joints) {
      if (e.kind !== 'universal' && e.kind !== 'spherical') continue;
      const j = tree.joints[e.treeJoint]!;
      const coordinates: number[] = [];
      for (let i = 0; i < 3; i++) {
        const c = j.coordinates[i]!;
        if (c >= 0 && !description.held[c] && !coordinates.includes(c)) coordinates.push(c);
      }
      if (!coordinates.some((c) => model.coordinates[c]!.clamped)) continue;
      const range = (c: number, side: 0 | 1) => {
        const coordinate = model.coordinates[c]!;
        if (!coordinate.clamped) return side === 0 ? Number.NEGATIVE_INFINITY : Number.POSITIVE_INFINITY;
        return coordinate.range[side];
      };
      joints.push({
        treeJoint: e.treeJoint,
        coordinates,
        lo: Float64Array.from(coordinates, (c) => range(c, 0)),
        hi: Float64Array.from(coordinates, (c) => range(c, 1)),
        parent: e.parent,
        engineParent: e.engineParent,
        parentMoves: e.engineParent >= 0 && !description.bodies[e.engineParent]!.fixed,
        child: e.child,
        gimbal: coordinates.length === 3 && [0, 1, 2].every((i) => j.coordinates[i] === coordinates[i]),
      });
    }
    if (joints.length === 0) return null;
    const limits = new ModelLimits(description, joints, dt, BALL_LIMIT);
    limits.prime();
    return limits;
  }

  /**
   * Runs add with every limit acting, on a scratch state past each bound (both sides, both ways of moving), and
   * drops what it adds (add keeps nothing between calls): so V8's type feedback covers the code that runs only
   * where a limit acts before the step's calls, none of which reach it until a limit first acts, get add
   * optimized. Optimized without that feedback, add deoptimized the first time a limit acted (subject_walk_scaled
   * near 5.8 s, then slower until optimized again, about 45 ms of compiling on these cores).
   */
  private prime(): void {
    const d = this.description;
    const n = d.bodies.length;
    const q = Float64Array.from(d.initial);
    const poses = new Float64Array(POSE_STRIDE * n);
    for (let b = 0; b < n; b++) poses[POSE_STRIDE * b + 6] = 1;
    const velocities = new Float64Array(VELOCITY_STRIDE * n);
    const byRate = new Float64Array(q.length);
    for (let call = 0; call < PRIME_CALLS; call++) {
      const side = call % 2;
      for (const lj of this.joints) {
        lj.coordinates.forEach((c, a) => {
          const bound = side === 0 ? lj.lo[a]! : lj.hi[a]!;
          if (Number.isFinite(bound)) q[c] = bound + (side === 0 ? -0.1 : 0.1);
        });
      }
      const w = (call & 2) === 0 ? 0.3 : -0.3;
      for (let b = 0; b < n; b++)
        for (let k = 3; k < 6; k++) velocities[VELOCITY_STRIDE * b + k] = w * (k - 2);
      this.add(q, poses, velocities, byRate);
    }
  }

  /**
   * Adds every acting limit's generalized force (per unit rate of its coordinate) to `byRate`, for the state of
   * q (tree order), the body poses and their angular velocities (POSE_STRIDE, VELOCITY_STRIDE a body, ground).
   */
  add(q: Float64Array, poses: Float64Array, velocities: Float64Array, byRate: Float64Array): void {
    const { k, c, f, v, g, past, tau, x, jac, rel, rhs, w, wp } = this;
    const p = this.params;
    for (const lj of this.joints) {
      const n = lj.coordinates.length;
      let any = false;
      for (let a = 0; a < n; a++) {
        past[a] = overshoot(q[lj.coordinates[a]!]!, lj.lo[a]!, lj.hi[a]!);
        if (past[a] !== 0) any = true;
      }
      if (!any) continue;
      const j = this.description.tree.joints[lj.treeJoint]!;
      // The frames as compose(poseOf(...), offset) makes them (offsetInGround: the same operations).
      offsetInGround(poses, lj.parent, j.parentOffset, x, X_F);
      offsetInGround(poses, lj.child, j.childOffset, x, X_C);
      // The joint's angular motion per unit rate of each coordinate, in ground (3 x n, row-major).
      for (let a = 0; a < n; a++) {
        jointRatesInto(j, q, lj.coordinates[a]!, x, X_RATES);
        const ax = x[X_RATES]!;
        const ay = x[X_RATES + 1]!;
        const az = x[X_RATES + 2]!;
        // m3.apply(frameF.rotation, angular).
        jac[a] = x[X_F]! * ax + x[X_F + 1]! * ay + x[X_F + 2]! * az;
        jac[n + a] = x[X_F + 3]! * ax + x[X_F + 4]! * ay + x[X_F + 5]! * az;
        jac[2 * n + a] = x[X_F + 6]! * ax + x[X_F + 7]! * ay + x[X_F + 8]! * az;
      }
      // The coordinates' rates from the bodies' relative angular velocity (least squares: J qdot = w).
      const vc = VELOCITY_STRIDE * lj.child;
      const vp = VELOCITY_STRIDE * lj.parent;
      for (let r = 0; r < 3; r++) {
        rel[r] = velocities[vc + 3 + r]! - (lj.parent < 0 ? 0 : velocities[vp + 3 + r]!);
      }
      rhs.fill(0);
      for (let a = 0; a < n; a++) for (let r = 0; r < 3; r++) rhs[a] = rhs[a]! + jac[r * n + a]! * rel[r]!;
      const rates = solveSquare(normalMatrix(jac, 3, n, this.normal), rhs, n, this.rates);
      // W: inverse inertia about the joint centre, in ground, of the child (and a moving parent).
      const cx = x[X_C + 9]!;
      const cy = x[X_C + 10]!;
      const cz = x[X_C + 11]!;
      this.inertiaAbout(lj.child, poses, cx, cy, cz);
      inverse3(this.inertia, w);
      if (lj.parentMoves) {
        this.inertiaAbout(lj.engineParent, poses, cx, cy, cz);
        inverse3(this.inertia, wp);
        for (let i = 0; i < 9; i++) w[i] = w[i]! + wp[i]!;
      }
      g.fill(0);
      for (let a = 0; a < n; a++) {
        for (let b = 0; b < n; b++) {
          let s = 0;
          for (let r = 0; r < 3; r++)
            for (let m = 0; m < 3; m++) s += jac[r * n + a]! * w[3 * r + m]! * jac[m * n + b]!;
          g[3 * a + b] = s;
        }
      }
      k.fill(0);
      c.fill(0);
      f.fill(0);
      v.fill(0);
      for (let a = 0; a < n; a++) {
        const x = past[a]!;
        v[a] = rates[a]!;
        if (x === 0) continue;
        const ramp = smoothStep(Math.abs(x) / p.transition);
        k[a] = ramp * p.stiffness;
        f[a] = ramp * p.stiffness * x;
        // Damping against motion further out only, critical for the coordinate's own inertia 1 / G_aa.
        if (x * v[a]! > 0) c[a] = ramp * limitDamping(p, 1 / g[4 * a]!);
      }
      if (n === 1) implicitTorques(1, k, c, f, v, 0, g, 0, this.dt, tau);
      else implicitTorques(3, k, c, f, v, 0, g, 0, this.dt, tau);
      if (lj.gimbal) {
        // Near gimbal lock the first and third coordinates are ill-defined: no torque on them there.
        const weight = gimbalWeight(cos(j.functions[1]!.value(q[lj.coordinates[1]!]!)));
        tau[0] = weight * tau[0]!;
        tau[2] = weight * tau[2]!;
      }
      for (let a = 0; a < n; a++) {
        let t = tau[a]!;
        // A limit never pulls a joint further out (its damper may not hold a joint leaving the limit).
        if (past[a]! > 0) t = Math.min(t, 0);
        else if (past[a]! < 0) t = Math.max(t, 0);
        else t = 0;
        const i = lj.coordinates[a]!;
        if (t !== 0) byRate[i] = byRate[i]! + t;
      }
    }
  }

  /**
   * Body b's inertia tensor about point (px, py, pz) (ground), in ground axes, into this.inertia: R I R^T
   * (m3.multiply, m3.transpose) plus the parallel-axis shift, with the operations of mat3.ts and transform.ts.
   */
  private inertiaAbout(b: number, poses: Float64Array, px: number, py: number, pz: number): void {
    const mass = this.description.bodies[b]!.mass;
    const r = this.rotation;
    const k = POSE_STRIDE * b;
    quatToMatrix(poses, k + 3, r, 0);
    const rotated = this.rotated;
    const inertia = this.inertia;
    for (let row = 0; row < 3; row++) {
      for (let col = 0; col < 3; col++) {
        rotated[3 * row + col] =
          r[3 * row]! * mass.inertia[col]! +
          r[3 * row + 1]! * mass.inertia[3 + col]! +
          r[3 * row + 2]! * mass.inertia[6 + col]!;
      }
    }
    // (R I) R^T: row `row` of R I against row `col` of R.
    for (let row = 0; row < 3; row++) {
      for (let col = 0; col < 3; col++) {
        inertia[3 * row + col] =
          rotated[3 * row]! * r[3 * col]! +
          rotated[3 * row + 1]! * r[3 * col + 1]! +
          rotated[3 * row + 2]! * r[3 * col + 2]!;
      }
    }
    // transformPoint(pose, com): R com + origin.
    const com = mass.com;
    const comX = r[0]! * com.x + r[1]! * com.y + r[2]! * com.z + poses[k]!;
    const comY = r[3]! * com.x + r[4]! * com.y + r[5]! * com.z + poses[k + 1]!;
    const comZ = r[6]! * com.x + r[7]! * com.y + r[8]! * com.z + poses[k + 2]!;
    const dx = comX - px;
    const dy = comY - py;
    const dz = comZ - pz;
    const d2 = dx * dx + dy * dy + dz * dz;
    const m = mass.mass;
    inertia[0] = inertia[0]! + m * (d2 - dx * dx);
    inertia[1] = inertia[1]! + -m * dx * dy;
    inertia[2] = inertia[2]! + -m * dx * dz;
    inertia[3] = inertia[3]! + -m * dy * dx;
    inertia[4] = inertia[4]! + m * (d2 - dy * dy);
    inertia[5] = inertia[5]! + -m * dy * dz;
    inertia[6] = inertia[6]! + -m * dz * dx;
    inertia[7] = inertia[7]! + -m * dz * dy;
    inertia[8] = inertia[8]! + m * (d2 - dz * dz);
  }
}

/** The inverse of a symmetric 3x3 tensor into out; zeros for a singular one (a point mass at the joint centre). */
function inverse3(m: Float64Array, out: Float64Array): void {
  const a = m[0]!;
  const b = m[1]!;
  const c = m[2]!;
  const d = m[3]!;
  const e = m[4]!;
  const f = m[5]!;
  const g = m[6]!;
  const h = m[7]!;
  const i = m[8]!;
  const A = e * i - f * h;
  const B = -(d * i - f * g);
  const C = d * h - e * g;
  const det = a * A + b * B + c * C;
  if (!(det > 0)) {
    out.fill(0);
    return;
  }
  out[0] = A / det;
  out[1] = -(b * i - c * h) / det;
  out[2] = (b * f - c * e) / det;
  out[3] = B / det;
  out[4] = (a * i - c * g) / det;
  out[5] = -(a * f - c * d) / det;
  out[6] = C / det;
  out[7] = -(a * h - b * g) / det;
  out[8] = (a * e - b * d) / det;
}

/** prime's calls of add: past V8's count of calls before it keeps a function's type feedback (8). */
const PRIME_CALLS = 16;

/** Offsets into ModelLimits' scratch x: the parent's and child's offset frames (rotation, translation), rates. */
const X_F = 0;
const X_C = 12;
const X_RATES = 24;
const X_SIZE = 30;
