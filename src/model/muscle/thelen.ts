// The Thelen 2003 muscle-tendon state: given activation, fiber length and MTU length, the fiber velocity that
// keeps the fiber (along the tendon) and the tendon in force equilibrium, and the forces. This is OpenSim 4.6's
// Thelen2003Muscle::calcMuscleLengthInfo / calcFiberVelocityInfo / calcMuscleDynamicsInfo, plus the seed
// report's section 4.1 rules when they are switched on.
//
// Equilibrium (eq. 1 with pennation): F_T = (F_CE + F_PE) cos(phi), so the active fiber force is
// F_CE = F_T / cos(phi) - F_PE and eqs. 7-8 (with OpenSim's extrapolation) turn it into v_CE.
import { exp } from '../math/libm.ts';
import { clampActivation } from './activation.ts';
import { type ForceVelocityPartials, normFiberVelocity, normFiberVelocityPartials } from './forceVelocity.ts';
import { type MuscleParams, TENDON_F_TOE, TENDON_K_TOE } from './params.ts';
import { cosPennation, isPennated, pennationAngle } from './pennation.ts';
import {
  ACTIVE_FORCE_LENGTH_FLOOR,
  MIN_NORM_FIBER_LENGTH,
  MTU_MAX_RATIO,
  MTU_MIN_RATIO,
  type MuscleRules,
  SIMULATION_RULES,
} from './rules.ts';

/** What computeMuscleState reports: OpenSim's getters for the same state, SI units. */
export interface MuscleOutput {
  /** getFiberVelocity, m/s (negative shortening). */
  fiberVelocity: number;
  /** getTendonForce, N, along the tendon. */
  tendonForce: number;
  /** getActiveFiberForce, N, along the fiber (a f_L f_V F_max; negative when passive force exceeds the tendon's). */
  activeFiberForce: number;
  /** getPassiveFiberForce, N, along the fiber. */
  passiveFiberForce: number;
  /** getPennationAngle, rad. */
  pennationAngle: number;
  /** getTendonLength, m. */
  tendonLength: number;
  /** getFiberLength, m (the state clamped to the minimum fiber length). */
  fiberLength: number;
  /** getNormalizedFiberLength. */
  normFiberLength: number;
  /** getNormalizedFiberVelocity (v / (v_max L_opt)). */
  normFiberVelocity: number;
  /** The activation used: the given one clamped to [minimum activation, 1]. */
  activation: number;
  /** getActiveForceLengthMultiplier (floored at 0.01 when that rule is on). */
  activeForceLength: number;
  /** getPassiveForceMultiplier. */
  passiveForceLength: number;
  /** getForceVelocityMultiplier. */
  forceVelocity: number;
  /** getFiberForce, N: active + passive along the fiber (0 while the fiber is clamped, as OpenSim). */
  fiberForce: number;
  /** d F_T / d L_T, N/m (the curve's slope; OpenSim's getTendonStiffness reports 0 while the fiber is clamped). */
  tendonStiffness: number;
  /**
   * d(tendon force) / d(MTU length), N/m. From computeMuscleState: the fiber held (= tendon stiffness); from
   * stepMuscle: the step's own, with the fiber's implicit response, for coupling the step to the bodies (with
   * sub-steps, the last sub-step's).
   */
  stepStiffness: number;
  /** The fiber sits at its minimum length and would shorten: its velocity is held at 0 (OpenSim). */
  fiberClamped: boolean;
  /**
   * The section 4.1 MTU-range rule switched the muscle off: every force is 0, while the fiber keeps moving as
   * it would (so it is near equilibrium, not far off it, when the MTU comes back into range).
   */
  forceless: boolean;
}

export function createMuscleOutput(): MuscleOutput {
  return {
    fiberVelocity: 0,
    tendonForce: 0,
    activeFiberForce: 0,
    passiveFiberForce: 0,
    pennationAngle: 0,
    tendonLength: 0,
    fiberLength: 0,
    normFiberLength: 0,
    normFiberVelocity: 0,
    activation: 0,
    activeForceLength: 0,
    passiveForceLength: 0,
    forceVelocity: 0,
    fiberForce: 0,
    tendonStiffness: 0,
    stepStiffness: 0,
    fiberClamped: false,
    forceless: false,
  };
}

