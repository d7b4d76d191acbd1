// Standing on the ground with the pelvis free: what the feet must push and where, and the generalized forces
// that follow from it. The muscles cannot touch the pelvis, so the ground reaction is what holds and steers the
// body; this computes it quasi-statically (each tick, as if the body were at rest under the wanted accelerations)
// and adds the torques it asks of every joint between the feet and the pelvis to the gravity hold torques.
//
// Centre of mass (COM) c, its velocity v, height h above the soles, total mass M, gravity g:
//   a = w_c^2 (c_ref - c) - 2 zeta_c w_c v           horizontal COM acceleration wanted
//   p = c - a h / g + s  (x, z)                        the ground force's centre of pressure: the linear inverted
//                                                      pendulum's zero-moment point (Kajita et al. 2003), moved by
//                                                      s for the pelvis's roll (below)
// shared between the feet by where p lies between their sole centres (weight share s_f, per-foot centre of
// pressure p_f clamped to its sole, p' their weighted mean), and the force that pressure centre can give:
//   F = (M g (c - p' + s) / h, M g, ...z alike)        (an acceleration beyond the support is not asked for)
// Every controlled coordinate k whose joint turns foot f then holds
//   tau_k = hold_k - u_k . ((p_f - c_k) x s_f F)       (u_k, c_k: the joint axis and centre in ground)
// Pelvis roll: tau_p = J (w_p^2 e - 2 zeta_p w_p omega) about the COM (e: the pelvis's list error, J the body's
// inertia about its COM about ground x), given by moving p by tau_p / (M g) sideways, so that the ground force's
// moment about the COM is tau_p.
//
// On subtalar feet (SimulationOptions.subtalar) a supporting foot's subtalar is free as its ankle is: the feet
// roll, so the COM can come over one foot. There the reference lies on that foot's subtalar axis's vertical
// plane (comAlongFoot of the sole from the heel), where the body's weight asks no subtalar torque, and follows
// the foot as it rolls or slides. The shift there: while the COM goes over the support foot, both hip
// adductions and the waiting foot's subtalar are free (the pelvis, the legs and the ground make one loop in the
// frontal plane, which these held would lock), and the COM feedback gains an integral,
//   a += w_c^2 z / T_z,   dz/dt = c_ref - c   (x, z; clamped; on one leg only within COM_INTEGRAL_BAND)
// which takes out what the muscles' torques miss of the ground forces asked (measured: up to 3.7 cm of COM error)
// and stays on through the lift, so the wanted acceleration does not step there. The lift waits for the COM
// closer and slower than on one-body feet, and the supporting hip then holds the adduction the shift gave it
// (not the start pose's, which would take the pelvis back off the foot).
import { POSE_STRIDE, VELOCITY_STRIDE } from '../model/kinematics/layout.ts';
import { hypot2 } from '../model/math/libm.ts';
import { transformPoint } from '../model/math/transform.ts';
import type { Vec3 } from '../model/math/vec3.ts';
import { soleOf } from '../model/ragdoll/colliders.ts';
import { posesAt, type RagdollSpec } from '../model/ragdoll/spec.ts';
import { LIFT_HEIGHT } from '../model/ragdoll/standing.ts';
import type { Model } from '../model/schema.ts';
import type { Plant } from './plant.ts';
import type { RagdollStatics } from './ragdollStatics.ts';

export interface StanceGains {
  /** COM feedback natural frequency w_c, rad/s, and damping ratio zeta_c. */
  readonly comFrequency: number;
  readonly comDamping: number;
  /** Pelvis roll feedback natural frequency w_p, rad/s, and damping ratio zeta_p. */
  readonly pelvisFrequency: number;
  readonly pelvisDamping: number;
  /** The centre of pressure is kept this far inside each sole's edge, m. */
  readonly copMargin: number;
  /** Where the COM is held over the feet: this fraction of the sole from heel to toe. */
  readonly comAlongFoot: number;
}

// Chosen by standing runs (scripts/bench-stance.ts), not from literature: w_c near the inverted pendulum's own
// sqrt(g / h) ~ 3.3 rad/s.
export const DEFAULT_STANCE_GAINS: StanceGains = Object.freeze({
  comFrequency: 4,
  comDamping: 1,
  pelvisFrequency: 4,
  pelvisDamping: 1,
  copMargin: 0.01,
  // Quiet standing puts the COM a few centimetres ahead of the ankles (Winter 1995, Gait Posture 3:193).
  comAlongFoot: 0.4,
});

