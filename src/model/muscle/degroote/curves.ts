// The De Groote-Fregly 2016 muscle curves as OpenSim 4.6 writes them (OpenSim/Actuators/DeGrooteFregly2016Muscle.h),
// with their constants. sinh, tanh and asinh are built from libm's exp and log (libm has no hyperbolic functions):
// the curves only need them to absolute, not relative, precision near 0.
import { exp, log } from '../../math/libm.ts';

// Active force-length: three Gaussian-like terms b1 exp(-0.5 (x - b2)^2 / (b3 + b4 x)^2). Values from
// simtk.org/projects/optcntrlmuscle with b11 adjusted so f(1) = 1 (DeGrooteFregly2016Muscle.h).
export const B11 = 0.8150671134243542;
export const B21 = 1.055033428970575;
export const B31 = 0.162384573599574;
export const B41 = 0.063303448465465;
export const B12 = 0.433004984392647;
export const B22 = 0.71677541339776;
export const B32 = -0.029947116970696;
export const B42 = 0.200356847296188;
export const B13 = 0.1;
export const B23 = 1.0;
/** 0.5 sqrt(0.5) (DeGrooteFregly2016Muscle.h). */
export const B33 = 0.353553390593274;
export const B43 = 0.0;
/** Passive force-length exponential shape factor kPE (De Groote et al. 2016; DeGrooteFregly2016Muscle.h). */
export const KPE = 4.0;
/** Tendon curve c1 exp(kT (x - c2)) - c3; c2 = c3 = ... so the curve passes through (1, 0) (DeGrooteFregly2016Muscle.h). */
export const C1 = 0.2;
export const C2 = 1.0;
export const C3 = 0.2;
/** Force-velocity d1 asinh(d2 v + d3) + d4; d1, d4 re-solved so the curve passes through (-1, 0), (0, 1) (DeGrooteFregly2016Muscle.h). */
export const D1 = -0.3211346127989808;
export const D2 = -8.149;
export const D3 = -0.374;
export const D4 = 0.8825327733249912;
/** The normalized fiber length domain [0.2, 1.8] (DeGrooteFregly2016Muscle.h m_min/maxNormFiberLength). */
export const MIN_NORM_FIBER_LENGTH = 0.2;
export const MAX_NORM_FIBER_LENGTH = 1.8;
/** The normalized tendon force state's bounds [0, 5] (DeGrooteFregly2016Muscle.h). */
export const MIN_NORM_TENDON_FORCE = 0;
export const MAX_NORM_TENDON_FORCE = 5;

export function sinh(x: number): number {
  const e = exp(x);
  return 0.5 * (e - 1 / e);
}

export function tanh(x: number): number {
  if (x > 20) return 1;
  if (x < -20) return -1;
  const e = exp(2 * x);
  return (e - 1) / (e + 1);
}

function gaussian(x: number, b1: number, b2: number, b3: number, b4: number): number {
  const d = x - b2;
  const w = b3 + b4 * x;
  return b1 * exp((-0.5 * d * d) / (w * w));
}

function gaussianSlope(x: number, b1: number, b2: number, b3: number, b4: number): number {
  const d = b2 - x;
  const w = b3 + b4 * x;
  return (b1 * exp((-d * d) / (2 * (w * w))) * d * (b3 + b2 * b4)) / (w * w * w);
}

/** calcActiveForceLengthMultiplier: x = (lceN - 1) / scale + 1 widens the curve about its peak. */
export function activeForceLength(lceN: number, scale: number): number {
  const x = (lceN - 1) / scale + 1;
  return gaussian(x, B11, B21, B31, B41) + gaussian(x, B12, B22, B32, B42) + gaussian(x, B13, B23, B33, B43);
}

/** calcActiveForceLengthMultiplierDerivative, d f_L / d lceN. */
export function activeForceLengthSlope(lceN: number, scale: number): number {
  const x = (lceN - 1) / scale + 1;
  return (
    (1 / scale) *
    (gaussianSlope(x, B11, B21, B31, B41) +
      gaussianSlope(x, B12, B22, B32, B42) +
      gaussianSlope(x, B13, B23, B33, B43))
  );
}

/**
 * activeForceLength and activeForceLengthSlope together, with the same doubles as each: a term's slope is its
 * value times d (b3 + b2 b4) / w^3 (the exponent (-0.5 d^2) / w^2 equals -d^2 / (2 w^2) bit for bit: the halving is
 * exact), so three exps serve both. The slope goes to `slope.value`.
 */
export function activeForceLengthWithSlope(lceN: number, scale: number, slope: { value: number }): number {
  const x = (lceN - 1) / scale + 1;
  const g1 = B11 * exp((-0.5 * (x - B21) * (x - B21)) / ((B31 + B41 * x) * (B31 + B41 * x)));
  const g2 = B12 * exp((-0.5 * (x - B22) * (x - B22)) / ((B32 + B42 * x) * (B32 + B42 * x)));
  const g3 = B13 * exp((-0.5 * (x - B23) * (x - B23)) / ((B33 + B43 * x) * (B33 + B43 * x)));
  slope.value =
    (1 / scale) *
    (termSlope(g1, x, B21, B31, B41) + termSlope(g2, x, B22, B32, B42) + termSlope(g3, x, B23, B33, B43));
  return g1 + g2 + g3;
}

/** gaussianSlope from the term's value g = b1 exp(...). */
function termSlope(g: number, x: number, b2: number, b3: number, b4: number): number {
  const d = b2 - x;
  const w = b3 + b4 * x;
  return (g * d * (b3 + b2 * b4)) / (w * w * w);
}

/** calcForceVelocityMultiplier: d1 log(t + sqrt(t^2 + 1)) + d4, t = d2 v + d3. */
export function forceVelocity(normFiberVelocity: number): number {
  const t = D2 * normFiberVelocity + D3;
  return D1 * log(t + Math.sqrt(t * t + 1)) + D4;
}

/** d f_V / d v. */
export function forceVelocitySlope(normFiberVelocity: number): number {
  const t = D2 * normFiberVelocity + D3;
  return (D1 * D2) / Math.sqrt(t * t + 1);
}

/** calcForceVelocityInverseCurve: (sinh((f_V - d4) / d1) - d3) / d2. */
export function forceVelocityInverse(fv: number): number {
  return (sinh((1 / D1) * (fv - D4)) - D3) / D2;
}

/** Constants of the passive curve for a strain at one normalized force e0 (offset so f_PE(0.2) = 0). */
export function passiveOffset(e0: number): { offset: number; denom: number } {
  const offset = exp((KPE * (MIN_NORM_FIBER_LENGTH - 1.0)) / e0);
  return { offset, denom: exp(KPE) - offset };
}

/** The tendon stiffness parameter kT from the tendon strain at one normalized force (getTendonStiffnessParameter). */
export function tendonStiffnessParameter(strainAtOneNormForce: number): number {
  return log((1.0 + C3) / C1) / (1.0 + strainAtOneNormForce - C2);
}

/** calcTendonForceMultiplier. */
export function tendonForce(normTendonLength: number, kT: number): number {
  return C1 * exp(kT * (normTendonLength - C2)) - C3;
}

/** calcTendonForceLengthInverseCurve: normalized tendon length for a normalized tendon force. */
export function tendonLengthOfForce(normTendonForce: number, kT: number): number {
  return log((1.0 / C1) * (normTendonForce + C3)) / kT + C2;
}
