// The feedback law of the pose controller, per coordinate, pure (no simulation): a reference r that moves to
// the target as a critically damped second-order system (frequency w_r; so a jumping target never steps the
// demanded torque), and the generalized force that makes the coordinate follow it:
//
//   tau = hold + I r'' + J (w^2 (r - q) + 2 zeta w (r' - qdot) + w^2 z / T_i),   dz/dt = r - q while |r - q| < band
//
// hold balances gravity at the current pose, I is the mass-matrix diagonal (the inertia beyond the joint about
// its axis) and J = max(I, J_min) scales the gains. The integral z takes out what the steady-state muscle model
// misses (the muscles are compliant-tendon Thelen muscles with activation dynamics); it only runs near the
// reference and is clamped (anti-windup). A coordinate marked free (the standing controller's balance
// coordinates, which the ground forces position) gets its hold and damping only, tau = hold - J 2 zeta w qdot,
// its reference following it.

export interface FeedbackGains {
  /** Feedback natural frequency w, rad/s. */
  readonly frequency: number;
  /** Damping ratio zeta. */
  readonly damping: number;
  /** The reference's natural frequency w_r, rad/s (critically damped). */
  readonly referenceFrequency: number;
  /** Integral time T_i, s (Infinity: no integral action). */
  readonly integralTime: number;
  /** The integral only runs while |r - q| is below this, rad. */
  readonly integralBand: number;
  /** Largest |integral term| as the error whose proportional term it equals, rad. */
  readonly integralLimit: number;
  /** Smallest inertia J_min the gains are scaled by, kg m^2. */
  readonly minimumInertia: number;
}

// Chosen by the runs of tests/system/reach.test.ts (both presets within 1 deg of the targets 1.5 s after
// they are set, at a 4 ms control interval), not from literature. J_min: the foot's 0.015 kg m^2 about the
// ankle would otherwise get gains below the few-percent errors of the muscle model in the ankle's large
// opposing muscle torques.
export const DEFAULT_GAINS: FeedbackGains = Object.freeze({
  frequency: 15,
  damping: 1,
  referenceFrequency: 9,
  integralTime: 0.3,
  integralBand: (5 * Math.PI) / 180,
  integralLimit: (20 * Math.PI) / 180,
  minimumInertia: 0.15,
});

export class JointFeedback {
  /** Reference value (rad) and rate (rad/s) per coordinate. */
  readonly reference: Float64Array;
  readonly referenceRate: Float64Array;
  /** Integral of the error per coordinate, rad s. */
  readonly integral: Float64Array;
  /** 1 where a coordinate is free: hold and damping only (see the file header). */
  readonly free: Uint8Array;

  constructor(
    readonly size: number,
    readonly gains: FeedbackGains = DEFAULT_GAINS,
  ) {
    this.reference = new Float64Array(size);
    this.referenceRate = new Float64Array(size);
    this.integral = new Float64Array(size);
    this.free = new Uint8Array(size);
  }

  /** Puts the reference at q, at rest, and clears the integral. */
  start(q: ArrayLike<number>): void {
    for (let k = 0; k < this.size; k++) this.reference[k] = q[k]!;
    this.referenceRate.fill(0);
    this.integral.fill(0);
  }

  /**
   * Advances the reference and the integral by dt (s) and writes the demanded generalized forces (N m) into
   * `torques`; `gainInertias` receives J per coordinate (the controller weighs torque shortfalls by it).
   */
  update(
    dt: number,
    targets: ArrayLike<number>,
    q: ArrayLike<number>,
    qdot: ArrayLike<number>,
    inertias: ArrayLike<number>,
    holdTorques: ArrayLike<number>,
    torques: Float64Array,
    gainInertias: Float64Array,
  ): void {
    const g = this.gains;
    const w2 = g.frequency * g.frequency;
    const c = 2 * g.damping * g.frequency;
    const wr2 = g.referenceFrequency * g.referenceFrequency;
    const cr = 2 * g.referenceFrequency;
    const integrating = Number.isFinite(g.integralTime);
    const zLimit = g.integralLimit * g.integralTime;
    for (let k = 0; k < this.size; k++) {
      if (this.free[k] === 1) {
        const J = Math.max(inertias[k]!, g.minimumInertia);
        gainInertias[k] = J;
        this.reference[k] = q[k]!;
        this.referenceRate[k] = qdot[k]!;
        this.integral[k] = 0;
        torques[k] = holdTorques[k]! - J * c * qdot[k]!;
        continue;
      }
      // The reference, one semi-implicit Euler step (stable while w_r dt < 2).
      const accel = wr2 * (targets[k]! - this.reference[k]!) - cr * this.referenceRate[k]!;
      this.referenceRate[k] = this.referenceRate[k]! + accel * dt;
      this.reference[k] = this.reference[k]! + this.referenceRate[k]! * dt;
      const e = this.reference[k]! - q[k]!;
      let zi = 0;
      if (integrating) {
        let z = this.integral[k]!;
        if (Math.abs(e) < g.integralBand) z = Math.min(zLimit, Math.max(-zLimit, z + e * dt));
        this.integral[k] = z;
        zi = z / g.integralTime;
      }
      const J = Math.max(inertias[k]!, g.minimumInertia);
      gainInertias[k] = J;
      const feedback = w2 * (e + zi) + c * (this.referenceRate[k]! - qdot[k]!);
      torques[k] = holdTorques[k]! + inertias[k]! * accel + J * feedback;
    }
  }
}