/** One foot: its ragdoll body and its sole, a rectangle in the body's frame. */
interface Foot {
  readonly body: number;
  /** Sole in the body frame: heel-to-toe x range, y of the sole, z half-width around zc. */
  readonly x0: number;
  readonly x1: number;
  readonly y: number;
  readonly zc: number;
  readonly halfWidth: number;
  /** Controlled coordinates (statics order) whose joint turns this foot. */
  readonly coordinates: Int32Array;
  /** The hip, knee and ankle coordinates of this foot's leg (statics order), and its ankle's. */
  readonly leg: Int32Array;
  readonly ankle: number;
  /** Its subtalar coordinate (statics order), -1 where the ragdoll has none. */
  readonly subtalar: number;
  /** The ankle's centre: the shank body (spec index) and the point in its frame (the ankle joint's parent frame). */
  readonly shank: number;
  readonly ankleCentre: Vec3;
  /** Its hip adduction coordinate (statics order). */
  readonly hipAdduction: number;
  /**
   * Where the subtalar axis's vertical plane crosses the sole, in the foot frame: z = z0 + slope x (null without
   * a subtalar joint). Over one foot the COM is held in that plane, where the body's weight asks no subtalar
   * torque of the muscles.
   */
  readonly axisPlane: { readonly z0: number; readonly slope: number } | null;
}

/**
 * The vertical plane through the subtalar axis of the joint that carries `body` (a hinge named subtalar_*), as
 * z = z0 + slope x in the body frame (y up from the sole); null where the foot has no subtalar joint.
 */
function subtalarPlane(spec: RagdollSpec, body: number): { z0: number; slope: number } | null {
  const j = spec.joints.find((x) => x.child === body && x.name.startsWith('subtalar_'));
  if (!j) return null;
  const R = j.childFrame.rotation;
  const a = j.axes[0]!;
  const ux = R[0]! * a.x + R[1]! * a.y + R[2]! * a.z;
  const uz = R[6]! * a.x + R[7]! * a.y + R[8]! * a.z;
  const o = j.childFrame.translation;
  return { z0: o.z - (uz / ux) * o.x, slope: uz / ux };
}

/** Which feet bear the body: both, or one while the other is lifted. */
export type Support = 'both' | 'right' | 'left';

/** The plant's first coordinates: the pelvis's three rotations (tilt, list, rotation), then its translations. */
const PELVIS_ROTATIONS = 3;
/** m and m/s: the COM is over the support foot (a lift may start) within these of its reference. */
const OVER_SUPPORT = 0.015;
const OVER_SUPPORT_SPEED = 0.05;
/**
 * m and m/s: the same on subtalar feet (lifted from 1.5 cm and 5 cm/s, 2 of 4 runs fell 2-4 s later, the
 * COM past the sole's edge: scripts/bench-stance.ts --subtalar true --only mid).
 */
const SUBTALAR_OVER_SUPPORT = 0.005;
const SUBTALAR_OVER_SUPPORT_SPEED = 0.02;
/** s: the COM integral's time T_z on one support on subtalar feet (chosen by the runs of bench-stance.ts). */
const COM_INTEGRAL_TIME = 1;
/** m: the COM integral's term at most the feedback of this COM error (anti-windup; measured up to 3.7 cm). */
const COM_INTEGRAL_LIMIT = 0.05;
/**
 * m: on one leg the COM integral runs only while the COM is within this of its reference, held otherwise
 * (integrated always, opensim set at 5 and 10 s fell at 15.2 and 21.1 s, the supporting foot sliding; held
 * from the lift on, seed's mirror set at 2 s fell at 9.3 s: bench-stance.ts --subtalar true --only mid).
 */
const COM_INTEGRAL_BAND = 0.01;
/** s: a shift of the COM over one foot that has not arrived in this long is reported as not feasible. */
const SHIFT_TIMEOUT = 3;
/** s: the same on subtalar feet, whose sideways roll takes longer (measured: 3.2-5.1 s after the targets). */
const SUBTALAR_SHIFT_TIMEOUT = 8;

