// Per-muscle constants of OpenSim 4.6's Millard2012EquilibriumMuscle, computed once from the model's properties as
// Millard2012EquilibriumMuscle::extendFinalizeFromProperties does (damped or classic model, curve adjustments,
// the inverse force-velocity curve, the minimum fiber length), so the hot path does no per-muscle work.
import { acos, asin as asinOf, cos, sin } from '../../math/libm.ts';
import type { MillardMuscle } from '../../schema.ts';
import type { SmoothSegmentedCurve } from './bezier.ts';
import {
  activeForceLengthCurve,
  type ForceVelocityProps,
  fiberForceLengthCurve,
  forceVelocityCurve,
  forceVelocityInverseCurve,
  SIGNIFICANT_REAL,
  tendonForceLengthCurve,
} from './curves.ts';

/** OpenSim 4.6 Muscle::constructProperties defaults for what a muscle element may leave out. */
export const MUSCLE_DEFAULTS = Object.freeze({
  /** pennation_angle_at_optimal (Muscle.cpp). */
  pennationAngleAtOptimal: 0,
  /** max_contraction_velocity, L_opt/s (Muscle.cpp). */
  maxContractionVelocity: 10,
  /** ignore_tendon_compliance (Muscle.cpp). */
  ignoreTendonCompliance: false,
  /** ignore_activation_dynamics (Muscle.cpp). */
  ignoreActivationDynamics: false,
  /** min_control and max_control: Muscle::constructProperties sets 0 and 1 (Actuator's are unbounded). */
  minControl: 0,
  maxControl: 1,
});

/** OpenSim 4.6 Millard2012EquilibriumMuscle::constructProperties defaults. */
export const MILLARD_DEFAULTS = Object.freeze({
  /** fiber_damping: the damped model by default (Millard2012EquilibriumMuscle.cpp). */
  fiberDamping: 0.1,
  /** default_activation (Millard2012EquilibriumMuscle.cpp). */
  defaultActivation: 0.05,
  /** activation_time_constant, s (Millard2012EquilibriumMuscle.cpp). */
  activationTimeConstant: 0.01,
  /** deactivation_time_constant, s (Millard2012EquilibriumMuscle.cpp). */
  deactivationTimeConstant: 0.04,
  /** minimum_activation (Millard2012EquilibriumMuscle.cpp). */
  minimumActivation: 0.01,
  /** maximum_pennation_angle = acos(0.1) (Millard2012EquilibriumMuscle.cpp). */
  maximumPennationAngle: acos(0.1),
});

/** Below this damping coefficient OpenSim switches to the undamped (classic Hill) model and sets it to 0. */
export const MIN_NONZERO_DAMPING_COEFFICIENT = 0.001;
/** SimTK::Eps: the pennation model only pennates above this optimal angle. */
const EPS = 2.220446049250313e-16;

export interface MillardParams {
  readonly name: string;
  /** F_max, N. */
  readonly maxIsometricForce: number;
  /** L_opt, m. */
  readonly optimalFiberLength: number;
  /** L_slack, m. */
  readonly tendonSlackLength: number;
  /** v_max, L_opt/s. */
  readonly maxContractionVelocity: number;
  /** v_max L_opt, m/s. */
  readonly maxFiberVelocity: number;
  readonly pennationAngleAtOptimal: number;
  readonly maximumPennationAngle: number;
  /** The pennation model pennates (optimal angle > SimTK::Eps). */
  readonly pennated: boolean;
  /** L_opt sin(pennation at optimal), m. */
  readonly parallelogramHeight: number;
  readonly maximumSinPennation: number;
  /** MuscleFixedWidthPennationModel's own minimum fiber length, m. */
  readonly pennationMinimumFiberLength: number;
  readonly pennationMinimumFiberLengthAlongTendon: number;
  /** The muscle's minimum fiber length: max(SignificantReal, active-curve minimum L_opt, pennation's), m. */
  readonly minimumFiberLength: number;
  readonly minimumFiberLengthAlongTendon: number;
  /** fiber_damping in use (0 below MIN_NONZERO_DAMPING_COEFFICIENT). */
  readonly fiberDamping: number;
  readonly useFiberDamping: boolean;
  readonly ignoreTendonCompliance: boolean;
  readonly ignoreActivationDynamics: boolean;
  /** minimum_activation in use. */
  readonly minimumActivation: number;
  readonly activationTimeConstant: number;
  readonly deactivationTimeConstant: number;
  readonly defaultActivation: number;
  readonly activeForceLength: SmoothSegmentedCurve;
  readonly forceVelocity: SmoothSegmentedCurve;
  readonly forceVelocityInverse: SmoothSegmentedCurve;
  readonly fiberForceLength: SmoothSegmentedCurve;
  readonly tendonForceLength: SmoothSegmentedCurve;
}

