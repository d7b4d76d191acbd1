// Reads tests/fixtures/opensim/degroote.json (scripts/reference/degroote.py): gait2392's Thelen muscles as OpenSim
// 4.6's DeGrooteFregly2016Muscle.replaceMuscles converted them, and states of the converted model.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import type { DeGrooteMuscle } from '../../src/model/schema.ts';

export interface ConvertedJson {
  class: string;
  max_isometric_force: number;
  optimal_fiber_length: number;
  tendon_slack_length: number;
  pennation_angle_at_optimal: number;
  max_contraction_velocity: number;
  activation_time_constant: number;
  deactivation_time_constant: number;
  default_activation: number;
  default_normalized_tendon_force: number;
  active_force_width_scale: number;
  fiber_damping: number;
  ignore_passive_fiber_force: boolean;
  passive_fiber_strain_at_one_norm_force: number;
  tendon_strain_at_one_norm_force: number;
  tendon_compliance_dynamics_mode: 'explicit' | 'implicit';
  activation_dynamics_smoothing: number;
  ignore_tendon_compliance: boolean;
  ignore_activation_dynamics: boolean;
  min_control: number | null;
  max_control: number | null;
  applies_force: boolean;
}
export interface DeGrooteState {
  muscle: string;
  activation: number;
  normalized_tendon_force: number;
  mtu_length: number;
  excitation: number;
  equilibrium_normalized_tendon_force?: number;
  normalized_tendon_force_derivative?: number;
}
export interface DeGrooteFixture {
  opensim_version: string;
  converted: Record<string, ConvertedJson>;
  groups: string[];
  states: DeGrooteState[];
  results: Record<string, number>[];
}

export const deGrooteFixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/degroote.json', import.meta.url)), 'utf8'),
) as DeGrooteFixture;

/** The schema entry of a converted muscle as OpenSim reported it (labels and path are placeholders). */
export function deGrooteMuscleOf(name: string, mode?: 'explicit' | 'implicit'): DeGrooteMuscle {
  const j = deGrooteFixture.converted[name]!;
  return {
    model: 'DeGrooteFregly2016Muscle',
    name,
    label: name,
    side: 'r',
    groups: ['hip_flexor'],
    maxIsometricForce: j.max_isometric_force,
    optimalFiberLength: j.optimal_fiber_length,
    tendonSlackLength: j.tendon_slack_length,
    pennationAngleAtOptimal: j.pennation_angle_at_optimal,
    maxContractionVelocity: j.max_contraction_velocity,
    activationTimeConstant: j.activation_time_constant,
    deactivationTimeConstant: j.deactivation_time_constant,
    defaultActivation: j.default_activation,
    defaultNormalizedTendonForce: j.default_normalized_tendon_force,
    activeForceWidthScale: j.active_force_width_scale,
    fiberDamping: j.fiber_damping,
    ignorePassiveFiberForce: j.ignore_passive_fiber_force,
    passiveFiberStrainAtOneNormForce: j.passive_fiber_strain_at_one_norm_force,
    tendonStrainAtOneNormForce: j.tendon_strain_at_one_norm_force,
    tendonComplianceDynamicsMode: mode ?? j.tendon_compliance_dynamics_mode,
    activationDynamicsSmoothing: j.activation_dynamics_smoothing,
    ignoreTendonCompliance: j.ignore_tendon_compliance,
    ignoreActivationDynamics: j.ignore_activation_dynamics,
    ...(j.min_control === null ? {} : { minControl: j.min_control }),
    ...(j.max_control === null ? {} : { maxControl: j.max_control }),
    path: [],
  };
}