export class Stance {
  /** COM position (3) and velocity (3), m and m/s, at the last update. */
  readonly com = new Float64Array(6);
  /** COM reference (x, z), m: where the last start() found it. */
  readonly comReference = new Float64Array(2);
  /** The total ground force wanted (3, N) and its centre of pressure (3, m). */
  readonly force = new Float64Array(3);
  readonly centreOfPressure = new Float64Array(3);
  /** Per foot (right, left): weight share, force (3) and centre of pressure (3). */
  readonly shares = new Float64Array(2);
  readonly footForces = new Float64Array(6);
  readonly footCops = new Float64Array(6);
  /** Per foot: the sole's corners in ground (4 x 3), heel-right, toe-right, toe-left, heel-left of the sole. */
  readonly soles = new Float64Array(24);
  /** The pelvis torque wanted (3, N m, about the COM). */
  readonly pelvisTorque = new Float64Array(3);
  private readonly feet: readonly Foot[];
  /** The support the targets ask for, and whether the COM is over it yet (a lifted foot's targets wait). */
  support: Support = 'both';
  overSupport = true;
  /** Why the targets are not all being followed, or null: a lift that waits for a shift of the COM that fails. */
  problem: string | null = null;
  /**
   * When a lift may start: null, the COM within OVER_SUPPORT of its reference (the stance's ground forces need it
   * there); or a margin (m), the COM inside the support sole by that much (the whole-body QP holds it anywhere
   * over the sole). Both with the COM slower than OVER_SUPPORT_SPEED.
   */
  liftMargin: number | null = null;
  private shiftStarted = Number.NaN;
  /** The lift began at the last update: the lifted leg's integral is cleared at the next effectiveTargets. */
  private lifting = false;
  private readonly velocities: Float64Array;
  private readonly pelvisReference = new Float64Array(3);
  private readonly centres = new Float64Array(6);
  /** The controlled coordinates' values when the support last changed: a lifted leg waits at these. */
  private readonly waitAngles: Float64Array;
  private readonly inertia = new Float64Array(3);
  /** The COM integral z (x, z; m s) and the time of the update that last advanced it (s; NaN: none yet). */
  private readonly comIntegral = new Float64Array(2);
  private lastUpdate = Number.NaN;
  /** The supporting hip's adduction when the lift began (rad): held there on one leg, unless it has a target. */
  private supportAdduction = 0;
  /** Which coordinates have a target set (the last plan's): those keep theirs. */
  private targetSet: ArrayLike<number> | null = null;

  constructor(
    private readonly model: Model,
    private readonly plant: Plant,
    private readonly statics: RagdollStatics,
    readonly gains: StanceGains = DEFAULT_STANCE_GAINS,
  ) {
    const spec = plant.spec;
    this.feet = (['r', 'l'] as const).map((side) => {
      const sole = soleOf(spec, side);
      const body = sole.body;
      const moves = statics.frames.movedBy[body]!;
      const leg = Int32Array.from(
        statics.coordinates.flatMap((c, k) => (!c.startsWith('lumbar') && c.endsWith(`_${side}`) ? [k] : [])),
      );
      const ankle = statics.coordinates.indexOf(`ankle_angle_${side}`);
      const subtalar = statics.coordinates.indexOf(`subtalar_angle_${side}`);
      const ankleJoint = spec.joints.find((j) => j.coordinates.includes(`ankle_angle_${side}`));
      if (!ankleJoint) throw new Error(`stance: the ragdoll has no ankle_angle_${side}`);
      return {
        axisPlane: subtalarPlane(spec, body),
        body,
        x0: sole.heel,
        x1: sole.toe,
        y: sole.y,
        zc: sole.z,
        halfWidth: sole.halfWidth,
        coordinates: moves,
        leg,
        ankle,
        subtalar,
        shank: ankleJoint.parent,
        ankleCentre: ankleJoint.parentFrame.translation,
        hipAdduction: statics.coordinates.indexOf(`hip_adduction_${side}`),
      };
    });
    this.velocities = new Float64Array(VELOCITY_STRIDE * spec.bodies.length);
    this.waitAngles = new Float64Array(statics.coordinates.length);
  }

