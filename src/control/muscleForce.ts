// Muscle force as static optimisation sees it: linear in activation, F(a) = passive + a * gain (N, along the
// tendon), for the state the muscle is in. Two versions:
// - the OpenSim 4.6 StaticOptimization one, to compare with it: fOpt = Muscle::
//   calcInextensibleTendonActiveFiberForce(s, 1) (StaticOptimizationTarget::prepareToOptimize), which for
//   Thelen2003Muscle is F_max f_L cos(phi) with the fiber placed by a rigid tendon at its slack length (measured:
//   equal to 2e-16 for all 92 gait2392 muscles at a pose whose fiber states were equilibrated elsewhere, i.e. it
//   ignores the fiber-length state), f_V = 1 at zero speed, and no passive force (the analysis overrides each
//   muscle's force with a * fOpt: StaticOptimizationTarget::computeAcceleration);
// - the controller's: the simulation's muscle held at its current fiber length (the tendon carries what the
//   fiber does once the fiber stops moving: F = (a f_L + f_PE) cos(phi) F_max), with the section 4.1 rules the
//   simulation applies (f_L floor, no force outside the MTU range, the fiber no shorter than its minimum).
//   The last one caps the force: a fiber at its minimum length leaves the tendon at most
//   L_MTU - L_min cos(phi), so no activation can pull harder than the tendon force there (a hamstring of a
//   flexed knee can be slack at any activation). The cap becomes an upper bound on the activation.
import { cos } from '../model/math/libm.ts';
import { activeForceLength, passiveForceLength, tendonForceLength } from '../model/muscle/curves.ts';
import { forceVelocityMultiplier } from '../model/muscle/forceVelocity.ts';
import type { MuscleModel, MuscleModelOutput } from '../model/muscle/model.ts';
import type { MuscleParams } from '../model/muscle/params.ts';
import { cosPennation, fiberLengthFromTendon } from '../model/muscle/pennation.ts';
import { ACTIVE_FORCE_LENGTH_FLOOR, type MuscleRules } from '../model/muscle/rules.ts';
import { isForceless, minimumFiberLength } from '../model/muscle/thelen.ts';

/** Per-muscle F(a) = passive[i] + a * gain[i] (N) for a up to maxActivation[i], beyond which it grows no more. */
export interface LinearForces {
  readonly passive: Float64Array;
  readonly gain: Float64Array;
  readonly maxActivation: Float64Array;
}

export function createLinearForces(n: number): LinearForces {
  return {
    passive: new Float64Array(n),
    gain: new Float64Array(n),
    maxActivation: new Float64Array(n).fill(1),
  };
}

/**
 * OpenSim 4.6 StaticOptimization's muscle i at an MTU length (m): rigid tendon, isometric, no passive force. The
 * tendon is at its slack length unless `tendonLength` (m) says otherwise (the like-for-like comparison puts it
 * where the compliant tendon sits at equilibrium: scripts/reference/static_optimization.py).
 */
export function rigidTendonForce(
  p: MuscleParams,
  mtuLength: number,
  out: LinearForces,
  i: number,
  tendonLength = p.tendonSlackLength,
): void {
  const fiber = fiberLengthFromTendon(p, mtuLength, tendonLength);
  out.passive[i] = 0;
  out.gain[i] =
    p.maxIsometricForce * activeForceLength(p, fiber / p.optimalFiberLength) * cosPennation(p, fiber);
}

/**
 * The simulation's muscles as heldFiberForceAt reads them, per muscle: fiber length (m), MTU length (m), MTU
 * lengthening speed (m/s; null: 0, the isometric force the fiber settles to) and activation.
 */
export interface HeldMuscleStates {
  readonly fiberLengths: ArrayLike<number>;
  readonly mtuLengths: ArrayLike<number>;
  readonly mtuSpeeds: ArrayLike<number> | null;
  readonly activations: ArrayLike<number>;
}

/**
 * The simulation's muscle k at its state (`states`, index k), into `out` at index i: its force with the fiber
 * moving as a rigid tendon would make it (dL_CE/dt = cos(phi) dL_MTU/dt, f_V at the current activation), with
 * the rules the simulation runs under, at no less than the muscle's minimum activation (p.minimumActivation, the
 * floor the muscle clamps its activation to). A muscle that cannot reach even its force at that activation
 * becomes a constant force (gain 0) equal to its cap. Every number comes from an array: V8 boxes each double
 * passed to a call it does not inline (measured 6 KB of garbage a control tick when they were arguments).
 */
