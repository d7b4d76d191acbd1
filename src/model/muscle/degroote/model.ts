// The De Groote-Fregly 2016 muscle behind the common muscle interface (src/model/muscle/model.ts). Its fiber state
// is the normalized tendon force f_T, as in OpenSim. Activation: OpenSim's tanh-smoothed first-order law
// (DeGrooteFregly2016Muscle::computeStateVariableDerivatives), by two RK4 sub-steps per step (its rate is at most
// 1 / (0.5 tau_act) = 133 /s at gait2392's constants, so RK4 at 4 ms is well inside its stability limit).
// Tendon force: backward Euler f1 = f0 + h F(f1) by Newton's method in a bracket that holds a root: at f_T = 0
// the fiber shortens (F > 0), at the largest f_T the MTU allows it lengthens (F < 0).
import { asin } from '../../math/libm.ts';
import type { DeGrooteMuscle } from '../../schema.ts';
import type { MuscleModel, MuscleModelOutput, MuscleModelState } from '../model.ts';
import { MAX_NORM_TENDON_FORCE, MIN_NORM_TENDON_FORCE, tanh, tendonForce } from './curves.ts';
import { DeGrooteEval, evaluateDeGroote } from './degroote.ts';
import { type DeGrooteParams, deGrooteParams } from './params.ts';

const MAX_ITERATIONS = 60;
/** Newton convergence in normalized tendon force. */
const TOLERANCE = 1e-12;
/** computeInitialFiberEquilibrium's bisection: [0, 5], 1e-10 wide, 100 iterations at most. */
const EQUILIBRIUM_TOLERANCE = 1e-10;
const EQUILIBRIUM_MAX_ITERATIONS = 100;
const ACTIVATION_SUBSTEPS = 2;

export class DeGrooteModel implements MuscleModel {
  readonly muscleClass = 'DeGrooteFregly2016Muscle' as const;
  readonly fiberState = 'normalizedTendonForce' as const;
  readonly name: string;
  readonly maxIsometricForce: number;
  readonly params: DeGrooteParams;
  readonly rigidTendon: boolean;
  readonly minControl: number;
  readonly maxControl: number;
  readonly minimumActivation = 0;
  private readonly e = new DeGrooteEval();

  constructor(m: DeGrooteMuscle) {
    this.params = deGrooteParams(m);
    this.rigidTendon = this.params.ignoreTendonCompliance;
    this.minControl = this.params.minControl;
    this.maxControl = this.params.maxControl;
    this.name = m.name;
    this.maxIsometricForce = m.maxIsometricForce;
  }

  evaluate(
    activation: number,
    fiber: number,
    mtuLength: number,
    mtuSpeed: number,
    out: MuscleModelOutput,
  ): MuscleModelOutput {
    return this.evaluateImplicit(activation, fiber, 0, mtuLength, mtuSpeed, out);
  }

  /** evaluate() with the implicit mode's d f_T / dt (OpenSim's discrete variable; explicit mode ignores it). */
  evaluateImplicit(
    activation: number,
    fiber: number,
    fiberDerivative: number,
    mtuLength: number,
    mtuSpeed: number,
    out: MuscleModelOutput,
  ): MuscleModelOutput {
    evaluateDeGroote(this.params, activation, fiber, mtuLength, mtuSpeed, fiberDerivative, false, this.e);
    fill(this.e, out);
    return out;
  }

  /** The implicit form's equilibrium residual at a state (getImplicitResidualNormalizedTendonForce). */
  residual(
    activation: number,
    fiber: number,
    fiberDerivative: number,
    mtuLength: number,
    mtuSpeed: number,
  ): number {
    const implicit = { ...this.params, explicitTendonDynamics: false };
    return evaluateDeGroote(implicit, activation, fiber, mtuLength, mtuSpeed, fiberDerivative, false, this.e)
      .residual;
  }

  /**
   * computeInitialFiberEquilibrium: bisection on f_T in [0, 5] of the implicit residual at zero speeds, exactly as
   * OpenSim runs it (same interval, tolerance, midpoint sequence). A rigid tendon has no state (returns 0).
   */
  equilibrium(activation: number, mtuLength: number): number {
    const p = this.params;
    if (p.ignoreTendonCompliance) return 0;
    const implicit: DeGrooteParams = { ...p, explicitTendonDynamics: false };
    const e = this.e;
    const r = (f: number) => evaluateDeGroote(implicit, activation, f, mtuLength, 0, 0, false, e).residual;
    let left = MIN_NORM_TENDON_FORCE;
    let right = MAX_NORM_TENDON_FORCE;
    if (r(left) * r(right) >= 0) {
      throw new Error(`${p.name}: no tendon-force equilibrium in [${left}, ${right}] (same residual sign)`);
    }
    let mid = left;
    let rl = r(left);
    for (let i = 0; i < EQUILIBRIUM_MAX_ITERATIONS && right - left > EQUILIBRIUM_TOLERANCE; i++) {
      mid = 0.5 * (left + right);
      const rm = r(mid);
      if (rm * rl < 0) right = mid;
      else {
        left = mid;
        rl = r(left);
      }
    }
    return mid;
  }

  activationDerivative(activation: number, excitation: number): number {
    const p = this.params;
    if (p.ignoreActivationDynamics) return 0;
    const z = 0.5 + 1.5 * activation;
    const f = 0.5 * tanh(p.activationDynamicsSmoothing * (excitation - activation));
    const rate = (f + 0.5) / (p.activationTimeConstant * z) + ((-f + 0.5) * z) / p.deactivationTimeConstant;
    return rate * (excitation - activation);
  }

