// Per-muscle constants of OpenSim 4.6's DeGrooteFregly2016Muscle, computed once from its properties.
import { sin } from '../../math/libm.ts';
import type { DeGrooteMuscle } from '../../schema.ts';
import { passiveOffset, tendonStiffnessParameter } from './curves.ts';

/** OpenSim 4.6 DeGrooteFregly2016Muscle::constructProperties. */
export const DEGROOTE_DEFAULTS = Object.freeze({
  /** activation_time_constant, s (DeGrooteFregly2016Muscle.cpp). */
  activationTimeConstant: 0.015,
  /** deactivation_time_constant, s (DeGrooteFregly2016Muscle.cpp). */
  deactivationTimeConstant: 0.06,
  /** default_activation (DeGrooteFregly2016Muscle.cpp). */
  defaultActivation: 0.5,
  /** default_normalized_tendon_force (DeGrooteFregly2016Muscle.cpp). */
  defaultNormalizedTendonForce: 0.5,
  /** active_force_width_scale (DeGrooteFregly2016Muscle.cpp). */
  activeForceWidthScale: 1.0,
  /** fiber_damping (DeGrooteFregly2016Muscle.cpp). */
  fiberDamping: 0.0,
  /** ignore_passive_fiber_force (DeGrooteFregly2016Muscle.cpp). */
  ignorePassiveFiberForce: false,
  /** passive_fiber_strain_at_one_norm_force (DeGrooteFregly2016Muscle.cpp). */
  passiveFiberStrainAtOneNormForce: 0.6,
  /** tendon_strain_at_one_norm_force (DeGrooteFregly2016Muscle.cpp). */
  tendonStrainAtOneNormForce: 0.049,
  /** tendon_compliance_dynamics_mode (DeGrooteFregly2016Muscle.cpp). */
  tendonComplianceDynamicsMode: 'explicit' as 'explicit' | 'implicit',
  /** activation_dynamics_smoothing: the published model's (DeGrooteFregly2016Muscle.cpp; 10 is recommended). */
  activationDynamicsSmoothing: 0.1,
});

export interface DeGrooteParams {
  readonly name: string;
  readonly maxIsometricForce: number;
  readonly optimalFiberLength: number;
  readonly tendonSlackLength: number;
  readonly maxContractionVelocity: number;
  /** v_max L_opt, m/s. */
  readonly maxFiberVelocity: number;
  readonly pennationAngleAtOptimal: number;
  /** L_opt sin(pennation at optimal), the fixed fiber width, m. */
  readonly fiberWidth: number;
  readonly squareFiberWidth: number;
  readonly activationTimeConstant: number;
  readonly deactivationTimeConstant: number;
  readonly activationDynamicsSmoothing: number;
  readonly activeForceWidthScale: number;
  readonly fiberDamping: number;
  readonly ignorePassiveFiberForce: boolean;
  readonly passiveFiberStrainAtOneNormForce: number;
  readonly passiveOffset: number;
  readonly passiveDenominator: number;
  readonly tendonStrainAtOneNormForce: number;
  /** kT. */
  readonly tendonStiffness: number;
  readonly explicitTendonDynamics: boolean;
  readonly ignoreTendonCompliance: boolean;
  readonly ignoreActivationDynamics: boolean;
  readonly defaultActivation: number;
  readonly defaultNormalizedTendonForce: number;
  /** Excitation bounds (unbounded: +-Infinity). */
  readonly minControl: number;
  readonly maxControl: number;
}

/** The constants of one muscle; throws, naming the muscle, on values OpenSim 4.6 rejects. */
export function deGrooteParams(m: DeGrooteMuscle): DeGrooteParams {
  const fail = (what: string) => {
    throw new Error(`${m.name}: ${what}`);
  };
  if (!(m.activationTimeConstant > 0)) fail('activation_time_constant must be greater than zero');
  if (!(m.deactivationTimeConstant > 0)) fail('deactivation_time_constant must be greater than zero');
  if (!(m.activeForceWidthScale >= 1)) fail('active_force_width_scale must be at least 1');
  if (!(m.fiberDamping >= 0)) fail('fiber_damping must be at least 0');
  if (!(m.passiveFiberStrainAtOneNormForce > 0)) fail('passive_fiber_strain_at_one_norm_force must be > 0');
  if (!(m.tendonStrainAtOneNormForce > 0)) fail('tendon_strain_at_one_norm_force must be > 0');
  if (!(m.activationDynamicsSmoothing > 0)) fail('activation_dynamics_smoothing must be > 0');
  if (m.pennationAngleAtOptimal < 0 || m.pennationAngleAtOptimal > Math.PI / 2 - 2.0097183471152322e-14) {
    fail('pennation_angle_at_optimal must lie in [0, pi/2)');
  }
  const ofl = m.optimalFiberLength;
  const w = ofl * sin(m.pennationAngleAtOptimal);
  const passive = passiveOffset(m.passiveFiberStrainAtOneNormForce);
  return {
    name: m.name,
    maxIsometricForce: m.maxIsometricForce,
    optimalFiberLength: ofl,
    tendonSlackLength: m.tendonSlackLength,
    maxContractionVelocity: m.maxContractionVelocity,
    maxFiberVelocity: m.maxContractionVelocity * ofl,
    pennationAngleAtOptimal: m.pennationAngleAtOptimal,
    fiberWidth: w,
    squareFiberWidth: w * w,
    activationTimeConstant: m.activationTimeConstant,
    deactivationTimeConstant: m.deactivationTimeConstant,
    activationDynamicsSmoothing: m.activationDynamicsSmoothing,
    activeForceWidthScale: m.activeForceWidthScale,
    fiberDamping: m.fiberDamping,
    ignorePassiveFiberForce: m.ignorePassiveFiberForce,
    passiveFiberStrainAtOneNormForce: m.passiveFiberStrainAtOneNormForce,
    passiveOffset: passive.offset,
    passiveDenominator: passive.denom,
    tendonStrainAtOneNormForce: m.tendonStrainAtOneNormForce,
    tendonStiffness: tendonStiffnessParameter(m.tendonStrainAtOneNormForce),
    explicitTendonDynamics: m.tendonComplianceDynamicsMode === 'explicit',
    ignoreTendonCompliance: m.ignoreTendonCompliance,
    ignoreActivationDynamics: m.ignoreActivationDynamics,
    defaultActivation: m.defaultActivation,
    defaultNormalizedTendonForce: m.defaultNormalizedTendonForce,
    minControl: m.minControl ?? Number.NEGATIVE_INFINITY,
    maxControl: m.maxControl ?? Number.POSITIVE_INFINITY,
  };
}
