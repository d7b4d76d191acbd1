// Activation dynamics: OpenSim 4.6's MuscleFirstOrderActivationDynamicModel, which Thelen2003Muscle uses,
// with the muscle's activation/deactivation time constants and minimum activation (0.01 in gait2392):
//   da/dt = (u - a) / tau,  tau = tau_act (0.5 + 1.5 a) if u > a, else tau_deact / (0.5 + 1.5 a).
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

/**
 * Advances activation by dt. Exact exponential decay towards the excitation with the time constant taken at
 * the step's predicted midpoint: second order, never overshoots the excitation, stable for any dt. The
 * excitation is clamped to [minimum activation, 1] so the state stays in the range OpenSim clamps it to when
 * used (OpenSim lets the state itself sink below the minimum while the excitation is lower; the activation it
 * uses is the same).
 */
export function stepActivation(p: MuscleParams, activation: number, excitation: number, dt: number): number {
  const a = clampActivation(p, activation);
  const u = clampActivation(p, excitation);
  if (u === a || dt <= 0) return a;
  const d = a - u;
  const half = u + d * Math.exp((-0.5 * dt) / activationTimeConstantAt(p, a, u));
  return u + d * Math.exp(-dt / activationTimeConstantAt(p, half, u));
}