/** Curves by their properties: gait2392's 92 muscles share one set (building one costs ~0.1 ms). */
const curveCache = new Map<string, SmoothSegmentedCurve>();
function cached(kind: string, props: object, build: () => SmoothSegmentedCurve): SmoothSegmentedCurve {
  const key = `${kind}:${JSON.stringify(props)}`;
  let c = curveCache.get(key);
  if (!c) {
    c = build();
    curveCache.set(key, c);
  }
  return c;
}

/** The constants of one muscle. Throws (naming the muscle) on values OpenSim rejects. */
export function millardParams(m: MillardMuscle): MillardParams {
  if (!(m.tendonSlackLength > 0) && !m.ignoreTendonCompliance) {
    throw new Error(
      `Millard2012EquilibriumMuscle ${m.name}: tendon_slack_length ${m.tendonSlackLength} with a compliant tendon (a rigid one, ignore_tendon_compliance, may be 0)`,
    );
  }
  try {
    return build(m);
  } catch (e) {
    throw new Error(`${m.name}: ${e instanceof Error ? e.message : String(e)}`);
  }
}

function build(m: MillardMuscle): MillardParams {
  const damping = m.fiberDamping < MIN_NONZERO_DAMPING_COEFFICIENT ? 0 : m.fiberDamping;
  const useDamping = damping >= MIN_NONZERO_DAMPING_COEFFICIENT;
  const fvIn = m.forceVelocityCurve;
  let conSlopeAtVmax = fvIn.concentricSlopeAtVmax;
  let eccSlopeAtVmax = fvIn.eccentricSlopeAtVmax;
  const conSlopeNearVmax = fvIn.concentricSlopeNearVmax;
  const eccSlopeNearVmax = fvIn.eccentricSlopeNearVmax;
  const sqrtEps = Math.sqrt(EPS);
  if (conSlopeNearVmax < sqrtEps)
    throw new Error('concentric_slope_near_vmax cannot be less than SimTK::SqrtEps');
  if (eccSlopeNearVmax < sqrtEps)
    throw new Error('eccentric_slope_near_vmax cannot be less than SimTK::SqrtEps');
  let falMin = m.activeForceLengthCurve.minimumValue;
  let minimumActivation = m.minimumActivation;
  if (!m.ignoreTendonCompliance && !useDamping) {
    // Classic Hill model with an elastic tendon: keep away from the singularities of its state derivative.
    if (minimumActivation < 0.01)
      throw new Error('minimum_activation cannot be less than 0.01 in the classic Hill model');
    if (falMin < 0.1) falMin = 0.1;
    if (conSlopeAtVmax < conSlopeNearVmax * 0.5) conSlopeAtVmax = conSlopeNearVmax * 0.5;
    if (eccSlopeAtVmax < eccSlopeNearVmax * 0.5) eccSlopeAtVmax = eccSlopeNearVmax * 0.5;
  } else {
    minimumActivation = Math.min(Math.max(minimumActivation, 0), 1);
    if (falMin > 0) falMin = 0;
    if (conSlopeAtVmax > 0) conSlopeAtVmax = 0;
    if (eccSlopeAtVmax > 0) eccSlopeAtVmax = 0;
    if (minimumActivation < 0) throw new Error('minimum_activation cannot be less than zero');
  }
  const falProps = { ...m.activeForceLengthCurve, minimumValue: falMin };
  const fvProps: ForceVelocityProps = {
    ...fvIn,
    concentricSlopeAtVmax: conSlopeAtVmax,
    eccentricSlopeAtVmax: eccSlopeAtVmax,
  };
  // The inverse curve always has finite end slopes, half the near ones (Millard2012EquilibriumMuscle.cpp).
  const fvInvProps: ForceVelocityProps = {
    ...fvIn,
    concentricSlopeAtVmax: conSlopeNearVmax * 0.5,
    eccentricSlopeAtVmax: eccSlopeNearVmax * 0.5,
  };
  const fpeProps = m.fiberForceLengthCurve;
  const fseProps = m.tendonForceLengthCurve;

  // MuscleFixedWidthPennationModel::extendFinalizeFromProperties.
  const ofl = m.optimalFiberLength;
  const pen = m.pennationAngleAtOptimal;
  const maxPen = m.maximumPennationAngle;
  if (pen < 0 || pen > Math.PI / 2 - SIGNIFICANT_REAL)
    throw new Error('pennation_angle_at_optimal must lie in [0, pi/2)');
  if (maxPen < 0 || maxPen > Math.PI / 2) throw new Error('maximum_pennation_angle must lie in [0, pi/2]');
  const height = ofl * sin(pen);
  const maxSin = sin(maxPen);
  const penMin = maxPen > SIGNIFICANT_REAL ? height / maxSin : ofl * 0.01;
  const penMinAlong = penMin * cos(maxPen);
  const minimumFiberLength = Math.max(
    SIGNIFICANT_REAL,
    Math.max(falProps.minNormActiveFiberLength * ofl, penMin),
  );
  const p = {
    pennated: pen > EPS,
    parallelogramHeight: height,
    maximumSinPennation: maxSin,
    maximumPennationAngle: maxPen,
    pennationMinimumFiberLength: penMin,
  };
  const phiMin = pennationAngleOf(p, minimumFiberLength);
  return {
    name: m.name,
    maxIsometricForce: m.maxIsometricForce,
    optimalFiberLength: ofl,
    tendonSlackLength: m.tendonSlackLength,
    maxContractionVelocity: m.maxContractionVelocity,
    maxFiberVelocity: m.maxContractionVelocity * ofl,
    pennationAngleAtOptimal: pen,
    maximumPennationAngle: maxPen,
    pennated: p.pennated,
    parallelogramHeight: height,
    maximumSinPennation: maxSin,
    pennationMinimumFiberLength: penMin,
    pennationMinimumFiberLengthAlongTendon: penMinAlong,
    minimumFiberLength,
    minimumFiberLengthAlongTendon: minimumFiberLength * cos(phiMin),
    fiberDamping: damping,
    useFiberDamping: useDamping,
    ignoreTendonCompliance: m.ignoreTendonCompliance,
    ignoreActivationDynamics: m.ignoreActivationDynamics,
    minimumActivation,
    activationTimeConstant: m.activationTimeConstant,
    deactivationTimeConstant: m.deactivationTimeConstant,
    defaultActivation: m.defaultActivation,
    activeForceLength: cached('fal', falProps, () => activeForceLengthCurve(falProps)),
    forceVelocity: cached('fv', fvProps, () => forceVelocityCurve(fvProps)),
    forceVelocityInverse: cached('fvInv', fvInvProps, () => forceVelocityInverseCurve(fvInvProps)),
    fiberForceLength: cached('fpe', fpeProps, () => fiberForceLengthCurve(fpeProps)),
    tendonForceLength: cached('fse', fseProps, () => tendonForceLengthCurve(fseProps)),
  };
}

type PennationShape = Pick<
  MillardParams,
  | 'pennated'
  | 'parallelogramHeight'
  | 'maximumSinPennation'
  | 'maximumPennationAngle'
  | 'pennationMinimumFiberLength'
>;

/** MuscleFixedWidthPennationModel::calcPennationAngle (asin(h / L), capped at the maximum). */
export function pennationAngleOf(p: PennationShape, fiberLength: number): number {
  if (!p.pennated) return 0;
  if (fiberLength > p.pennationMinimumFiberLength) {
    const s = p.parallelogramHeight / fiberLength;
    return s < p.maximumSinPennation ? asinOf(s) : p.maximumPennationAngle;
  }
  return p.maximumPennationAngle;
}

/** MuscleFixedWidthPennationModel::calcFiberLength: the fiber that fills the MTU beside a tendon of that length. */
export function fiberLengthFromTendon(p: MillardParams, mtuLength: number, tendonLength: number): number {
  const along = mtuLength - tendonLength;
  if (along >= p.pennationMinimumFiberLengthAlongTendon) {
    const h = p.parallelogramHeight;
    return Math.sqrt(h * h + along * along);
  }
  return p.pennationMinimumFiberLength;
}