export function heldFiberForceAt(
  p: MuscleParams,
  states: HeldMuscleStates,
  k: number,
  rules: MuscleRules,
  out: LinearForces,
  i: number,
): void {
  out.maxActivation[i] = 1;
  const mtuLength = states.mtuLengths[k]!;
  if (isForceless(p, mtuLength, rules)) {
    out.passive[i] = 0;
    out.gain[i] = 0;
    return;
  }
  const minimumActivation = p.minimumActivation;
  const mtuSpeed = states.mtuSpeeds === null ? 0 : states.mtuSpeeds[k]!;
  const lmin = minimumFiberLength(p, rules);
  const fiber = Math.max(states.fiberLengths[k]!, lmin);
  const lceN = fiber / p.optimalFiberLength;
  let fl = activeForceLength(p, lceN);
  if (rules.activeForceLengthFloor && fl < ACTIVE_FORCE_LENGTH_FLOOR) fl = ACTIVE_FORCE_LENGTH_FLOOR;
  const cos = cosPennation(p, fiber);
  const along = p.maxIsometricForce * cos;
  const passive = along * passiveForceLength(p, lceN);
  const a = Math.max(states.activations[k]!, minimumActivation);
  const gain = along * fl * forceVelocityMultiplier(p, a, fl, (mtuSpeed * cos) / p.maxFiberVelocity);
  const cap =
    p.maxIsometricForce *
    tendonForceLength(p, (mtuLength - lmin * cosPennation(p, lmin)) / p.tendonSlackLength);
  if (passive + minimumActivation * gain >= cap) {
    out.passive[i] = cap;
    out.gain[i] = 0;
    return;
  }
  out.passive[i] = passive;
  out.gain[i] = gain;
  if (passive + gain > cap) out.maxActivation[i] = (cap - passive) / gain;
}

/**
 * Muscle k of another muscle model (Millard, De Groote) at its state, into `out` at index i: its force along the
 * tendon linear in activation about the current state, F(a) = cos(phi) (a F_max f_L f_V + F_passive), with the
 * force-velocity multiplier and pennation of the state as the model evaluates it (f_V held: the linearisation
 * the Thelen version makes at the rigid-tendon speed), passive fiber force elastic and damping.
 */
export function modelForceAt(
  model: MuscleModel,
  states: HeldMuscleStates,
  k: number,
  out: LinearForces,
  i: number,
  scratch: MuscleModelOutput,
): void {
  const mtuLength = states.mtuLengths[k]!;
  const mtuSpeed = states.mtuSpeeds === null ? 0 : states.mtuSpeeds[k]!;
  const a = Math.max(states.activations[k]!, model.minControl, model.minimumActivation);
  const e = model.evaluate(
    a,
    model.fiberStateOf(states.fiberLengths[k]!, mtuLength),
    mtuLength,
    mtuSpeed,
    scratch,
  );
  const along = cos(e.pennationAngle);
  out.maxActivation[i] = 1;
  if (!Number.isFinite(e.activeForceLength) || !Number.isFinite(along)) {
    out.passive[i] = 0;
    out.gain[i] = 0;
    return;
  }
  out.passive[i] = along * e.passiveFiberForce;
  out.gain[i] = along * model.maxIsometricForce * e.activeForceLength * e.forceVelocity;
}

const one = {
  fiberLengths: new Float64Array(1),
  mtuLengths: new Float64Array(1),
  mtuSpeeds: new Float64Array(1),
  activations: new Float64Array(1),
};

/**
 * heldFiberForceAt for one muscle given by numbers: at its fiber length (m), at an MTU length (m) lengthening
 * at mtuSpeed (m/s; 0 gives the isometric force the fiber settles to).
 */
export function heldFiberForce(
  p: MuscleParams,
  fiberLength: number,
  mtuLength: number,
  mtuSpeed: number,
  activation: number,
  rules: MuscleRules,
  out: LinearForces,
  i: number,
): void {
  one.fiberLengths[0] = fiberLength;
  one.mtuLengths[0] = mtuLength;
  one.mtuSpeeds[0] = mtuSpeed;
  one.activations[0] = activation;
  heldFiberForceAt(p, one, 0, rules, out, i);
}