/** Internal evaluation record of the fiber equation; one per caller, reused. */
export class FiberEval {
  /** Clamped activation. */
  a = 0;
  /** Clamped fiber length, m. */
  lce = 0;
  cosPhi = 1;
  tendonLength = 0;
  fse = 0;
  fal = 0;
  fpe = 0;
  /** a f_L as used in eqs. 7-8. */
  afl = 0;
  /** Active fiber force a f_L f_V, normalised. */
  force = 0;
  dlceN = 0;
  /** Fiber velocity, m/s (0 when clamped). */
  velocity = 0;
  /** d velocity / d fiber length, 1/s (only when partials were asked for and the fiber is free). */
  dvdL = 0;
  /** d velocity / d MTU length, 1/s (same). */
  dvdM = 0;
  /** d force / d fiber length and d (a f_L) / d fiber length, 1/m (with partials, fiber free). */
  dForceDL = 0;
  dAflDL = 0;
  /** Normalised tendon stiffness d f_SE / d tlN. */
  dfse = 0;
  clamped = false;
  forceless = false;
  readonly fv: ForceVelocityPartials = { dForce: 0, dActiveLimit: 0 };
}

/** Smallest a f_L used in eqs. 7-8: keeps far-off states (f_L underflowing to 0) finite instead of NaN. */
const MIN_ACTIVE_LIMIT = 1e-300;

/** The fiber's lower bound: OpenSim's minimum fiber length, and 0.5 L_opt when that rule is on. */
export function minimumFiberLength(p: MuscleParams, rules: MuscleRules): number {
  return rules.minFiberLength
    ? Math.max(p.minimumFiberLength, MIN_NORM_FIBER_LENGTH * p.optimalFiberLength)
    : p.minimumFiberLength;
}

/** Whether the MTU-range rule switches the muscle off at this MTU length. */
export function isForceless(p: MuscleParams, mtuLength: number, rules: MuscleRules): boolean {
  return (
    rules.mtuRange &&
    (mtuLength < MTU_MIN_RATIO * p.restMtuLength || mtuLength > MTU_MAX_RATIO * p.restMtuLength)
  );
}

/**
 * Evaluates the fiber equation at one state into `e`. With `partials`, also d v / d L_CE and d v / d L_MTU
 * (for the implicit step and equilibrium solvers).
 */
export function evaluateFiber(
  p: MuscleParams,
  activation: number,
  fiberLength: number,
  mtuLength: number,
  rules: MuscleRules,
  partials: boolean,
  e: FiberEval,
): void {
  const ofl = p.optimalFiberLength;
  const tsl = p.tendonSlackLength;
  const lmin = minimumFiberLength(p, rules);
  const a = clampActivation(p, activation);
  const lce = Math.max(fiberLength, lmin);
  const cosPhi = cosPennation(p, lce);
  const tl = mtuLength - lce * cosPhi;
  const tlN = tl / tsl;
  const lceN = lce / ofl;
  // The curves of curves.ts with each exponential computed once for value and slope (hot path).
  let fse = 0;
  let dfse = 0;
  const strain = tlN - 1;
  if (strain > p.eToe) {
    fse = p.kLin * (strain - p.eToe) + TENDON_F_TOE;
    dfse = p.kLin;
  } else if (strain > 0) {
    const x = exp((TENDON_K_TOE * strain) / p.eToe);
    fse = p.toeScale * (x - 1);
    dfse = p.toeScale * (TENDON_K_TOE / p.eToe) * x;
  }
  const dl = lceN - 1;
  let fal = exp((-dl * dl) / p.kShapeActive);
  let dfal = ((-2 * dl) / p.kShapeActive) * fal;
  if (rules.activeForceLengthFloor && fal < ACTIVE_FORCE_LENGTH_FLOOR) {
    fal = ACTIVE_FORCE_LENGTH_FLOOR;
    dfal = 0;
  }
  let fpe = 0;
  let dfpe = 0;
  if (lceN > 1) {
    const k = p.kShapePassive / p.fmaxMuscleStrain;
    const x = exp(k * dl);
    fpe = (x - 1) * p.passiveScale;
    dfpe = k * x * p.passiveScale;
  }
  const force = fse / cosPhi - fpe;
  let afl = a * fal;
  if (afl < MIN_ACTIVE_LIMIT) afl = MIN_ACTIVE_LIMIT;
  const dlceN = partials
    ? normFiberVelocityPartials(p, a, afl, force, e.fv)
    : normFiberVelocity(p, a, afl, force);
  e.a = a;
  e.lce = lce;
  e.cosPhi = cosPhi;
  e.tendonLength = tl;
  e.fse = fse;
  e.fal = fal;
  e.fpe = fpe;
  e.afl = afl;
  e.force = force;
  e.dlceN = dlceN;
  e.forceless = isForceless(p, mtuLength, rules);
  e.clamped = fiberLength <= lmin && dlceN <= 0;
  e.velocity = e.clamped ? 0 : dlceN * p.maxFiberVelocity;
  e.dfse = dfse;
  e.dvdL = 0;
  e.dvdM = 0;
  e.dForceDL = 0;
  e.dAflDL = 0;
  if (!partials || e.clamped) return;
  // d(F_T / cos)/dL and dL_T/dL: L_T = L_MTU - sqrt(L^2 - h^2) below the pennation cap, so dL_T/dL = -1/cos
  // and d(1/cos)/dL = -(h/L)^2 / (L cos^3).
  let dInvCos = 0;
  if (isPennated(p)) {
    const s = p.parallelogramHeight / lce;
    dInvCos = (-s * s) / (lce * cosPhi * cosPhi * cosPhi);
  }
  const dfseDL = (dfse / tsl) * (-1 / cosPhi); // per metre of fiber
  const dForceDL = dfseDL / cosPhi + fse * dInvCos - dfpe / ofl;
  const dAflDL = (a * dfal) / ofl;
  e.dForceDL = dForceDL;
  e.dAflDL = dAflDL;
  const dDlceN = e.fv.dForce * dForceDL + e.fv.dActiveLimit * dAflDL;
  e.dvdL = dDlceN * p.maxFiberVelocity;
  e.dvdM = ((e.fv.dForce * dfse) / (tsl * cosPhi)) * p.maxFiberVelocity;
}

