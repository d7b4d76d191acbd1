// OpenSim 4.6's RigidTendonMuscle behind the common muscle interface (src/model/muscle/model.ts), as
// opensim-core's OpenSim/Actuators/RigidTendonMuscle.cpp computes it (written anew here): no state. The tendon
// stays at its slack length, the fiber fills the rest of the MTU at the muscle's constant width, its activation is
// the excitation itself, and the force along the tendon is (a f_L f_V + f_PE) F_max cos(phi), f_V of the MTU's
// lengthening speed over v_max L_opt (calcFiberVelocityInfo: the path's speed, not the fiber's), f_PE clamped to
// [0, 10] (calcMuscleLengthInfo). The step takes the MTU speed from the last step's length change.

import { compileFunction } from '../../function/compile.ts';
import type { ScalarFunction } from '../../function/scalarFunction.ts';
import { acos, sin } from '../../math/libm.ts';
import type { RigidTendonMuscle } from '../../schema.ts';
import type { MuscleModel, MuscleModelOutput, MuscleModelState } from '../model.ts';

/** SimTK::SqrtEps: a narrower muscle counts as unpennated (calcMuscleLengthInfo). */
const SQRT_EPS = 1.4901161193847656e-8;
/** calcMuscleLengthInfo's bounds on the passive multiplier. */
const PASSIVE_MAX = 10;

export class RigidTendonModel implements MuscleModel {
  readonly muscleClass = 'RigidTendonMuscle' as const;
  /** The fiber length, which the MTU length alone sets. */
  readonly fiberState = 'fiberLength' as const;
  readonly rigidTendon = true;
  readonly minimumActivation = 0;
  readonly name: string;
  readonly maxIsometricForce: number;
  readonly minControl: number;
  readonly maxControl: number;
  private readonly optimalFiberLength: number;
  private readonly tendonSlackLength: number;
  /** v_max L_opt, m/s. */
  private readonly maxFiberVelocity: number;
  /** L_opt sin(phi_opt), m (Muscle::_muscleWidth). */
  private readonly width: number;
  private readonly activeCurve: ScalarFunction;
  private readonly passiveCurve: ScalarFunction;
  private readonly forceVelocityCurve: ScalarFunction;

  constructor(m: RigidTendonMuscle) {
    this.name = m.name;
    this.maxIsometricForce = m.maxIsometricForce;
    this.optimalFiberLength = m.optimalFiberLength;
    this.tendonSlackLength = m.tendonSlackLength;
    this.maxFiberVelocity = m.maxContractionVelocity * m.optimalFiberLength;
    this.width = m.optimalFiberLength * sin(m.pennationAngleAtOptimal);
    this.activeCurve = compileFunction(m.activeForceLengthCurve);
    this.passiveCurve = compileFunction(m.passiveForceLengthCurve);
    this.forceVelocityCurve = compileFunction(m.forceVelocityCurve);
    this.minControl = m.minControl ?? Number.NEGATIVE_INFINITY;
    this.maxControl = m.maxControl ?? Number.POSITIVE_INFINITY;
  }

  /** The fiber length at an MTU length (calcMuscleLengthInfo), m. */
  private fiberLengthAt(mtuLength: number): number {
    const along = Math.max(mtuLength - this.tendonSlackLength, 0);
    return this.width > SQRT_EPS ? Math.sqrt(along * along + this.width * this.width) : along;
  }

  evaluate(
    activation: number,
    _fiber: number,
    mtuLength: number,
    mtuSpeed: number,
    out: MuscleModelOutput,
  ): MuscleModelOutput {
    const along = Math.max(mtuLength - this.tendonSlackLength, 0);
    const fiberLength = this.fiberLengthAt(mtuLength);
    const cosPhi = this.width > SQRT_EPS ? along / fiberLength : 1;
    const normL = fiberLength / this.optimalFiberLength;
    const fal = this.activeCurve.value(normL);
    const fpe = Math.min(Math.max(this.passiveCurve.value(normL), 0), PASSIVE_MAX);
    const normV = mtuSpeed / this.maxFiberVelocity;
    const fv = this.forceVelocityCurve.value(normV);
    const f = this.maxIsometricForce;
    out.fiberVelocity = mtuSpeed;
    out.normFiberVelocity = normV;
    out.activeFiberForce = f * activation * fal * fv;
    out.passiveFiberForce = f * fpe;
    out.passiveFiberElasticForce = out.passiveFiberForce;
    out.passiveFiberDampingForce = 0;
    out.tendonForce = (out.activeFiberForce + out.passiveFiberForce) * cosPhi;
    out.pennationAngle = acos(cosPhi);
    out.fiberLength = fiberLength;
    out.tendonLength = this.tendonSlackLength;
    out.activation = activation;
    out.activeForceLength = fal;
    out.passiveForceLength = fpe;
    out.forceVelocity = fv;
    // Rigid: the tendon itself does not stretch; the force's change with the MTU length is the fiber's.
    out.tendonStiffness = Number.POSITIVE_INFINITY;
    out.stepStiffness = 0;
    out.fiberStateDerivative = mtuSpeed;
    out.fiberClamped = false;
    return out;
  }

  equilibrium(_activation: number, mtuLength: number): number {
    return this.fiberLengthAt(mtuLength);
  }

  /** No activation dynamics: the activation is the control (calcMuscleDynamicsInfo). */
  activationDerivative(): number {
    return 0;
  }

  step(
    state: MuscleModelState,
    excitation: number,
    mtuLength: number,
    dt: number,
    out: MuscleModelOutput,
  ): void {
    const speed = dt > 0 && Number.isFinite(state.mtuLength) ? (mtuLength - state.mtuLength) / dt : 0;
    state.activation = excitation;
    state.fiber = this.fiberLengthAt(mtuLength);
    state.mtuLength = mtuLength;
    this.evaluate(excitation, state.fiber, mtuLength, speed, out);
  }

  createState(activation: number, mtuLength: number): MuscleModelState {
    return { activation, fiber: this.fiberLengthAt(mtuLength), mtuLength };
  }

  fiberStateOf(fiberLength: number): number {
    return fiberLength;
  }

  /** A rigid tendon's force does not follow a held fiber (MuscleSet keeps the last step's). */
  heldTendonForce(): number {
    return Number.NaN;
  }
}