  /**
   * The references from the current state (statics updated): the COM over the feet (between them, comAlongFoot
   * from the heels), the pelvis as it is.
   */
  start(): void {
    this.plant.centreOfMass(this.com);
    this.placeSoles();
    this.overSupport = this.support === 'both';
    this.shiftStarted = this.plant.time;
    this.problem = null;
    this.placeReference();
    for (let i = 0; i < 3; i++) this.pelvisReference[i] = this.statics.simQ[i]!;
    this.comIntegral.fill(0);
    this.lastUpdate = Number.NaN;
  }

  /**
   * Whether the feet roll over (subtalar feet) under the stance's own ground forces (not the whole-body QP's,
   * which holds the COM anywhere over the sole: liftMargin): the shift of the file header applies.
   */
  private get rolls(): boolean {
    return this.feet[0]!.subtalar >= 0 && this.liftMargin === null;
  }

  /**
   * Whether a change of support moves the COM over the new support foot: not under the whole-body QP on feet that
   * cannot roll, where it brought the COM inside the sole by leaning and fell (one foot lifted, 2.9-3.6 s after
   * the lift; the lift held back, at 7.5 s, seed; `reach --balance qp --pelvis free` with the One leg targets).
   * With the soles flat only the trunk's lean and the pelvis's list move the COM over one foot, and a planned lean
   * held one leg 2-5 s at best (DEVELOPERS.md, "Single-leg stance on one-axis ankles").
   */
  private get shifts(): boolean {
    return this.liftMargin === null || this.feet[0]!.subtalar >= 0;
  }

  /**
   * The COM reference over the support: comAlongFoot of the soles from the heels, between the feet or on one
   * (between them while a support it cannot shift to waits).
   */
  private placeReference(): void {
    const a = this.gains.comAlongFoot;
    const both = this.support === 'both' || !this.shifts;
    let x = 0;
    let z = 0;
    for (let f = 0; f < 2; f++) {
      const share = both ? 0.5 : (this.support === 'right') === (f === 0) ? 1 : 0;
      const o = 12 * f;
      const heelX = 0.5 * (this.soles[o]! + this.soles[o + 9]!);
      const toeX = 0.5 * (this.soles[o + 3]! + this.soles[o + 6]!);
      x += share * (heelX + a * (toeX - heelX));
      z += share * this.centres[3 * f + 2]!;
    }
    const f = this.support === 'right' ? 0 : 1;
    const foot = this.feet[f]!;
    const plane = foot.axisPlane;
    if (!both && plane !== null) {
      // On the subtalar axis's vertical plane at comAlongFoot of the sole (in the foot frame, then in ground).
      const lx = foot.x0 + a * (foot.x1 - foot.x0);
      const lz = plane.z0 + plane.slope * lx;
      const poses = this.statics.bodyPoses;
      const R = this.statics.rotations;
      const k = POSE_STRIDE * foot.body;
      const r = 9 * foot.body;
      x = poses[k]! + R[r]! * lx + R[r + 1]! * foot.y + R[r + 2]! * lz;
      z = poses[k + 2]! + R[r + 6]! * lx + R[r + 7]! * foot.y + R[r + 8]! * lz;
    }
    this.comReference[0] = x;
    this.comReference[1] = z;
  }

