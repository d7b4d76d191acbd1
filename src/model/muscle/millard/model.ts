// The Millard 2012 muscle behind the common muscle interface (src/model/muscle/model.ts): evaluation, static
// equilibrium, OpenSim's first-order activation dynamics (MuscleFirstOrderActivationDynamicModel, integrated
// exactly over a step), and a backward-Euler fiber step.
//
// Why implicit: the fiber velocity's slope d v / d lce reaches -1e4 /s with the stiff tendon (damped model, fiber
// damping 0.1), so explicit Euler at the simulation's 8 ms fiber step diverges. Backward Euler, L1 = L0 + h v(L1),
// is solved by Newton's method inside a bracket that always holds a root (v(lmin) = 0 as the fiber is clamped
// there; v < 0 once the tendon is slack).
import type { MillardMuscle } from '../../schema.ts';
import { stepActivation } from '../activation.ts';
import type { MuscleModel, MuscleModelOutput, MuscleModelState } from '../model.ts';
import type { MuscleParams } from '../params.ts';
import { millardEquilibriumFiberLength } from './equilibrium.ts';
import { evaluateMillard, MillardEval } from './millard.ts';
import {
  fiberLengthFromTendon,
  type MillardParams,
  MUSCLE_DEFAULTS,
  millardParams,
  pennationAngleOf,
} from './params.ts';

const MAX_ITERATIONS = 60;
/** Newton convergence in fiber length, relative to L_opt (the last step's size; the error is about its square). */
const TOLERANCE = 1e-9;

export class MillardModel implements MuscleModel {
  readonly muscleClass = 'Millard2012EquilibriumMuscle' as const;
  readonly fiberState = 'fiberLength' as const;
  readonly name: string;
  readonly maxIsometricForce: number;
  readonly params: MillardParams;
  readonly rigidTendon: boolean;
  readonly minControl = MUSCLE_DEFAULTS.minControl;
  readonly maxControl = MUSCLE_DEFAULTS.maxControl;
  readonly minimumActivation: number;
  private readonly e = new MillardEval();
  /** The last step's normalised fiber velocity: where the next step's damped Newton iterations start. */
  private lastNormVelocity = Number.NaN;
  /** The activation law's constants in the shape stepActivation takes (the same first-order law as Thelen's). */
  private readonly activationLaw: Pick<
    MuscleParams,
    'minimumActivation' | 'activationTimeConstant' | 'deactivationTimeConstant'
  >;

  constructor(m: MillardMuscle) {
    this.params = millardParams(m);
    this.rigidTendon = this.params.ignoreTendonCompliance;
    this.minimumActivation = this.params.minimumActivation;
    this.name = m.name;
    this.maxIsometricForce = m.maxIsometricForce;
    this.activationLaw = {
      minimumActivation: this.params.minimumActivation,
      activationTimeConstant: this.params.activationTimeConstant,
      deactivationTimeConstant: this.params.deactivationTimeConstant,
    };
  }

  evaluate(
    activation: number,
    fiber: number,
    mtuLength: number,
    mtuSpeed: number,
    out: MuscleModelOutput,
  ): MuscleModelOutput {
    evaluateMillard(this.params, activation, fiber, mtuLength, mtuSpeed, false, this.e);
    fill(this.params, this.e, out);
    return out;
  }

  equilibrium(activation: number, mtuLength: number): number {
    return millardEquilibriumFiberLength(this.params, activation, mtuLength);
  }

  activationDerivative(activation: number, excitation: number): number {
    const p = this.params;
    if (p.ignoreActivationDynamics) return 0;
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
    const p = this.params;
    const a = p.ignoreActivationDynamics
      ? Math.min(Math.max(excitation, p.minimumActivation), 1)
      : stepActivation(this.activationLaw as MuscleParams, state.activation, excitation, dt);
    const e = this.e;
    let l: number;
    if (p.ignoreTendonCompliance) {
      const speed = dt > 0 && Number.isFinite(state.mtuLength) ? (mtuLength - state.mtuLength) / dt : 0;
      evaluateMillard(p, a, 0, mtuLength, speed, false, e);
      l = e.lce;
    } else {
      l = implicitFiberStep(p, a, state.fiber, mtuLength, dt, e, this.lastNormVelocity);
      this.lastNormVelocity = e.clamped ? Number.NaN : e.dlceN;
    }
    state.activation = a;
    state.fiber = l;
    state.mtuLength = mtuLength;
    fill(p, e, out);
    // dL1/dM = h v_M / (1 - h v_L); the tendon (M - L1 cos) stretches by 1 - (dL1/dM) d(L cos)/dL.
    if (!p.ignoreTendonCompliance && !e.clamped) {
      const den = 1 - dt * e.dvdL;
      const dl = den > 1e-9 ? (dt * e.dvdM) / den : 0;
      const dAlong = e.cosPhi - e.lce * e.sinPhi * e.dphi;
      out.stepStiffness = out.tendonStiffness * (1 - dl * dAlong);
    }
  }

