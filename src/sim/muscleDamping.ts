// The muscles' force-velocity damping taken implicitly over the fixed step, as Rapier joint motors.
//
// A rigid tendon's tension reads its MTU's lengthening speed (the fiber's speed follows the path's), so a strong
// muscle on a light segment is a stiff damper: on opensim-core's one-leg Rajagopal model the soleus (7925 N,
// L_opt 4.4 cm, isometric force-velocity slope 5) at activation 0.5 damps the foot's turn about the ankle by
// about 90 N m s/rad on some 0.02 kg m^2, c dt / I near 10 at the 2 ms step, where an explicit (here one step
// late: the speed is the last step's length change) damper needs under 1. Linearised about the step's start,
// tension F + c (v' - v) with c = dF/dv (MuscleSet.speedSlopes) and v' = -r . u' (r the moment arms per unit
// speed, u' the speeds at the step's end), the generalized forces are the step's explicit ones plus
// -D (u' - u), D = sum over muscles of c r r^T: a linearly implicit Euler step of the damping. Rapier's joint
// motors solve a damper about one engine axis implicitly with everything else in the step (a velocity motor:
// ForceBased, damping c_axis, target the axis's speed at the start), but only about each joint's own axes, so
// D's coupling across coordinates (a biarticular muscle's) cannot be given to them; each coordinate gets the
// diagonal majorant d_i = sum_m c_m |r_mi| sum_j |r_mj| >= D (in the order of symmetric matrices), so the part
// left out, d - D, is positive semidefinite and the step's velocity map (M + dt d)^-1 (M + dt (d - D)) has its
// eigenvalues in [0, 1] at any step: no damper of any strength overshoots. At a steady state (u' = u) the motors
// do nothing, so they leave the equilibria alone.
// Single-axis engine joints carry it (revolute, screw, prismatic: the coordinate's speed u moves the engine
// axis at sigma u, so the motor's damping is d / sigma^2); other joints' coordinates (ball, universal, planar)
// keep their damping explicit.
import type RAPIER from '@dimforge/rapier3d-compat';
import { jointRatesInto } from '../model/kinematics/joint.ts';
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../model/kinematics/layout.ts';
import { quatToMatrix } from '../model/math/quat.ts';
import type { MultibodyDescription } from '../model/multibody/description.ts';
import type { JointForces } from '../model/path/jointForces.ts';
import type { MuscleGeometry } from '../model/ragdoll/muscleGeometry.ts';
import type { Rapier } from './rapier.ts';

/** One engine joint that takes a motor (about or along its one free axis): its coordinate and kind. */
interface Motored {
  readonly joint: RAPIER.RevoluteImpulseJoint | RAPIER.PrismaticImpulseJoint;
  readonly coordinate: number;
  readonly engineJoint: number;
  readonly kind: 'revolute' | 'screw' | 'prismatic';
  /** Whether a motor is set now (so that a zero damping is sent once, not every step). */
  on: boolean;
}

export class MuscleDamping {
  private readonly motored: readonly Motored[];
  /** Per muscle: d(tension)/d(speed) (N s/m) and the lengths and speeds the step read. */
  private readonly slopes: Float64Array;
  private readonly lastLengths: Float64Array;
  private readonly speeds: Float64Array;
  /** One muscle's unit tension, its wrenches, moving points' and joint generalized forces (moment arms). */
  private readonly unit: Float64Array;
  private readonly unitWrenches: Float64Array;
  private readonly unitMoving: Float64Array;
  private readonly arms: Float64Array;
  /** Per coordinate: the diagonal majorant of the damping (N m s/rad or N s/m). */
  private readonly diagonal: Float64Array;
  private readonly rates = new Float64Array(6);
  private readonly frame = new Float64Array(9);
  /** Whether a motored joint slides (its speed reads linear velocities: BodyIO.readLinear). */
  readonly readsLinear: boolean;
  /** Whether any muscle can be linearised (a rigid tendon) and any engine joint carries it. */
  readonly active: boolean;