  /**
   * Which feet the targets stand on (statics updated): the body posed at the targets (the rest where it is, the
   * pelvis turned as it is, at the origin) lifts a foot whose ankle centre ends more than LIFT_HEIGHT above the
   * other's; the other is the support. Ankle centres, not soles: how a sole pitches is the ankle's, which a
   * supporting foot leaves to the ground; and with one foot ahead of the other the pelvis's tilt moves one
   * above the other (a level pelvis would lift a foot the targets keep down).
   * A change of support moves the COM reference over it; a lifted foot's targets wait until the COM is there.
   */
  plan(targets: ArrayLike<number>, targetSet: ArrayLike<number>): void {
    const st = this.statics;
    this.targetSet = targetSet;
    const q: Record<string, number> = {};
    this.plant.coordinateNames.forEach((c, i) => {
      q[c] = i >= PELVIS_ROTATIONS && i < 6 ? 0 : st.simQ[i]!;
    });
    st.coordinates.forEach((c, k) => {
      if (targetSet[k] === 1) q[c] = targets[k]!;
    });
    const poses = posesAt(this.model, this.plant.spec, q);
    const low = this.feet.map((foot) => transformPoint(poses[foot.shank]!, foot.ankleCentre).y);
    const support: Support =
      low[0]! - low[1]! > LIFT_HEIGHT ? 'left' : low[1]! - low[0]! > LIFT_HEIGHT ? 'right' : 'both';
    if (support !== this.support) {
      this.support = support;
      this.overSupport = support === 'both';
      this.shiftStarted = this.plant.time;
      this.problem = null;
      this.placeSoles();
      this.placeReference();
      this.waitAngles.set(st.q);
      this.comIntegral.fill(0);
      if (support !== 'both' && !this.shifts) {
        this.problem = `cannot bring the centre of mass over the ${support} foot to lift the other: the ragdoll's feet cannot roll sideways (subtalar joints held), and the whole-body QP keeps the COM between them, so the lifted leg's targets wait`;
      }
    }
  }

  /**
   * The targets the joints follow now (into out): a lifted leg's wait until the COM is over the support foot.
   * Marks in `free` the coordinates the ground forces position: the supporting ankles (and subtalars; on subtalar
   * feet during a shift also both hip adductions and the waiting subtalar). With `integral` (the feedback's),
   * clears the lifted leg's at the lift.
   */
  effectiveTargets(
    targets: ArrayLike<number>,
    out: Float64Array,
    free: Uint8Array,
    integral: Float64Array | null = null,
  ): void {
    for (let k = 0; k < out.length; k++) out[k] = targets[k]!;
    if (this.lifting && integral !== null) {
      // What the waiting leg integrated against the ground does not belong to it in the air: cleared, or a
      // frozen integral (the error beyond its band) holds the leg off its targets.
      const lifted = this.feet[this.support === 'right' ? 1 : 0]!;
      for (const k of lifted.leg) integral[k] = 0;
    }
    this.lifting = false;
    const shifts = this.shifts;
    for (let f = 0; f < 2; f++) {
      const foot = this.feet[f]!;
      const other = this.support !== 'both' && (this.support === 'right') !== (f === 0);
      // A support the COM is not shifted to leaves both feet supporting (the other one's leg waits).
      const lifted = other && shifts;
      if (foot.ankle >= 0) free[foot.ankle] = lifted ? 0 : 1;
      if (foot.subtalar >= 0) free[foot.subtalar] = lifted ? 0 : 1;
      if (this.rolls) {
        // The shift: the frontal loop through pelvis, legs and ground free to move as the ground forces push it.
        const shifting = this.support !== 'both' && !this.overSupport;
        free[foot.hipAdduction] = shifting ? 1 : 0;
        if (shifting && foot.subtalar >= 0) free[foot.subtalar] = 1;
        if (
          this.support !== 'both' &&
          this.overSupport &&
          !lifted &&
          this.targetSet?.[foot.hipAdduction] !== 1
        )
          out[foot.hipAdduction] = this.supportAdduction;
      }
      if (other && !this.overSupport) {
        // On subtalar feet the waiting leg is held where the support changed (followed as it drifts, the waiting
        // foot slid away), and so it is where the COM is not shifted (held where it is now, under the whole-body
        // QP the knees sank 30 deg in 10 s); on one-body feet where it is now.
        for (const k of foot.leg) {
          out[k] = foot.subtalar >= 0 || !shifts ? this.waitAngles[k]! : this.statics.q[k]!;
        }
      }
    }
  }

