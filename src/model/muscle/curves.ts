// The Thelen 2003 length curves, normalised (force / F_max, fiber length / L_opt, tendon length / L_slack),
// each with its slope. Same expressions as OpenSim 4.6 Thelen2003Muscle.cpp (calcfal, calcfpe, calcfse and
// their derivatives); the seed report's eqs. 2, 3, 5.
import { exp } from '../math/libm.ts';
import { type MuscleParams, TENDON_F_TOE, TENDON_K_TOE } from './params.ts';

/** f_L, eq. 5: exp(-(lceN - 1)^2 / gamma). */
export function activeForceLength(p: MuscleParams, lceN: number): number {
  const x = lceN - 1;
  return exp((-x * x) / p.kShapeActive);
}

/** d f_L / d lceN. */
export function activeForceLengthSlope(p: MuscleParams, lceN: number): number {
  const x = lceN - 1;
  return ((-2 * x) / p.kShapeActive) * exp((-x * x) / p.kShapeActive);
}

/**
 * f_PE, eq. 2: (exp(k_PE (lceN - 1) / eps0) - 1) / (exp(k_PE) - 1) for lceN > 1, else 0. The cut at L_opt is
 * OpenSim's (eq. 2 as printed would push below L_opt); both presets use it.
 */
export function passiveForceLength(p: MuscleParams, lceN: number): number {
  if (lceN <= 1) return 0;
  return (exp((p.kShapePassive * (lceN - 1)) / p.fmaxMuscleStrain) - 1) * p.passiveScale;
}

/** d f_PE / d lceN. */
export function passiveForceLengthSlope(p: MuscleParams, lceN: number): number {
  if (lceN <= 1) return 0;
  const k = p.kShapePassive / p.fmaxMuscleStrain;
  return k * exp(k * (lceN - 1)) * p.passiveScale;
}

/** f_SE, eq. 3: exponential toe up to eps_toe (0.33 F_max there), then linear; 0 while slack. */
export function tendonForceLength(p: MuscleParams, tlN: number): number {
  return tendonStrainForce(p.eToe, p.kLin, p.toeScale, tlN - 1);
}

/** f_SE at tendon strain x from the curve's three constants (for callers that keep them in flat arrays). */
export function tendonStrainForce(eToe: number, kLin: number, toeScale: number, x: number): number {
  if (x > eToe) return kLin * (x - eToe) + TENDON_F_TOE;
  if (x > 0) return toeScale * (exp((TENDON_K_TOE * x) / eToe) - 1);
  return 0;
}

/** d f_SE / d tlN: the tendon's normalised stiffness. */
export function tendonForceLengthSlope(p: MuscleParams, tlN: number): number {
  const x = tlN - 1;
  if (x > p.eToe) return p.kLin;
  if (x > 0) return p.toeScale * (TENDON_K_TOE / p.eToe) * exp((TENDON_K_TOE * x) / p.eToe);
  return 0;
}
