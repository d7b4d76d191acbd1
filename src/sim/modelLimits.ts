// Clamped ranges of a model's multi-coordinate joints (the engine's universal and spherical joints, which
// Rapier's JS API cannot limit; its revolute and prismatic joints get Rapier's own limits, multibodyWorld.ts):
// past a bound, the ragdoll's limit torque (src/model/ragdoll/limits.ts, as its ball joints have it: a stiff
// spring and a damper ramped in over a transition, solved implicitly with the joint's mobility, never pulling
// the joint further out), here as a generalized force per unit rate of each clamped coordinate.
// The mobility G = J^T W J, W the two bodies' inverse inertia tensors about the joint centre (the parent's left
// out when it is ground or fixed), J the joint's angular motion per unit rate of each coordinate, in ground.
// OpenSim 4.6's forward dynamics holds no clamped range (description.ts); ModelSimulationOptions.limitClamped:
// false leaves these out too.

import { jointRates } from '../model/kinematics/joint.ts';
import { VELOCITY_STRIDE } from '../model/kinematics/layout.ts';
import { cos } from '../model/math/libm.ts';
import type { Mat3 } from '../model/math/mat3.ts';
import * as m3 from '../model/math/mat3.ts';
import { compose, IDENTITY_TRANSFORM, type Transform, transformPoint } from '../model/math/transform.ts';
import type { Vec3 } from '../model/math/vec3.ts';
import { normalMatrix, poseOf, solveSquare } from '../model/multibody/coordinates.ts';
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
        parentMoves: e.parent >= 0 && !description.bodies[e.parent]!.fixed,
        child: e.child,
        gimbal: coordinates.length === 3 && [0, 1, 2].every((i) => j.coordinates[i] === coordinates[i]),
      });
    }
    return joints.length === 0 ? null : new ModelLimits(description, joints, dt, BALL_LIMIT);
  }

  /**
   * Adds every acting limit's generalized force (per unit rate of its coordinate) to `byRate`, for the state of
   * q (tree order), the body poses and their angular velocities (POSE_STRIDE, VELOCITY_STRIDE a body, ground).
   */
  add(q: Float64Array, poses: Float64Array, velocities: Float64Array, byRate: Float64Array): void {
    const { k, c, f, v, g, past, tau } = this;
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
      const frameF = compose(lj.parent < 0 ? IDENTITY_TRANSFORM : poseOf(poses, lj.parent), j.parentOffset);
      const childPose = poseOf(poses, lj.child);
      const centre = compose(childPose, j.childOffset).translation;
      // The joint's angular motion per unit rate of each coordinate, in ground (3 x n, row-major).
      const jac = new Float64Array(3 * n);
      for (let a = 0; a < n; a++) {
        const w = m3.apply(frameF.rotation, jointRates(j, q, lj.coordinates[a]!).angular);
        jac[a] = w.x;
        jac[n + a] = w.y;
        jac[2 * n + a] = w.z;
      }
      // The coordinates' rates from the bodies' relative angular velocity (least squares: J qdot = w).
      const vc = VELOCITY_STRIDE * lj.child;
      const vp = VELOCITY_STRIDE * lj.parent;
      const rel = new Float64Array(3);
      for (let r = 0; r < 3; r++) {
        rel[r] = velocities[vc + 3 + r]! - (lj.parent < 0 ? 0 : velocities[vp + 3 + r]!);
      }
      const rhs = new Float64Array(n);
      for (let a = 0; a < n; a++) for (let r = 0; r < 3; r++) rhs[a] = rhs[a]! + jac[r * n + a]! * rel[r]!;
      const rates = solveSquare(normalMatrix(jac, 3, n), rhs, n);
      // W: inverse inertia about the joint centre, in ground, of the child (and a moving parent).
      let w = inverse3(this.inertiaAbout(lj.child, childPose, centre));
      if (lj.parentMoves) {
        const wp = inverse3(this.inertiaAbout(lj.parent, poseOf(poses, lj.parent), centre));
        w = w.map((x, i) => x + wp[i]!) as unknown as Mat3;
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

  /** Body b's inertia tensor about point p (ground), in ground axes. */
  private inertiaAbout(b: number, pose: Transform, p: Vec3): Mat3 {
    const mass = this.description.bodies[b]!.mass;
    const r = pose.rotation;
    const inGround = m3.multiply(m3.multiply(r, mass.inertia), m3.transpose(r));
    const com = transformPoint(pose, mass.com);
    const dx = com.x - p.x;
    const dy = com.y - p.y;
    const dz = com.z - p.z;
    const d2 = dx * dx + dy * dy + dz * dz;
    const m = mass.mass;
    const shift = [
      m * (d2 - dx * dx),
      -m * dx * dy,
      -m * dx * dz,
      -m * dy * dx,
      m * (d2 - dy * dy),
      -m * dy * dz,
      -m * dz * dx,
      -m * dz * dy,
      m * (d2 - dz * dz),
    ];
    return inGround.map((x, i) => x + shift[i]!) as unknown as Mat3;
  }
}

/** The inverse of a symmetric 3x3 tensor; zeros for a singular one (a point mass at the joint centre). */
function inverse3(m: Mat3): Mat3 {
  const [a, b, c, d, e, f, g, h, i] = m;
  const A = e * i - f * h;
  const B = -(d * i - f * g);
  const C = d * h - e * g;
  const det = a * A + b * B + c * C;
  if (!(det > 0)) return [0, 0, 0, 0, 0, 0, 0, 0, 0];
  return [
    A / det,
    -(b * i - c * h) / det,
    (b * f - c * e) / det,
    B / det,
    (a * i - c * g) / det,
    -(a * f - c * d) / det,
    C / det,
    -(a * h - b * g) / det,
    (a * e - b * d) / det,
  ];
}
