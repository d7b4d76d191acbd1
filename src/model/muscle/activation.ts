// Activation dynamics: OpenSim 4.6's MuscleFirstOrderActivationDynamicModel, which Thelen2003Muscle uses,
// with the muscle's activation/deactivation time constants and minimum activation (0.01 in gait2392):
//   da/dt = (u - a) / tau,  tau = tau_act (0.5 + 1.5 a) if u > a, else tau_deact / (0.5 + 1.5 a).
import { exp, log } from '../math/libm.ts';
import type { MuscleParams } from './params.ts';

/** Activation as OpenSim uses it: clamped to [minimum activation, 1] (clampActivation). */
export function clampActivation(p: MuscleParams, activation: number): number {
  return activation < p.minimumActivation ? p.minimumActivation : Math.min(activation, 1);
}

/** OpenSim's calcDerivative: the activation is clamped to [minimum activation, 1] first; excitation is not. */
export function activationDerivative(p: MuscleParams, activation: number, excitation: number): number {
  const a = clampActivation(p, activation);
  return (excitation - a) / activationTimeConstantAt(p, a, excitation);
}

/** The law's time constant at activation `a` (already clamped) for excitation `u`, s. */
export function activationTimeConstantAt(p: MuscleParams, a: number, u: number): number {
  return u > a ? p.activationTimeConstant * (0.5 + 1.5 * a) : p.deactivationTimeConstant / (0.5 + 1.5 * a);
}

/** Below this gap between activation and excitation the activation has arrived. */
const ARRIVED = 1e-12;

/**
 * Advances activation by dt at a constant excitation, exactly: the law integrates in closed form.
 * - Falling (u < a): da/dt = -(a - u)(0.5 + 1.5a)/tau_d, so ln((0.5 + 1.5a)/(a - u)) grows linearly,
 *   at (0.5 + 1.5u)/tau_d.
 * - Rising (u > a): with x = u - a, (0.5 + 1.5u) ln(x0/x) + 1.5 (x - x0) = t / tau_a, solved for x by
 *   Newton's method in ln x, which converges monotonically from the fast-time-constant guess.
 * Never overshoots the excitation, exact for any dt. The excitation is clamped to [minimum activation, 1] so
 * the state stays in the range OpenSim clamps it to when used (OpenSim lets the state itself sink below the
 * minimum while the excitation is lower; the activation it uses is the same).
 */
export function stepActivation(p: MuscleParams, activation: number, excitation: number, dt: number): number {
  const a = clampActivation(p, activation);
  const u = clampActivation(p, excitation);
  if (dt <= 0) return a;
  if (Math.abs(u - a) <= ARRIVED) return u;
  const cu = 0.5 + 1.5 * u;
  if (u < a) {
    const r = ((0.5 + 1.5 * a) / (a - u)) * exp((cu * dt) / p.deactivationTimeConstant);
    return (0.5 + r * u) / (r - 1.5);
  }
  const x0 = u - a;
  const k = 1.5 / cu;
  const lx = log(x0);
  const c = lx - k * x0 - dt / (p.activationTimeConstant * cu);
  // G(y) = y - k e^y - c is increasing and concave for k e^y < 1 (always: x <= u - a_min and k x < 1).
  let y = lx - dt / (p.activationTimeConstant * (0.5 + 1.5 * a));
  for (let i = 0; i < 20; i++) {
    const ey = exp(y);
    const step = (y - k * ey - c) / (1 - k * ey);
    y -= step;
    if (Math.abs(step) < 1e-13) break;
  }
  return Math.min(u, u - exp(y));
}
