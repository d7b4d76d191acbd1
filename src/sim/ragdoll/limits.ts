// Joint limits as OpenSim's CoordinateLimitForce models them: past a bound, a stiff torque pushing back and a
// damping torque, both ramped in over a transition zone (OpenSim 4.6 CoordinateLimitForce.cpp uses a smooth
// step from 0 at the bound to 1 at bound + transition). Two differences: the damping only opposes motion
// further past the bound (a joint leaving its limit is not held back), and the torque is the implicit-Euler
// one for the joint's effective inertia, so a stiff limit cannot blow up at the physics step. Used for the
// ball joints, which Rapier's JS API cannot limit (the hinges use Rapier's own revolute limits), and, with
// the same implicit form, for the passive joints' stiffness and damping.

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

/**
 * The torque of a spring (k, toward x = 0) and damper (c) on a coordinate with inertia `inertia` over a step
 * h, taken at the end of the step (backward Euler): -(k x + (c + h k) v) / (1 + h c / I + h^2 k / I). It equals
 * -(k x + c v) for slow motion and stays stable for any k, c and h.
 */
export function implicitSpringTorque(
  x: number,
  v: number,
  k: number,
  c: number,
  inertia: number,
  h: number,
): number {
  return -(k * x + (c + h * k) * v) / (1 + (h * c) / inertia + (h * h * k) / inertia);
}

/** Limit torque (N m) on a coordinate at q (rad) moving at qdot (rad/s), for the range [lo, hi]. */
export function limitTorque(
  q: number,
  qdot: number,
  lo: number,
  hi: number,
  p: LimitParams,
  inertia: number,
  h: number,
): number {
  if (q > hi) {
    const s = smoothStep((q - hi) / p.transition);
    const t = implicitSpringTorque(q - hi, qdot, s * p.stiffness, qdot > 0 ? s * p.damping : 0, inertia, h);
    return Math.min(t, 0);
  }
  if (q < lo) {
    const s = smoothStep((lo - q) / p.transition);
    const t = implicitSpringTorque(q - lo, qdot, s * p.stiffness, qdot < 0 ? s * p.damping : 0, inertia, h);
    return Math.max(t, 0);
  }
  return 0;
}
