// Joint limits as OpenSim's CoordinateLimitForce models them: past a bound, a stiff torque pushing back and a
// damping torque, both ramped in smoothly over a transition zone (OpenSim 4.6 CoordinateLimitForce.cpp uses
// a smooth step from 0 at the bound to 1 at bound + transition). One difference: the damping here only opposes
// motion further past the bound, so a joint leaving its limit is not held back. Used for the ball joints, which
// Rapier's JS API cannot limit; the hinges use Rapier's own (hard) revolute limits.

export interface LimitParams {
  /** N m / rad past the bound (after the transition). */
  readonly stiffness: number;
  /** N m s / rad past the bound. */
  readonly damping: number;
  /** rad over which stiffness and damping ramp in. */
  readonly transition: number;
}

/** Cubic smooth step: 0 at x <= 0, 1 at x >= 1, zero slope at both ends. */
function smoothStep(x: number): number {
  if (x <= 0) return 0;
  if (x >= 1) return 1;
  return x * x * (3 - 2 * x);
}

/** Limit torque (N m) on a coordinate at q (rad) moving at qdot (rad/s), for the range [lo, hi]. */
export function limitTorque(q: number, qdot: number, lo: number, hi: number, p: LimitParams): number {
  if (q > hi) {
    const past = q - hi;
    const s = smoothStep(past / p.transition);
    return -s * (p.stiffness * past + (qdot > 0 ? p.damping * qdot : 0));
  }
  if (q < lo) {
    const past = lo - q;
    const s = smoothStep(past / p.transition);
    return s * (p.stiffness * past - (qdot < 0 ? p.damping * qdot : 0));
  }
  return 0;
}