  createState(activation: number, mtuLength: number): MuscleModelState {
    const p = this.params;
    const a = Math.min(Math.max(activation, p.minimumActivation), 1);
    return { activation: a, fiber: this.equilibrium(a, mtuLength), mtuLength };
  }

  fiberStateOf(fiberLength: number): number {
    return fiberLength;
  }

  heldTendonForce(mtuLength: number, fiberAlongTendon: number): number {
    const p = this.params;
    // calcMuscleDynamicsInfo: F_max f_SE(tendon length / L_slack); f_SE is 0 below slack.
    return (
      p.maxIsometricForce * p.tendonForceLength.value((mtuLength - fiberAlongTendon) / p.tendonSlackLength)
    );
  }
}

function fill(p: MillardParams, e: MillardEval, out: MuscleModelOutput): void {
  out.fiberVelocity = e.velocity;
  out.normFiberVelocity = e.dlceN;
  out.tendonForce = e.tendonForce;
  out.activeFiberForce = e.activeFiberForce;
  out.passiveFiberForce = e.passiveElastic + e.passiveDamping;
  out.passiveFiberElasticForce = e.passiveElastic;
  out.passiveFiberDampingForce = e.passiveDamping;
  out.pennationAngle = pennationAngleOf(p, e.lce);
  out.fiberLength = e.lce;
  out.tendonLength = e.tendonLength;
  out.activation = e.a;
  out.activeForceLength = e.fal;
  out.passiveForceLength = e.fpe;
  out.forceVelocity = e.fv;
  // A rigid tendon's slope is 0, and its slack length may be too.
  out.tendonStiffness = e.dfse === 0 ? 0 : (e.dfse * p.maxIsometricForce) / p.tendonSlackLength;
  out.stepStiffness = out.tendonStiffness;
  out.fiberStateDerivative = e.velocity;
  out.fiberClamped = e.clamped;
}

/**
 * One backward-Euler step of the fiber length: L1 with L1 = L0 + h v(a, L1, M), leaving `e` evaluated (with
 * partials) at L1. A fiber at its minimum length that would shorten stays there.
 */
export function implicitFiberStep(
  p: MillardParams,
  activation: number,
  fiberLength: number,
  mtuLength: number,
  h: number,
  e: MillardEval,
  start = Number.NaN,
): number {
  const lmin = p.minimumFiberLength;
  const l0 = Math.max(fiberLength, lmin);
  evaluateMillard(p, activation, l0, mtuLength, 0, true, e, start);
  if (e.velocity === 0 || h <= 0) return l0;
  const tol = TOLERANCE * p.optimalFiberLength;
  let lo: number;
  let hi: number;
  if (e.velocity > 0) {
    // Lengthening: by the length at which the tendon goes slack, the fiber shortens.
    lo = l0;
    hi = fiberLengthFromTendon(p, mtuLength, p.tendonSlackLength);
    if (!(hi > l0)) hi = l0 + h * e.velocity;
  } else {
    lo = lmin;
    hi = l0;
  }
  let x = l0;
  let g = -h * e.velocity;
  for (let i = 0; i < MAX_ITERATIONS; i++) {
    let next = x - g / (1 - h * e.dvdL);
    // Newton's step this small: x (evaluated last) is within about its square of the root.
    if (Math.abs(next - x) <= tol) break;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    x = next;
    evaluateMillard(p, activation, x, mtuLength, 0, true, e, e.clamped ? Number.NaN : e.dlceN);
    g = x - l0 - h * e.velocity;
    if (g === 0) break;
    if (g < 0) lo = x;
    else hi = x;
    if (hi - lo <= tol) break;
  }
  // At the bound with the fiber still shortening, the fiber stays clamped there.
  if (e.clamped) return lmin;
  return x;
}
