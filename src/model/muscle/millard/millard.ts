// OpenSim 4.6's Millard2012EquilibriumMuscle at one state (OpenSim/Actuators/Millard2012EquilibriumMuscle.cpp:
// calcMuscleLengthInfo, calcFiberVelocityInfo with calcDampedNormFiberVelocity, calcMuscleDynamicsInfo), with the
// partial derivatives of the fiber velocity the implicit step needs.
//
// Damped model (fiber_damping > 0, OpenSim's default): the fiber velocity v solves
//   (a f_L f_V(v) + f_PE + beta v) cos(phi) = f_SE
// by OpenSim's own Newton iteration (same start from the inverse force-velocity curve, same tolerance), with a
// bracketed fallback where OpenSim would throw. Undamped: v = f_V^-1((f_SE / cos(phi) - f_PE) / (a f_L)).

import { SIGNIFICANT_REAL } from './curves.ts';
import type { MillardParams } from './params.ts';

/** One evaluation of the fiber equations; one per caller, reused. */
export class MillardEval {
  /** Activation used (clamped). */
  a = 0;
  /** Fiber length used (clamped to the minimum), m. */
  lce = 0;
  lceN = 0;
  sinPhi = 0;
  cosPhi = 1;
  /** d phi / d lce, 1/m (0 at the pennation cap or unpennated). */
  dphi = 0;
  tendonLength = 0;
  tlN = 0;
  fal = 0;
  dfal = 0;
  fpe = 0;
  dfpe = 0;
  fse = 0;
  dfse = 0;
  fv = 1;
  dfv = 0;
  /** Normalised fiber velocity and fiber velocity (m/s), after the clamp. */
  dlceN = 0;
  velocity = 0;
  clamped = false;
  /** The damped Newton iteration met OpenSim's tolerance (where OpenSim would otherwise throw). */
  converged = true;
  /** d velocity / d fiber length (1/s) and d velocity / d MTU length (1/s), with partials and a free fiber. */
  dvdL = 0;
  dvdM = 0;
  // Forces, N.
  activeFiberForce = 0;
  passiveElastic = 0;
  passiveDamping = 0;
  fiberForce = 0;
  tendonForce = 0;
  /**
   * The curves' last inputs and values, for the muscle they were computed for: an implicit step starts at the
   * fiber length the last one ended on, where f_PE and f_L are what they were, and each damped solve starts at
   * the velocity the last one ended on, where f_V was evaluated last (the same doubles, about a third fewer
   * curve evaluations).
   */
  memoParams: MillardParams | null = null;
  memoLceN = Number.NaN;
  memoFpe = 0;
  memoDfpe = 0;
  memoFal = 0;
  memoDfal = 0;
  memoV = Number.NaN;
  memoFv = 0;
  memoDfv = 0;
}

function clampActivation(p: MillardParams, a: number): number {
  return a < p.minimumActivation ? p.minimumActivation : Math.min(a, 1);
}

/** calcDampedNormFiberVelocity's Newton iteration: at most 20 steps. */
const DAMPED_MAX_ITER = 20;

/**
 * Evaluates the muscle at activation, fiber length (m; ignored with a rigid tendon), MTU length (m) and MTU
 * lengthening speed (m/s; used by the rigid tendon only) into `e`. With `partials`, also d v / d lce and d v / d MTU.
 * `start`, when given, is where the damped Newton iteration starts (a nearby solution, e.g. the previous iterate of
 * a time step: one or two iterations instead of OpenSim's start from the inverse curve; same tolerance).
 */