  constructor(
    R: Rapier,
    joints: readonly (RAPIER.ImpulseJoint | null)[],
    private readonly description: MultibodyDescription,
    rigid: readonly boolean[],
    q: Float64Array,
    lengths: Float64Array,
  ) {
    const motored: Motored[] = [];
    description.joints.forEach((j, i) => {
      if (j.kind !== 'revolute' && j.kind !== 'screw' && j.kind !== 'prismatic') return;
      if (j.coordinate < 0 || description.held[j.coordinate]) return;
      motored.push({
        joint: joints[i] as RAPIER.RevoluteImpulseJoint,
        coordinate: j.coordinate,
        engineJoint: i,
        kind: j.kind,
        on: false,
      });
    });
    this.motored = motored;
    this.active = motored.length > 0 && rigid.includes(true);
    const nm = rigid.length;
    const nc = q.length;
    this.slopes = new Float64Array(nm);
    this.lastLengths = Float64Array.from(lengths);
    this.speeds = new Float64Array(nm);
    this.unit = new Float64Array(nm);
    this.unitWrenches = new Float64Array(WRENCH_STRIDE * description.bodies.length);
    this.unitMoving = new Float64Array(nc);
    this.arms = new Float64Array(nc);
    this.diagonal = new Float64Array(nc);
    this.readsLinear = motored.some((m) => m.kind === 'prismatic');
    if (this.active) for (const m of motored) m.joint.configureMotorModel(R.MotorModel.ForceBased);
  }

  /**
   * After the muscles' step at `lengths` (MuscleSet.step): each linearised muscle's slope and moment arms at the
   * step's configuration (`poses`, `q`; the paths updated), the coordinates' damping, and the motors set for
   * the engine step to come.
   */
  apply(
    speedSlopes: (lengths: Float64Array, speeds: Float64Array, out: Float64Array) => void,
    geometry: MuscleGeometry,
    jointForces: JointForces,
    poses: Float64Array,
    velocities: Float64Array,
    q: Float64Array,
    lengths: Float64Array,
    dt: number,
  ): void {
    const nm = this.slopes.length;
    for (let m = 0; m < nm; m++) this.speeds[m] = (lengths[m]! - this.lastLengths[m]!) / dt;
    this.lastLengths.set(lengths);
    speedSlopes(lengths, this.speeds, this.slopes);
    const d = this.diagonal;
    d.fill(0);
    const arms = this.arms;
    const couplers = this.description.tree.couplers;
    for (let m = 0; m < nm; m++) {
      const c = this.slopes[m]!;
      // A tension that falls as the muscle lengthens faster would be negative damping: left explicit.
      if (!(c > 0)) continue;
      this.unit[m] = 1;
      this.unitWrenches.fill(0);
      geometry.applyTensions(this.unit, poses, this.unitWrenches, this.unitMoving);
      this.unit[m] = 0;
      arms.set(this.unitMoving);
      jointForces.addGeneralizedForces(poses, q, this.unitWrenches, arms);
      // A dependent coordinate's share goes to its independent one times scale f'(q) (carryFollowers' rule).
      for (let k = couplers.length - 1; k >= 0; k--) {
        const cp = couplers[k]!;
        const rate = cp.scale * cp.function.derivative(q[cp.independent]!);
        arms[cp.independent] = arms[cp.independent]! + rate * arms[cp.dependent]!;
        arms[cp.dependent] = 0;
      }
      let sum = 0;
      for (let i = 0; i < arms.length; i++) sum += Math.abs(arms[i]!);
      for (let i = 0; i < arms.length; i++) d[i] = d[i]! + c * Math.abs(arms[i]!) * sum;
    }
    this.setMotors(q, poses, velocities);
  }