const scratch = new FiberEval();

/** Fills `out` from an evaluated record (shared by computeMuscleState and stepMuscle). */
export function fillOutput(p: MuscleParams, e: FiberEval, out: MuscleOutput): void {
  const fiso = p.maxIsometricForce;
  out.fiberLength = e.lce;
  out.normFiberLength = e.lce / p.optimalFiberLength;
  out.pennationAngle = pennationAngle(p, e.lce);
  out.tendonLength = e.tendonLength;
  out.activation = e.a;
  out.activeForceLength = e.fal;
  out.passiveForceLength = e.fpe;
  out.fiberClamped = e.clamped;
  out.forceless = e.forceless;
  if (e.forceless) {
    out.fiberVelocity = e.velocity;
    out.normFiberVelocity = e.clamped ? 0 : e.dlceN;
    out.tendonForce = 0;
    out.activeFiberForce = 0;
    out.passiveFiberForce = 0;
    out.forceVelocity = e.clamped ? 1 : e.force / e.afl;
    out.fiberForce = 0;
    out.tendonStiffness = 0;
    out.stepStiffness = 0;
    return;
  }
  out.tendonForce = e.fse * fiso;
  out.passiveFiberForce = e.fpe * fiso;
  out.tendonStiffness = (e.dfse * fiso) / p.tendonSlackLength;
  out.stepStiffness = out.tendonStiffness;
  if (e.clamped) {
    // OpenSim: a clamped fiber has zero velocity, f_V = 1, and produces no fiber force.
    out.fiberVelocity = 0;
    out.normFiberVelocity = 0;
    out.forceVelocity = 1;
    out.activeFiberForce = 0;
    out.fiberForce = 0;
    return;
  }
  out.fiberVelocity = e.velocity;
  out.normFiberVelocity = e.dlceN;
  const fv = e.force / e.afl;
  out.forceVelocity = fv;
  out.activeFiberForce = e.afl * fv * fiso;
  out.fiberForce = out.activeFiberForce + out.passiveFiberForce;
}

/**
 * The muscle's state for an activation, fiber length (m) and MTU length (m): exactly what OpenSim's
 * Thelen2003Muscle getters return for the same state when `rules` is OPENSIM_RULES.
 */
export function computeMuscleState(
  p: MuscleParams,
  activation: number,
  fiberLength: number,
  mtuLength: number,
  out: MuscleOutput,
  rules: MuscleRules = SIMULATION_RULES,
): MuscleOutput {
  evaluateFiber(p, activation, fiberLength, mtuLength, rules, false, scratch);
  fillOutput(p, scratch, out);
  return out;
}