export function evaluateMillard(
  p: MillardParams,
  activation: number,
  fiberLength: number,
  mtuLength: number,
  mtuSpeed: number,
  partials: boolean,
  e: MillardEval,
  start = Number.NaN,
): MillardEval {
  const ofl = p.optimalFiberLength;
  const tsl = p.tendonSlackLength;
  const fiso = p.maxIsometricForce;
  const minL = p.minimumFiberLength;
  const a = clampActivation(p, activation);
  const rigid = p.ignoreTendonCompliance;
  // calcMuscleLengthInfo.
  let lce = rigid ? fiberLengthFromSlackTendon(p, mtuLength) : fiberLength;
  if (lce < minL) lce = minL;
  let sinPhi = 0;
  let cosPhi = 1;
  let dphi = 0;
  if (p.pennated) {
    if (lce > p.pennationMinimumFiberLength && p.parallelogramHeight / lce < p.maximumSinPennation) {
      const s = p.parallelogramHeight / lce;
      sinPhi = s;
      cosPhi = Math.sqrt(1 - s * s);
      // MuscleFixedWidthPennationModel::calc_DPennationAngle_DfiberLength.
      dphi = -s / lce / cosPhi;
    } else {
      sinPhi = p.maximumSinPennation;
      cosPhi = Math.sqrt(1 - sinPhi * sinPhi);
    }
  }
  const tl = mtuLength - lce * cosPhi;
  const lceN = lce / ofl;
  const tlN = tl / tsl;
  if (p !== e.memoParams) {
    e.memoParams = p;
    e.memoLceN = Number.NaN;
    e.memoV = Number.NaN;
  }
  if (!Object.is(lceN, e.memoLceN)) {
    const fpeC = p.fiberForceLength;
    const falC = p.activeForceLength;
    fpeC.evaluate(lceN);
    e.memoFpe = fpeC.y;
    e.memoDfpe = fpeC.slope;
    falC.evaluate(lceN);
    e.memoFal = falC.y;
    e.memoDfal = falC.slope;
    e.memoLceN = lceN;
  }
  const fpe = e.memoFpe;
  const dfpe = e.memoDfpe;
  const fal = e.memoFal;
  const dfal = e.memoDfal;
  let fse = 0;
  let dfse = 0;
  if (!rigid) {
    p.tendonForceLength.evaluate(tlN);
    fse = p.tendonForceLength.y;
    dfse = p.tendonForceLength.slope;
  }
  // calcFiberVelocityInfo.
  const beta = p.fiberDamping;
  let dlceN: number;
  let fv: number;
  let dfv = 0;
  let converged = true;
  if (rigid) {
    if (tl < tsl - SIGNIFICANT_REAL) {
      dlceN = 0;
      fv = 1;
    } else {
      dlceN = (mtuSpeed * cosPhi) / p.maxFiberVelocity;
      p.forceVelocity.evaluate(dlceN);
      fv = p.forceVelocity.y;
      dfv = p.forceVelocity.slope;
    }
  } else if (!p.useFiberDamping) {
    fv = (fse / cosPhi - fpe) / (a * fal);
    p.forceVelocityInverse.evaluate(fv);
    dlceN = p.forceVelocityInverse.y;
    dfv = 1 / p.forceVelocityInverse.slope;
  } else {
    const tol = Math.max(1e-10 * fiso, SIGNIFICANT_REAL * 100);
    const fvC = p.forceVelocity;
    // OpenSim's start: the undamped solution, guarded, from the inverse curve, within [-1, 1].
    const fv0 = (fse / Math.max(cosPhi, 0.01) - fpe) / (Math.max(a, 0.01) * Math.max(fal, 0.01));
    let v = start;
    if (!Number.isFinite(v)) {
      v = p.forceVelocityInverse.value(fv0);
      if (v > 1) v = 1;
      if (v < -1) v = -1;
    }
    let err = 1e10;
    fv = 0;
    for (let iter = 0; Math.abs(err) > tol && iter < DAMPED_MAX_ITER; iter++) {
      if (!Object.is(v, e.memoV)) {
        fvC.evaluate(v);
        e.memoV = v;
        e.memoFv = fvC.y;
        e.memoDfv = fvC.slope;
      }
      fv = e.memoFv;
      dfv = e.memoDfv;
      const force = fiso * (a * fal * fv) + (fiso * fpe + fiso * beta * v);
      err = force * cosPhi - fse * fiso;
      const derr = fiso * (a * fal * dfv + beta) * cosPhi;
      if (Math.abs(err) > tol && Math.abs(derr) > SIGNIFICANT_REAL) v += -err / derr;
    }
    converged = Math.abs(err) <= tol;
    if (!converged) {
      v = solveDampedBracketed(p, a, fal, fpe, fse, cosPhi, v);
      fvC.evaluate(v);
      fv = fvC.y;
      dfv = fvC.slope;
    }
    dlceN = v;
  }
  let dlce = dlceN * p.maxFiberVelocity;
  const clamped = lce <= minL && dlce <= 0;
  if (clamped) {
    dlce = 0;
    dlceN = 0;
    fv = 1;
  }
  e.a = a;
  e.lce = lce;
  e.lceN = lceN;
  e.sinPhi = sinPhi;
  e.cosPhi = cosPhi;
  e.dphi = dphi;
  e.tendonLength = tl;
  e.tlN = tlN;
  e.fal = fal;
  e.dfal = dfal;
  e.fpe = fpe;
  e.dfpe = dfpe;
  e.fse = fse;
  e.dfse = dfse;
  e.fv = fv;
  e.dfv = dfv;
  e.dlceN = dlceN;
  e.velocity = dlce;
  e.clamped = clamped;
  e.converged = converged;
  // calcMuscleDynamicsInfo.
  let aFm = 0;
  let p1 = 0;
  let p2 = 0;
  let fm = 0;
  if (!clamped) {
    aFm = fiso * (a * fal * fv);
    p1 = fiso * fpe;
    p2 = fiso * beta * dlceN;
    fm = aFm + (p1 + p2);
    // A rigid tendon cannot push: OpenSim saturates the damping force instead.
    if (rigid && fm < 0) {
      fm = 0;
      p2 = -aFm - p1;
    }
  }
  e.activeFiberForce = aFm;
  e.passiveElastic = p1;
  e.passiveDamping = p2;
  e.fiberForce = fm;
  e.tendonForce = rigid ? fm * cosPhi : fse * fiso;
  e.dvdL = 0;
  e.dvdM = 0;
  if (!partials || clamped || rigid) return e;
  // Implicit differentiation of the equilibrium F(v, lce, MTU) = 0 (normalised by F_max):
  //   F = (a f_L f_V + f_PE + beta v) cos(phi) - f_SE,  dL_T/dlce = lce sin(phi) dphi - cos(phi).
  const fmN = a * fal * fv + fpe + beta * dlceN;
  const dcos = -sinPhi * dphi;
  const dtl = lce * sinPhi * dphi - cosPhi;
  const dFdL = ((a * dfal * fv + dfpe) / ofl) * cosPhi + fmN * dcos - (dfse / tsl) * dtl;
  const dFdM = -dfse / tsl;
  const dFdv = (a * fal * dfv + beta) * cosPhi;
  if (dFdv > 0) {
    e.dvdL = (-dFdL / dFdv) * p.maxFiberVelocity;
    e.dvdM = (-dFdM / dFdv) * p.maxFiberVelocity;
  }
  return e;
}