  /**
   * Reads the COM and the pelvis (statics updated at this state), chooses the ground forces and writes into
   * `hold` the statics' gravity hold torques plus what the ground forces ask of each controlled coordinate.
   */
  update(hold: Float64Array): void {
    const plant = this.plant;
    const st = this.statics;
    const g = this.gains;
    this.track();
    const c = this.com;
    const gravity = plant.gravity;
    const mass = plant.spec.totalMass;
    const wc = g.comFrequency;
    let ax = wc * wc * (this.comReference[0]! - c[0]!) - 2 * g.comDamping * wc * c[3]!;
    let az = wc * wc * (this.comReference[1]! - c[2]!) - 2 * g.comDamping * wc * c[5]!;
    const dt = Number.isFinite(this.lastUpdate) ? Math.max(0, plant.time - this.lastUpdate) : 0;
    this.lastUpdate = plant.time;
    const zi = this.comIntegral;
    if (this.rolls && this.support !== 'both') {
      const limit = COM_INTEGRAL_LIMIT * COM_INTEGRAL_TIME;
      const ex = this.comReference[0]! - c[0]!;
      const ez = this.comReference[1]! - c[2]!;
      // On one leg only near the reference: a supporting foot that slides takes the reference with it, and the
      // integral of the COM's lag wound up and drove the COM (and the foot) after it.
      if (!this.overSupport || hypot2(ex, ez) < COM_INTEGRAL_BAND) {
        zi[0] = Math.min(limit, Math.max(-limit, zi[0]! + ex * dt));
        zi[1] = Math.min(limit, Math.max(-limit, zi[1]! + ez * dt));
      }
      ax += (wc * wc * zi[0]!) / COM_INTEGRAL_TIME;
      az += (wc * wc * zi[1]!) / COM_INTEGRAL_TIME;
    } else {
      zi.fill(0);
    }
    const soleY = 0.5 * (this.soles[1]! + this.soles[13]!);
    const h = Math.max(0.1, c[1]! - soleY);
    // The zero-moment point of the wanted acceleration, moved so that the ground force's moment about the COM
    // is the wanted pelvis torque (pitch about z, roll about x; yaw is left to the hip rotators), shared between
    // the feet along the line of their centres and clamped into their soles.
    this.pelvisFeedback();
    const weight = mass * gravity;
    const sx = this.pelvisTorque[2]! / weight;
    const sz = -this.pelvisTorque[0]! / weight;
    const px = c[0]! - (ax * h) / gravity + sx;
    const pz = c[2]! - (az * h) / gravity + sz;
    const cr = this.centres;
    const dx = cr[0]! - cr[3]!;
    const dz = cr[2]! - cr[5]!;
    const len2 = dx * dx + dz * dz;
    let t = len2 > 0 ? ((px - cr[3]!) * dx + (pz - cr[5]!) * dz) / len2 : 0.5;
    t = Math.min(1, Math.max(0, t));
    if (this.support !== 'both' && this.overSupport) t = this.support === 'right' ? 1 : 0;
    this.shares[0] = t;
    this.shares[1] = 1 - t;
    const mx = cr[3]! + t * dx;
    const mz = cr[5]! + t * dz;
    const p = this.footCops;
    let copX = 0;
    let copY = 0;
    let copZ = 0;
    for (let f = 0; f < 2; f++) {
      const s = this.shares[f]!;
      this.clampToSole(f, cr[3 * f]! + (px - mx), cr[3 * f + 2]! + (pz - mz));
      copX += s * p[3 * f]!;
      copY += s * p[3 * f + 1]!;
      copZ += s * p[3 * f + 2]!;
    }
    this.centreOfPressure[0] = copX;
    this.centreOfPressure[1] = copY;
    this.centreOfPressure[2] = copZ;
    // The horizontal force the pressure centre that can be had gives (the pendulum's, less the pelvis shift):
    // a wanted acceleration beyond the support is not asked of the joints.
    this.force[0] = (weight * (c[0]! - copX + sx)) / h;
    this.force[1] = weight;
    this.force[2] = (weight * (c[2]! - copZ + sz)) / h;
    hold.set(st.holdTorques);
    const u = st.frames.axis;
    for (let f = 0; f < 2; f++) {
      const s = this.shares[f]!;
      const fx = s * this.force[0]!;
      const fy = s * this.force[1]!;
      const fz = s * this.force[2]!;
      this.footForces[3 * f] = fx;
      this.footForces[3 * f + 1] = fy;
      this.footForces[3 * f + 2] = fz;
      if (s === 0) continue;
      const list = this.feet[f]!.coordinates;
      for (let i = 0; i < list.length; i++) {
        const k = list[i]!;
        const rx = p[3 * f]! - st.frames.centre[3 * k]!;
        const ry = p[3 * f + 1]! - st.frames.centre[3 * k + 1]!;
        const rz = p[3 * f + 2]! - st.frames.centre[3 * k + 2]!;
        hold[k] =
          hold[k]! -
          (u[3 * k]! * (ry * fz - rz * fy) +
            u[3 * k + 1]! * (rz * fx - rx * fz) +
            u[3 * k + 2]! * (rx * fy - ry * fx));
      }
    }
  }