  /**
   * Each motored joint's damping and target: the coordinate's speed now, from the engine bodies' velocities
   * (the joint's relative turn or slide along its motion per unit speed w, u = (rel . w) / |w|^2). Not from the
   * coordinate's change over the last step: Rapier's poses are single precision, and a body creeping slower
   * than one unit in the last place a step reads as still there, so a motor holding that speed stopped it short
   * of its rest (measured: the CMC block on its RigidTendonMuscle 0.6 um off OpenSim's rest, 15 um with ten
   * times the damping).
   */
  private setMotors(q: Float64Array, poses: Float64Array, velocities: Float64Array): void {
    const r = this.rates;
    const f = this.frame;
    for (const m of this.motored) {
      const damping = this.diagonal[m.coordinate]!;
      if (!(damping > 0)) {
        if (m.on) m.joint.configureMotor(0, 0, 0, 0);
        m.on = false;
        continue;
      }
      const joint = this.description.joints[m.engineJoint]!;
      const tj = joint.motion;
      // The joint's motion per unit rate of its coordinate, in F (the parent's offset frame).
      jointRatesInto(tj, q, m.coordinate, r, 0);
      const o = m.kind === 'prismatic' ? 3 : 0;
      const w2 = r[o]! * r[o]! + r[o + 1]! * r[o + 1]! + r[o + 2]! * r[o + 2]!;
      if (!(w2 > 1e-18)) continue;
      // sigma: the engine axis's rate per unit coordinate speed (the turn's or slide's size, signed along x).
      let sigma = Math.sqrt(w2);
      if (m.kind !== 'screw' && tj.functions[joint.axis]!.derivative(q[m.coordinate]!) < 0) sigma = -sigma;
      // w in ground: R_parent R_offset w.
      offsetRotationInto(poses, joint.parent, tj.parentOffset.rotation, f);
      const ax = f[0]! * r[o]! + f[1]! * r[o + 1]! + f[2]! * r[o + 2]!;
      const ay = f[3]! * r[o]! + f[4]! * r[o + 1]! + f[5]! * r[o + 2]!;
      const az = f[6]! * r[o]! + f[7]! * r[o + 1]! + f[8]! * r[o + 2]!;
      const c = VELOCITY_STRIDE * joint.child;
      const p = VELOCITY_STRIDE * joint.parent;
      let rx: number;
      let ry: number;
      let rz: number;
      if (m.kind === 'prismatic') {
        // The child's origin against the parent's point there (no turn in a slide).
        rx = velocities[c]!;
        ry = velocities[c + 1]!;
        rz = velocities[c + 2]!;
        if (joint.parent >= 0) {
          const pc = POSE_STRIDE * joint.child;
          const pp = POSE_STRIDE * joint.parent;
          const dx = poses[pc]! - poses[pp]!;
          const dy = poses[pc + 1]! - poses[pp + 1]!;
          const dz = poses[pc + 2]! - poses[pp + 2]!;
          const wx = velocities[p + 3]!;
          const wy = velocities[p + 4]!;
          const wz = velocities[p + 5]!;
          rx -= velocities[p]! + wy * dz - wz * dy;
          ry -= velocities[p + 1]! + wz * dx - wx * dz;
          rz -= velocities[p + 2]! + wx * dy - wy * dx;
        }
      } else {
        rx = velocities[c + 3]!;
        ry = velocities[c + 4]!;
        rz = velocities[c + 5]!;
        if (joint.parent >= 0) {
          rx -= velocities[p + 3]!;
          ry -= velocities[p + 4]!;
          rz -= velocities[p + 5]!;
        }
      }
      const speed = (rx * ax + ry * ay + rz * az) / w2;
      m.joint.configureMotor(0, sigma * speed, 0, damping / (sigma * sigma));
      m.on = true;
    }
  }
}

/** The rotation of a body's pose (POSE_STRIDE; -1: ground, the identity) times an offset's, into out (9). */
function offsetRotationInto(
  poses: Float64Array,
  body: number,
  offset: readonly number[],
  out: Float64Array,
): void {
  const b = offsetScratch;
  if (body < 0) {
    for (let i = 0; i < 9; i++) out[i] = offset[i]!;
    return;
  }
  quatToMatrix(poses, POSE_STRIDE * body + 3, b, 0);
  for (let i = 0; i < 3; i++) {
    for (let j = 0; j < 3; j++) {
      out[3 * i + j] =
        b[3 * i]! * offset[j]! + b[3 * i + 1]! * offset[3 + j]! + b[3 * i + 2]! * offset[6 + j]!;
    }
  }
}

const offsetScratch = new Float64Array(9);