/** A rigid tendon's fiber: the tendon at its slack length (calcFiberLength). */
function fiberLengthFromSlackTendon(p: MillardParams, mtuLength: number): number {
  const along = mtuLength - p.tendonSlackLength;
  if (along >= p.pennationMinimumFiberLengthAlongTendon) {
    const h = p.parallelogramHeight;
    return Math.sqrt(h * h + along * along);
  }
  return p.pennationMinimumFiberLength;
}

/**
 * The damped equation's root when OpenSim's Newton iteration stalls: the residual a f_L f_V(v) + f_PE + beta v -
 * f_SE / cos(phi) increases with v (f_V' >= 0, beta > 0), so a bracket found by doubling holds exactly one root.
 */
function solveDampedBracketed(
  p: MillardParams,
  a: number,
  fal: number,
  fpe: number,
  fse: number,
  cosPhi: number,
  start: number,
): number {
  const fvC = p.forceVelocity;
  const beta = p.fiberDamping;
  const target = fse / cosPhi - fpe;
  const g = (v: number) => a * fal * fvC.value(v) + beta * v - target;
  let lo = Number.isFinite(start) ? start : 0;
  let hi = lo;
  let glo = g(lo);
  let ghi = glo;
  let width = 1;
  while (glo > 0) {
    hi = lo;
    ghi = glo;
    lo -= width;
    width *= 2;
    glo = g(lo);
  }
  while (ghi < 0) {
    lo = hi;
    glo = ghi;
    hi += width;
    width *= 2;
    ghi = g(hi);
  }
  for (let i = 0; i < 200 && hi - lo > 1e-15 * Math.max(1, Math.abs(lo)); i++) {
    // Regula falsi step, bisection when it stalls near a bracket end.
    let mid = lo - (glo * (hi - lo)) / (ghi - glo);
    if (!(mid > lo + 0.01 * (hi - lo) && mid < hi - 0.01 * (hi - lo))) mid = 0.5 * (lo + hi);
    const gm = g(mid);
    if (gm === 0) return mid;
    if (gm < 0) {
      lo = mid;
      glo = gm;
    } else {
      hi = mid;
      ghi = gm;
    }
  }
  return 0.5 * (lo + hi);
}
