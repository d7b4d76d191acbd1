// One interface for the muscle models (Thelen 2003, Millard 2012, De Groote-Fregly 2016, and a model file's Schutte
// 1993 or RigidTendonMuscle), as OpenSim 4.6 computes them: evaluate a state (activation, the fiber state variable, MTU length and speed) into OpenSim's
// getters, find the static equilibrium, and advance the state by a time step (implicit, stable at the simulation's
// 8 ms fiber step). Every method is allocation-free: callers pass the output object, which is reused.
//
// The fiber state variable is the fiber length (m) for Thelen, Millard and Schutte and the normalized tendon force for
// De Groote (its OpenSim state, `normalized_tendon_force`). The Thelen adapter at the end of this file wraps the
// existing Thelen functions (thelen.ts, equilibrium.ts, step.ts) unchanged.
import type { AnyMuscle, MuscleClass } from '../schema.ts';
import { tendonStrainForce } from './curves.ts';
import { DeGrooteModel } from './degroote/model.ts';
import { staticEquilibriumFiberLength } from './equilibrium.ts';
import { MillardModel } from './millard/model.ts';
import { type MuscleParams, muscleParams } from './params.ts';
import { RigidTendonModel } from './rigidTendon/model.ts';
import { OPENSIM_RULES } from './rules.ts';
import { SchutteModel } from './schutte/model.ts';
import { type MuscleState, type StepOptions, stepMuscle } from './step.ts';
import { computeMuscleState, createMuscleOutput, type MuscleOutput } from './thelen.ts';

/** What evaluate() reports: OpenSim's getters for the same state, SI units. */
export interface MuscleModelOutput {
  /** getFiberVelocity, m/s (negative shortening). */
  fiberVelocity: number;
  /** getNormalizedFiberVelocity (v / (v_max L_opt)). */
  normFiberVelocity: number;
  /** getTendonForce, N. */
  tendonForce: number;
  /** getActiveFiberForce, N, along the fiber. */
  activeFiberForce: number;
  /** getPassiveFiberForce, N, along the fiber: elastic plus damping (OpenSim's sum). */
  passiveFiberForce: number;
  /** The passive fiber force's elastic part, N (getPassiveFiberElasticForce; all of it for Thelen). */
  passiveFiberElasticForce: number;
  /** The passive fiber force's damping part, N (getPassiveFiberDampingForce; 0 for Thelen). */
  passiveFiberDampingForce: number;
  /** getPennationAngle, rad. */
  pennationAngle: number;
  /** getFiberLength, m. */
  fiberLength: number;
  /** getTendonLength, m. */
  tendonLength: number;
  /** The activation used (clamped as the model clamps it). */
  activation: number;
  /** getActiveForceLengthMultiplier, getPassiveForceMultiplier, getForceVelocityMultiplier. */
  activeForceLength: number;
  passiveForceLength: number;
  forceVelocity: number;
  /** d(tendon force)/d(tendon length), N/m. */
  tendonStiffness: number;
  /**
   * d(tendon force)/d(MTU length), N/m, for coupling the muscle to the bodies: from evaluate() with the fiber's
   * length along the tendon held (= tendonStiffness; De Groote's tendon-force state held would give 0), from
   * step() through the step's implicit response.
   */
  stepStiffness: number;
  /** Time derivative of the fiber state variable (m/s, or 1/s of normalized tendon force for De Groote). */
  fiberStateDerivative: number;
  /** The fiber is held at its minimum length (velocity 0, no fiber force), as OpenSim clamps it. */
  fiberClamped: boolean;
}

export function createMuscleModelOutput(): MuscleModelOutput {
  return {
    fiberVelocity: 0,
    normFiberVelocity: 0,
    tendonForce: 0,
    activeFiberForce: 0,
    passiveFiberForce: 0,
    passiveFiberElasticForce: 0,
    passiveFiberDampingForce: 0,
    pennationAngle: 0,
    fiberLength: 0,
    tendonLength: 0,
    activation: 0,
    activeForceLength: 0,
    passiveForceLength: 0,
    forceVelocity: 0,
    tendonStiffness: 0,
    stepStiffness: 0,
    fiberStateDerivative: 0,
    fiberClamped: false,
  };
}