  /**
   * Reads the COM, the bodies' velocities and the soles at this state (statics updated), and whether the COM
   * has come over the support foot a lift waits for (saying so in `problem` when it does not come in time).
   */
  track(): void {
    const plant = this.plant;
    plant.centreOfMass(this.com);
    plant.bodyVelocities(this.velocities);
    this.placeSoles();
    // A supporting foot that rolls or slides (it can, on the subtalar joint) takes the reference with it.
    if (this.support !== 'both' && this.feet[0]!.subtalar >= 0) this.placeReference();
    const c = this.com;
    if (!this.overSupport) {
      const ex = c[0]! - this.comReference[0]!;
      const ez = c[2]! - this.comReference[1]!;
      const rolls = this.rolls;
      const over =
        this.liftMargin === null
          ? hypot2(ex, ez) < (rolls ? SUBTALAR_OVER_SUPPORT : OVER_SUPPORT)
          : this.shifts && this.insideSupportSole(this.liftMargin);
      this.overSupport =
        over && hypot2(c[3]!, c[5]!) < (rolls ? SUBTALAR_OVER_SUPPORT_SPEED : OVER_SUPPORT_SPEED);
      this.lifting = this.overSupport;
      const support = this.feet[this.support === 'right' ? 0 : 1]!;
      if (this.lifting) this.supportAdduction = this.statics.q[support.hipAdduction]!;
      const timeout = this.feet[0]!.subtalar >= 0 ? SUBTALAR_SHIFT_TIMEOUT : SHIFT_TIMEOUT;
      if (!this.overSupport && this.problem === null && plant.time - this.shiftStarted > timeout) {
        // The ragdoll's feet cannot roll (its subtalar joints are held), so with both soles flat its legs
        // cannot lean sideways far enough to bring the COM over one foot.
        this.problem = `cannot bring the centre of mass over the ${this.support} foot to lift the other (${(
          100 * hypot2(ex, ez)
        ).toFixed(1)} cm away after ${timeout} s): ${
          this.feet[0]!.subtalar >= 0
            ? 'the sideways shift on the subtalar joints has not arrived'
            : "the ragdoll's feet cannot roll sideways (subtalar joints held)"
        }, so the lifted leg's targets wait`;
      }
    }
  }

  /**
   * The pelvis orientation feedback torque (about the COM), into pelvisTorque: roll only. Pitch is left to the
   * COM: with the legs' joints held (or targeted) the pelvis pitches with the ankles, which the COM task
   * positions, and a second pitch task through the same pressure centre fights it. Yaw is the hip rotators'
   * (the ground force's moment about the vertical needs a free moment the pressure centre cannot give).
   */
  private pelvisFeedback(): void {
    const g = this.gains;
    const w = g.pelvisFrequency;
    // The list error (gait2392's pelvis: tilt, list, rotation about ground z, x, y; small angles).
    const ex = this.pelvisReference[1]! - this.statics.simQ[1]!;
    const inertia = this.inertiaAboutCom();
    const tp = this.pelvisTorque;
    tp[0] = inertia[0]! * (w * w * ex - 2 * g.pelvisDamping * w * this.velocities[3]!);
    tp[1] = 0;
    tp[2] = 0;
  }

  /** The body's moments of inertia about the world axes through its COM (point masses at the bodies' COMs). */
  private inertiaAboutCom(): Float64Array {
    const coms = this.statics.coms;
    const spec = this.plant.spec;
    let ix = 0;
    let iy = 0;
    let iz = 0;
    for (let b = 0; b < spec.bodies.length; b++) {
      const m = spec.bodies[b]!.mass.mass;
      const dx = coms[3 * b]! - this.com[0]!;
      const dy = coms[3 * b + 1]! - this.com[1]!;
      const dz = coms[3 * b + 2]! - this.com[2]!;
      ix += m * (dy * dy + dz * dz);
      iy += m * (dx * dx + dz * dz);
      iz += m * (dx * dx + dy * dy);
    }
    this.inertia[0] = ix;
    this.inertia[1] = iy;
    this.inertia[2] = iz;
    return this.inertia;
  }