  step(
    state: MuscleModelState,
    excitation: number,
    mtuLength: number,
    dt: number,
    out: MuscleModelOutput,
  ): void {
    const p = this.params;
    let a = state.activation;
    if (p.ignoreActivationDynamics) a = excitation;
    else if (dt > 0) {
      const h = dt / ACTIVATION_SUBSTEPS;
      for (let i = 0; i < ACTIVATION_SUBSTEPS; i++) {
        const k1 = this.activationDerivative(a, excitation);
        const k2 = this.activationDerivative(a + 0.5 * h * k1, excitation);
        const k3 = this.activationDerivative(a + 0.5 * h * k2, excitation);
        const k4 = this.activationDerivative(a + h * k3, excitation);
        a += (h / 6) * (k1 + 2 * k2 + 2 * k3 + k4);
      }
    }
    const e = this.e;
    const fT = p.ignoreTendonCompliance ? 0 : implicitTendonForceStep(p, a, state.fiber, mtuLength, dt, e);
    if (p.ignoreTendonCompliance) {
      const speed = dt > 0 && Number.isFinite(state.mtuLength) ? (mtuLength - state.mtuLength) / dt : 0;
      evaluateDeGroote(p, a, 0, mtuLength, speed, 0, false, e);
    }
    state.activation = a;
    state.fiber = fT;
    state.mtuLength = mtuLength;
    fill(e, out);
    if (!p.ignoreTendonCompliance) {
      // f1 solves f1 - f0 - h F(f1, M) = 0: d f1 / dM = h F_M / (1 - h F_f).
      const den = 1 - dt * e.dFdfT;
      out.stepStiffness = den > 1e-12 ? (p.maxIsometricForce * dt * e.dFdM) / den : 0;
    }
  }

  createState(activation: number, mtuLength: number): MuscleModelState {
    return { activation, fiber: this.equilibrium(activation, mtuLength), mtuLength };
  }

  fiberStateOf(fiberLength: number, mtuLength: number): number {
    const p = this.params;
    const along2 = fiberLength * fiberLength - p.squareFiberWidth;
    if (!(along2 >= 0)) return Number.NaN;
    return tendonForce((mtuLength - Math.sqrt(along2)) / p.tendonSlackLength, p.tendonStiffness);
  }

  heldTendonForce(mtuLength: number, fiberAlongTendon: number): number {
    const p = this.params;
    // The tendon-force state's bounds [0, 5], as the step keeps it (the curve itself goes to -0.2 when slack).
    const f = tendonForce((mtuLength - fiberAlongTendon) / p.tendonSlackLength, p.tendonStiffness);
    return p.maxIsometricForce * Math.min(Math.max(f, MIN_NORM_TENDON_FORCE), MAX_NORM_TENDON_FORCE);
  }
}

function fill(e: DeGrooteEval, out: MuscleModelOutput): void {
  out.fiberVelocity = e.velocity;
  out.normFiberVelocity = e.dlceN;
  out.tendonForce = e.tendonForce;
  out.activeFiberForce = e.activeFiberForce;
  out.passiveFiberForce = e.passiveElastic + e.passiveDamping;
  out.passiveFiberElasticForce = e.passiveElastic;
  out.passiveFiberDampingForce = e.passiveDamping;
  out.pennationAngle = asin(e.sinPhi);
  out.fiberLength = e.fiberLength;
  out.tendonLength = e.tendonLength;
  out.activation = e.a;
  out.activeForceLength = e.fal;
  out.passiveForceLength = e.fpe;
  out.forceVelocity = e.fv;
  out.tendonStiffness = e.tendonStiffness;
  // The fiber's length along the tendon held, the tendon takes every change of MTU length.
  out.stepStiffness = e.tendonStiffness;
  out.fiberStateDerivative = e.dfT;
  out.fiberClamped = false;
}

/**
 * One backward-Euler step of the normalized tendon force (explicit dynamics): f1 = f0 + h F(f1), leaving `e`
 * evaluated with partials at f1.
 */
export function implicitTendonForceStep(
  p: DeGrooteParams,
  activation: number,
  fT0: number,
  mtuLength: number,
  h: number,
  e: DeGrooteEval,
): number {
  // The largest f_T leaving the fiber a positive length along the tendon (1e-6 L_opt).
  const tlMax = (mtuLength - 1e-6 * p.optimalFiberLength) / p.tendonSlackLength;
  let hi = Math.min(MAX_NORM_TENDON_FORCE, tendonForce(tlMax, p.tendonStiffness));
  let lo = MIN_NORM_TENDON_FORCE;
  if (!(hi > lo)) hi = lo;
  let x = Math.min(Math.max(fT0, lo), hi);
  evaluateDeGroote(p, activation, x, mtuLength, 0, 0, true, e);
  if (h <= 0 || hi === lo) return x;
  let g = x - fT0 - h * e.dfT;
  const tol = TOLERANCE;
  for (let i = 0; i < MAX_ITERATIONS; i++) {
    if (g === 0) break;
    if (g < 0) lo = x;
    else hi = x;
    // g' = 1 - h F' >= 1 where the fiber is stable; far from equilibrium F overflows, so bisect there.
    const slope = 1 - h * e.dFdfT;
    let next = Number.isFinite(g) && slope > 0 && Number.isFinite(slope) ? x - g / slope : Number.NaN;
    if (Math.abs(next - x) <= tol) {
      x = next;
      evaluateDeGroote(p, activation, x, mtuLength, 0, 0, true, e);
      break;
    }
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    x = next;
    evaluateDeGroote(p, activation, x, mtuLength, 0, 0, true, e);
    g = x - fT0 - h * e.dfT;
    if (hi - lo <= tol) break;
  }
  return x;
}