/** A muscle's state variables; step() updates them in place. */
export interface MuscleModelState {
  activation: number;
  /** Fiber length (m; Thelen, Millard) or normalized tendon force (De Groote). */
  fiber: number;
  /** The MTU length the state was last stepped to, m. */
  mtuLength: number;
}

export interface MuscleModel {
  readonly muscleClass: MuscleClass;
  readonly name: string;
  readonly maxIsometricForce: number;
  /** What MuscleModelState.fiber holds. */
  readonly fiberState: 'fiberLength' | 'normalizedTendonForce';
  /**
   * OpenSim's getters at activation, fiber state, MTU length (m) and MTU lengthening speed (m/s; only a rigid
   * tendon's fiber and De Groote's tendon-force derivative depend on it).
   */
  evaluate(
    activation: number,
    fiber: number,
    mtuLength: number,
    mtuSpeed: number,
    out: MuscleModelOutput,
  ): MuscleModelOutput;
  /** The fiber state at static equilibrium (zero speeds) for an activation and MTU length. */
  equilibrium(activation: number, mtuLength: number): number;
  /** d activation / dt (OpenSim's activation dynamics; 0 when it is ignored). */
  activationDerivative(activation: number, excitation: number): number;
  /**
   * Advances `state` by dt at a constant excitation to MTU length `mtuLength` (reached linearly over the step):
   * activation first, then the fiber state by backward Euler. Fills `out` at the new state.
   */
  step(
    state: MuscleModelState,
    excitation: number,
    mtuLength: number,
    dt: number,
    out: MuscleModelOutput,
  ): void;
  /** A new state at the given activation, the fiber at static equilibrium (allocates; once per muscle). */
  createState(activation: number, mtuLength: number): MuscleModelState;
  /**
   * The excitation's bounds (min_control, max_control): Thelen's minimum activation and 1, Muscle's 0 and 1 for
   * Millard, the file's for De Groote (replaceMuscles gives Thelen's minimum activation, 0.01, and 1).
   */
  readonly minControl: number;
  readonly maxControl: number;
  /**
   * The activation the model never goes below, whatever the excitation: Thelen's and Millard's minimum_activation
   * (0.01 in gait2392; evaluate and step clamp to it), 0 for De Groote (none; its floor is minControl). An
   * optimiser's lower bound is max(minControl, minimumActivation).
   */
  readonly minimumActivation: number;
  /** The tendon is rigid (ignore_tendon_compliance): its force follows the fiber, not the MTU length. */
  readonly rigidTendon: boolean;
  /**
   * The tendon force (N) at MTU length `mtuLength` (m) with the fiber's length along the tendon held at
   * `fiberAlongTendon` (m; L_CE cos(phi), i.e. MTU length - tendon length at the last step): the tendon takes the
   * whole change of MTU length, as between two fiber steps of the simulation. Compliant tendons only.
   */
  heldTendonForce(mtuLength: number, fiberAlongTendon: number): number;
  /**
   * The fiber state variable for a fiber length (m) at an MTU length (m): the length itself (Thelen, Millard),
   * or De Groote's normalized tendon force with the tendon that fills the rest of the MTU (NaN when the fiber is
   * narrower than its fixed width, i.e. no such pennated fiber).
   */
  fiberStateOf(fiberLength: number, mtuLength: number): number;
}

/**
 * The model of one muscle as OpenSim 4.6 runs it. Thelen muscles use the 'opensim' preset and no section 4.1 rule
 * (plain Thelen2003Muscle); the simulation's seed rules stay with the existing Thelen step.
 */
export function createMuscleModel(m: AnyMuscle): MuscleModel {
  switch (m.model) {
    case 'Millard2012EquilibriumMuscle':
      return new MillardModel(m);
    case 'DeGrooteFregly2016Muscle':
      return new DeGrooteModel(m);
    case 'Schutte1993Muscle_Deprecated':
      return new SchutteModel(m);
    case 'RigidTendonMuscle':
      return new RigidTendonModel(m);
    default:
      return new ThelenModel(muscleParams(m, 'opensim'));
  }
}