  /** The soles' corners and centres in ground from the feet's poses. */
  placeSoles(): void {
    const poses = this.statics.bodyPoses;
    const R = this.statics.rotations;
    for (let f = 0; f < 2; f++) {
      const foot = this.feet[f]!;
      const k = POSE_STRIDE * foot.body;
      const r = 9 * foot.body;
      for (let i = 0; i < 4; i++) {
        // Heel-right, toe-right, toe-left, heel-left.
        const x = i === 0 || i === 3 ? foot.x0 : foot.x1;
        const z = i < 2 ? foot.zc + foot.halfWidth : foot.zc - foot.halfWidth;
        const o = 12 * f + 3 * i;
        this.soles[o] = poses[k]! + R[r]! * x + R[r + 1]! * foot.y + R[r + 2]! * z;
        this.soles[o + 1] = poses[k + 1]! + R[r + 3]! * x + R[r + 4]! * foot.y + R[r + 5]! * z;
        this.soles[o + 2] = poses[k + 2]! + R[r + 6]! * x + R[r + 7]! * foot.y + R[r + 8]! * z;
      }
      for (let a = 0; a < 3; a++) {
        this.centres[3 * f + a] =
          0.25 *
          (this.soles[12 * f + a]! +
            this.soles[12 * f + 3 + a]! +
            this.soles[12 * f + 6 + a]! +
            this.soles[12 * f + 9 + a]!);
      }
    }
  }

  /** Whether the COM (x, z) lies inside the support foot's sole less `margin` (m), in the foot's frame. */
  private insideSupportSole(margin: number): boolean {
    const f = this.support === 'right' ? 0 : 1;
    const foot = this.feet[f]!;
    const poses = this.statics.bodyPoses;
    const R = this.statics.rotations;
    const k = POSE_STRIDE * foot.body;
    const r = 9 * foot.body;
    const dx = this.com[0]! - poses[k]!;
    const dz = this.com[2]! - poses[k + 2]!;
    const dy = this.centres[3 * f + 1]! - poses[k + 1]!;
    const lx = R[r]! * dx + R[r + 3]! * dy + R[r + 6]! * dz;
    const lz = R[r + 2]! * dx + R[r + 5]! * dy + R[r + 8]! * dz;
    return (
      lx > foot.x0 + margin &&
      lx < foot.x1 - margin &&
      lz > foot.zc - foot.halfWidth + margin &&
      lz < foot.zc + foot.halfWidth - margin
    );
  }

  /** Foot f's centre of pressure: (x, z) in ground clamped into its sole (less the margin), on the sole. */
  private clampToSole(f: number, x: number, z: number): void {
    const foot = this.feet[f]!;
    const poses = this.statics.bodyPoses;
    const R = this.statics.rotations;
    const k = POSE_STRIDE * foot.body;
    const r = 9 * foot.body;
    // Into the foot frame (horizontal only: the sole is flat on the ground while standing).
    const dx = x - poses[k]!;
    const dz = z - poses[k + 2]!;
    const dy = this.centres[3 * f + 1]! - poses[k + 1]!;
    let lx = R[r]! * dx + R[r + 3]! * dy + R[r + 6]! * dz;
    let lz = R[r + 2]! * dx + R[r + 5]! * dy + R[r + 8]! * dz;
    const m = this.gains.copMargin;
    lx = Math.min(foot.x1 - m, Math.max(foot.x0 + m, lx));
    lz = Math.min(foot.zc + foot.halfWidth - m, Math.max(foot.zc - foot.halfWidth + m, lz));
    const ly = foot.y;
    this.footCops[3 * f] = poses[k]! + R[r]! * lx + R[r + 1]! * ly + R[r + 2]! * lz;
    this.footCops[3 * f + 1] = poses[k + 1]! + R[r + 3]! * lx + R[r + 4]! * ly + R[r + 5]! * lz;
    this.footCops[3 * f + 2] = poses[k + 2]! + R[r + 6]! * lx + R[r + 7]! * ly + R[r + 8]! * lz;
  }
}
