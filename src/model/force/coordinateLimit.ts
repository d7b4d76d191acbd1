// OpenSim's CoordinateLimitForce (opensim-core OpenSim/Simulation/Model/CoordinateLimitForce.cpp): a generalized
// force on one coordinate that holds it within [lower, upper] by a spring ramped in past each limit and a damper
// ramped in with it:
//   K_up(q) = Step(0 -> K_up, from q_up to q_up + transition)      K_low(q) = Step(K_low -> 0, q_low - transition to q_low)
//   f = -K_up(q) (q - q_up) + K_low(q) (q_low - q) - damping (K_up(q) / K_up + K_low(q) / K_low) qdot
// with SimTK::Function::Step's quintic (SimTK stepUp: u^3 (10 + u (6 u - 15)), zero slope and curvature at both
// ends). The file gives a rotational coordinate's limits and transition in degrees, its stiffness per degree and
// its damping per degree per second; they are turned into radians here, once.
import type { CoordinateLimitForce } from '../schema.ts';

/** A CoordinateLimitForce in SI units (rad or m), ready to evaluate. */
export interface LimitForceSI {
  readonly upper: number;
  readonly lower: number;
  /** N m/rad or N/m. */
  readonly upperStiffness: number;
  readonly lowerStiffness: number;
  /** N m s/rad or N s/m. */
  readonly damping: number;
  /** rad or m. */
  readonly transition: number;
}

/** OpenSim's unit scaling: w = pi/180 for a rotational coordinate, 1 for a translational one. */
export function limitForceSI(f: CoordinateLimitForce, rotational: boolean): LimitForceSI {
  // SimTK_DEGREE_TO_RADIAN, as CoordinateLimitForce::extendConnectToModel scales.
  const w = rotational ? Math.PI / 180 : 1;
  return {
    upper: w * f.upperLimit,
    lower: w * f.lowerLimit,
    upperStiffness: f.upperStiffness / w,
    lowerStiffness: f.lowerStiffness / w,
    damping: f.damping / w,
    transition: w * f.transition,
  };
}

/** SimTK::Function::Step(y0, y1, x0, x1) at x: y0 before x0, y1 after x1, the quintic step between. */
export function simtkStep(y0: number, y1: number, x0: number, x1: number, x: number): number {
  const sign = x1 > x0 ? 1 : -1;
  if ((x - x0) * sign <= 0) return y0;
  if ((x - x1) * sign >= 0) return y1;
  const u = (x - x0) / (x1 - x0);
  return y0 + (y1 - y0) * (u * u * u * (10 + u * (6 * u - 15)));
}

/** CoordinateLimitForce::calcLimitForce: the generalized force (N m or N) at value q and speed qdot. */
export function limitForce(p: LimitForceSI, q: number, qdot: number): number {
  const kUp = simtkStep(0, p.upperStiffness, p.upper, p.upper + p.transition, q);
  const kLow = simtkStep(p.lowerStiffness, 0, p.lower - p.transition, p.lower, q);
  const fUp = -kUp * (q - p.upper);
  const fLow = kLow * (p.lower - q);
  const fDamp = -p.damping * (kUp / p.upperStiffness + kLow / p.lowerStiffness) * qdot;
  return fUp + fLow + fDamp;
}