/** The existing Thelen 2003 functions behind the common interface (plain OpenSim rules). */
export class ThelenModel implements MuscleModel {
  readonly muscleClass = 'Thelen2003Muscle' as const;
  readonly fiberState = 'fiberLength' as const;
  readonly rigidTendon = false;
  readonly name: string;
  readonly maxIsometricForce: number;
  readonly minControl: number;
  readonly maxControl = 1;
  readonly minimumActivation: number;
  private readonly thelen: MuscleOutput = createMuscleOutput();
  private readonly scratch: MuscleState = { activation: 0, fiberLength: 0, mtuLength: 0 };

  constructor(readonly params: MuscleParams) {
    this.name = params.name;
    this.maxIsometricForce = params.maxIsometricForce;
    // Thelen2003Muscle sets min_control to its minimum activation.
    this.minControl = params.minimumActivation;
    this.minimumActivation = params.minimumActivation;
  }

  evaluate(
    activation: number,
    fiber: number,
    mtuLength: number,
    _mtuSpeed: number,
    out: MuscleModelOutput,
  ): MuscleModelOutput {
    computeMuscleState(this.params, activation, fiber, mtuLength, this.thelen, OPENSIM_RULES);
    copyThelen(this.thelen, out);
    return out;
  }

  equilibrium(activation: number, mtuLength: number): number {
    return staticEquilibriumFiberLength(this.params, activation, mtuLength, OPENSIM_RULES);
  }

  activationDerivative(activation: number, excitation: number): number {
    const p = this.params;
    const a = activation < p.minimumActivation ? p.minimumActivation : Math.min(activation, 1);
    const tau =
      excitation > a
        ? p.activationTimeConstant * (0.5 + 1.5 * a)
        : p.deactivationTimeConstant / (0.5 + 1.5 * a);
    return (excitation - a) / tau;
  }

  step(
    state: MuscleModelState,
    excitation: number,
    mtuLength: number,
    dt: number,
    out: MuscleModelOutput,
  ): void {
    const t = this.scratch;
    t.activation = state.activation;
    t.fiberLength = state.fiber;
    t.mtuLength = state.mtuLength;
    stepMuscle(this.params, t, excitation, mtuLength, dt, THELEN_STEP, this.thelen);
    state.activation = t.activation;
    state.fiber = t.fiberLength;
    state.mtuLength = mtuLength;
    copyThelen(this.thelen, out);
  }

  createState(activation: number, mtuLength: number): MuscleModelState {
    const a = Math.min(Math.max(activation, this.params.minimumActivation), 1);
    return { activation: a, fiber: this.equilibrium(a, mtuLength), mtuLength };
  }

  fiberStateOf(fiberLength: number): number {
    return fiberLength;
  }

  heldTendonForce(mtuLength: number, fiberAlongTendon: number): number {
    const p = this.params;
    const strain = (mtuLength - fiberAlongTendon) / p.tendonSlackLength - 1;
    return p.maxIsometricForce * tendonStrainForce(p.eToe, p.kLin, p.toeScale, strain);
  }
}

/** Plain OpenSim Thelen2003Muscle: no section 4.1 rule, activation dynamics on, one implicit step. */
const THELEN_STEP: StepOptions = Object.freeze({
  rules: OPENSIM_RULES,
  activationDynamics: true,
  substeps: 1,
});

function copyThelen(t: MuscleOutput, out: MuscleModelOutput): void {
  out.fiberVelocity = t.fiberVelocity;
  out.normFiberVelocity = t.normFiberVelocity;
  out.tendonForce = t.tendonForce;
  out.activeFiberForce = t.activeFiberForce;
  out.passiveFiberForce = t.passiveFiberForce;
  out.passiveFiberElasticForce = t.passiveFiberForce;
  out.passiveFiberDampingForce = 0;
  out.pennationAngle = t.pennationAngle;
  out.fiberLength = t.fiberLength;
  out.tendonLength = t.tendonLength;
  out.activation = t.activation;
  out.activeForceLength = t.activeForceLength;
  out.passiveForceLength = t.passiveForceLength;
  out.forceVelocity = t.forceVelocity;
  out.tendonStiffness = t.tendonStiffness;
  out.stepStiffness = t.stepStiffness;
  out.fiberStateDerivative = t.fiberVelocity;
  out.fiberClamped = t.fiberClamped;
}
