// Public API of the Thelen 2003 muscle (pure TypeScript, SI units, OpenSim 4.6 meanings).
export {
  activationDerivative,
  activationTimeConstantAt,
  clampActivation,
  stepActivation,
} from './activation.ts';
export {
  activeForceLength,
  activeForceLengthSlope,
  passiveForceLength,
  passiveForceLengthSlope,
  tendonForceLength,
  tendonForceLengthSlope,
} from './curves.ts';
export { staticEquilibriumFiberLength } from './equilibrium.ts';
export {
  type ForceVelocityPartials,
  forceVelocityMultiplier,
  normFiberVelocity,
  normFiberVelocityPartials,
} from './forceVelocity.ts';
export {
  type MuscleParams,
  muscleParams,
  OPENSIM_DEFAULTS,
  openSimLinearStiffness,
  openSimToeStrain,
  SEED_TABLE_1,
  TENDON_F_TOE,
  TENDON_K_TOE,
} from './params.ts';
export { cosPennation, fiberLengthFromTendon, pennationAngle, tendonLength } from './pennation.ts';
export {
  ACTIVE_FORCE_LENGTH_FLOOR,
  MIN_NORM_FIBER_LENGTH,
  MTU_MAX_RATIO,
  MTU_MIN_RATIO,
  type MuscleRules,
  OPENSIM_RULES,
  SIMULATION_RULES,
} from './rules.ts';
export {
  createMuscleState,
  DEFAULT_STEP_OPTIONS,
  implicitFiberStep,
  type MuscleInit,
  type MuscleState,
  type StepOptions,
  stepMuscle,
} from './step.ts';
export {
  computeMuscleState,
  createMuscleOutput,
  isForceless,
  type MuscleOutput,
  minimumFiberLength,
} from './thelen.ts';
