// What OpenSim 4.6's DeGrooteFregly2016Muscle::replaceMuscles(model) does to Thelen2003Muscles
// (OpenSim/Actuators/DeGrooteFregly2016Muscle.cpp), on the project's model schema: a default
// DeGrooteFregly2016Muscle that takes the Thelen muscle's default activation, time constants, FmaxMuscleStrain as
// passive_fiber_strain_at_one_norm_force, FmaxTendonStrain as tendon_strain_at_one_norm_force, fiber damping 0
// (Thelen has none); then, as for every muscle class, its name, min/max control, max isometric force, optimal
// fiber length, tendon slack length, pennation angle at optimal, max contraction velocity, the ignore flags and
// the path. Everything else keeps DeGrooteFregly2016Muscle's defaults (explicit tendon dynamics, smoothing 0.1,
// active force width scale 1, default normalized tendon force 0.5).
import { type AnyModel, type DeGrooteMuscle, type Model, type Muscle, muscleClassOf } from '../../schema.ts';
import { MUSCLE_DEFAULTS } from '../millard/params.ts';
import { DEGROOTE_DEFAULTS } from './params.ts';

/**
 * Thelen2003Muscle's default_activation, which replaceMuscles copies (gait2392 leaves it out):
 * ActivationFiberLengthMuscle::constructProperties in OpenSim 4.6 (checked: getDefaultActivation() = 0.05).
 */
export const THELEN_DEFAULT_ACTIVATION = 0.05;

/** One Thelen muscle as replaceMuscles converts it. */
export function deGrooteFromThelen(m: Muscle): DeGrooteMuscle {
  const d = DEGROOTE_DEFAULTS;
  return {
    model: 'DeGrooteFregly2016Muscle',
    name: m.name,
    label: m.label,
    side: m.side,
    groups: m.groups,
    maxIsometricForce: m.maxIsometricForce,
    optimalFiberLength: m.optimalFiberLength,
    tendonSlackLength: m.tendonSlackLength,
    pennationAngleAtOptimal: m.pennationAngleAtOptimal,
    maxContractionVelocity: m.maxContractionVelocity,
    activationTimeConstant: m.activationTimeConstant,
    deactivationTimeConstant: m.deactivationTimeConstant,
    defaultActivation: THELEN_DEFAULT_ACTIVATION,
    defaultNormalizedTendonForce: d.defaultNormalizedTendonForce,
    activeForceWidthScale: d.activeForceWidthScale,
    fiberDamping: 0,
    ignorePassiveFiberForce: d.ignorePassiveFiberForce,
    passiveFiberStrainAtOneNormForce: m.fmaxMuscleStrain,
    tendonStrainAtOneNormForce: m.fmaxTendonStrain,
    tendonComplianceDynamicsMode: d.tendonComplianceDynamicsMode,
    activationDynamicsSmoothing: d.activationDynamicsSmoothing,
    // Thelen2003Muscle has no ignore flags in this schema: OpenSim's defaults (false) are what gait2392 uses.
    ignoreTendonCompliance: false,
    ignoreActivationDynamics: false,
    // Thelen2003Muscle sets min_control to its minimum activation; max_control is Muscle's default, 1.
    minControl: m.minimumActivation,
    maxControl: MUSCLE_DEFAULTS.maxControl,
    path: m.path,
  };
}

/** The model with every Thelen muscle replaced, in place of order (replaceMuscles appends; names are the same). */
export function replaceMusclesWithDeGroote(model: Model | AnyModel): AnyModel {
  const muscles = (model as AnyModel).muscles.map((m) =>
    muscleClassOf(m) === 'Thelen2003Muscle' ? deGrooteFromThelen(m as Muscle) : m,
  );
  return { ...model, muscles };
}
