// Reads tests/fixtures/opensim/millard.json (scripts/reference/millard.py) and builds each muscle's schema entry
// from the properties OpenSim reported, so the tests need neither OpenSim nor the .osim.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import type { MillardMuscle } from '../../src/model/schema.ts';

interface CurveSample {
  x: number[];
  value: number[];
  slope: number[];
}
export interface MillardFixture {
  opensim_version: string;
  muscle_parameters: Record<string, MillardParametersJson>;
  muscle_properties: Record<string, Record<string, number>>;
  curves: Record<string, CurveSample> & { muscle: string };
  groups: string[];
  states: {
    muscle: string;
    activation: number;
    fiber_length: number;
    mtu_length: number;
    equilibrium_fiber_length?: number;
  }[];
  results: Record<string, number>[];
}
interface MillardParametersJson {
  max_isometric_force: number;
  optimal_fiber_length: number;
  tendon_slack_length: number;
  pennation_angle_at_optimal: number;
  max_contraction_velocity: number;
  activation_time_constant: number;
  deactivation_time_constant: number;
  minimum_activation: number;
  maximum_pennation_angle: number;
  fiber_damping: number;
  default_activation: number;
  ignore_tendon_compliance: boolean;
  ignore_activation_dynamics: boolean;
  active_force_length_curve: Record<string, number>;
  force_velocity_curve: Record<string, number>;
  fiber_force_length_curve: Record<string, number>;
  tendon_force_length_curve: Record<string, number>;
}

export const millardFixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/millard.json', import.meta.url)), 'utf8'),
) as MillardFixture;

/** The schema entry of a fixture muscle (path and labels are placeholders: the muscle model never reads them). */
export function millardMuscleOf(name: string): MillardMuscle {
  const j = millardFixture.muscle_parameters[name]!;
  const fal = j.active_force_length_curve;
  const fv = j.force_velocity_curve;
  return {
    model: 'Millard2012EquilibriumMuscle',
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
    minimumActivation: j.minimum_activation,
    maximumPennationAngle: j.maximum_pennation_angle,
    fiberDamping: j.fiber_damping,
    defaultActivation: j.default_activation,
    ignoreTendonCompliance: j.ignore_tendon_compliance,
    ignoreActivationDynamics: j.ignore_activation_dynamics,
    activeForceLengthCurve: {
      minNormActiveFiberLength: fal.min_norm_active_fiber_length!,
      transitionNormFiberLength: fal.transition_norm_fiber_length!,
      maxNormActiveFiberLength: fal.max_norm_active_fiber_length!,
      shallowAscendingSlope: fal.shallow_ascending_slope!,
      minimumValue: fal.minimum_value!,
    },
    forceVelocityCurve: {
      concentricSlopeAtVmax: fv.concentric_slope_at_vmax!,
      concentricSlopeNearVmax: fv.concentric_slope_near_vmax!,
      isometricSlope: fv.isometric_slope!,
      eccentricSlopeAtVmax: fv.eccentric_slope_at_vmax!,
      eccentricSlopeNearVmax: fv.eccentric_slope_near_vmax!,
      maxEccentricVelocityForceMultiplier: fv.max_eccentric_velocity_force_multiplier!,
      concentricCurviness: fv.concentric_curviness!,
      eccentricCurviness: fv.eccentric_curviness!,
    },
    fiberForceLengthCurve: {
      strainAtZeroForce: j.fiber_force_length_curve.strain_at_zero_force!,
      strainAtOneNormForce: j.fiber_force_length_curve.strain_at_one_norm_force!,
    },
    tendonForceLengthCurve: { strainAtOneNormForce: j.tendon_force_length_curve.strain_at_one_norm_force! },
    path: [],
  };
}
