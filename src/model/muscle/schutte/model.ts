// Schutte 1993's muscle behind the common muscle interface (src/model/muscle/model.ts), as OpenSim 4.6's
// Schutte1993Muscle_Deprecated computes it (opensim-core OpenSim/Actuators/Schutte1993Muscle_Deprecated.cpp, its base
// OpenSim/Simulation/Model/ActivationFiberLengthMuscle_Deprecated.cpp; written anew here). Its states are activation
// and fiber length; its equations run in time normalized by time_scale and lengths by L_opt:
// - activation: da/dt = (u - a)(activation1 u + activation2) / time_scale while u >= a, (u - a) activation2 /
//   time_scale below (computeActuation), not clamped. At a constant excitation either branch is linear in a, so
//   the step takes its exact exponential.
// - tendon: the file's tendon_force_length_curve over the tendon strain, 0 when slack; fibers: the file's
//   active_force_length_curve (clamped at 0) and passive_force_length_curve, or, where the file leaves the
//   passive one at its default, exp(8 (L/L_opt - 1)) / exp(4) (calcNonzeroPassiveForce).
// - fiber velocity: calcFiberVelocity's inverse force-velocity relation with damping, of the velocity-dependent
//   force F_T / cos(phi) - F_PE (clamped at 0) against a f_L; the fiber at 90 deg pennation moves with the MTU
//   (computeActuation's branch, with its mix of normalized and metric lengths kept).
// The fiber's stiff equation (a tendon curve rising to 345 F_max) is stepped by backward Euler, as the other
// models are; the static equilibrium is computeIsometricForce's own iteration, step for step.

import { compileFunction } from '../../function/compile.ts';
import type { ScalarFunction } from '../../function/scalarFunction.ts';
import { asin, atan, cos, exp, sin } from '../../math/libm.ts';
import type { SchutteMuscle } from '../../schema.ts';
import type { MuscleModel, MuscleModelOutput, MuscleModelState } from '../model.ts';
import {
  SCHUTTE_EQUILIBRIUM,
  SCHUTTE_FMAX,
  SCHUTTE_KV,
  SCHUTTE_PASSIVE_EXPONENT,
  SCHUTTE_PASSIVE_OFFSET,
  SCHUTTE_SLOPE_K,
} from './params.ts';

/** SimmMacros.h's ROUNDOFF_ERROR (EQUAL_WITHIN_ERROR), OpenSim 4.6. */
const ROUNDOFF_ERROR = 2e-13;
/** SimTK::Eps: calcPennation's shortest fiber. */
const EPS = 2.220446049250313e-16;
const HALF_PI = Math.PI / 2;
const MAX_ITERATIONS = 60;
/** Backward-Euler convergence in fiber length, relative to L_opt. */
const TOLERANCE = 1e-12;
/** Relative step of the finite differences the Newton iteration and the step stiffness take. */
const DIFF = 1e-7;

/** What one evaluation leaves (normalized as OpenSim's computeActuation works, forces in F_max). */
class SchutteEval {
  normFiberLength = 0;
  pennation = 0;
  cosPennation = 1;
  normTendonLength = 0;
  /** Tendon force, F_max. */
  tendonForce = 0;
  /** d tendon force / d tendon strain, F_max. */
  tendonSlope = 0;
  passive = 0;
  /** f_L as the curve gives it (getActiveForceLengthMultiplier), and clamped at 0 as the force uses it. */
  activeCurve = 0;
  active = 0;
  /** Fiber velocity in L_opt per time_scale (computeActuation's fiberLengthDeriv). */
  velocity = 0;
}

export class SchutteModel implements MuscleModel {
  readonly muscleClass = 'Schutte1993Muscle_Deprecated' as const;
  readonly fiberState = 'fiberLength' as const;
  readonly rigidTendon = false;
  /** No minimum activation: the state is not clamped (the excitation's bounds hold it). */
  readonly minimumActivation = 0;
  readonly name: string;
  readonly maxIsometricForce: number;
  readonly minControl: number;
  readonly maxControl: number;
  private readonly optimalFiberLength: number;
  /** In L_opt per second. */
  private readonly maxContractionVelocity: number;
  private readonly tendonSlackLength: number;
  private readonly pennationAtOptimal: number;
  /** L_opt sin(phi_opt), m: the constant width; the fiber is never shorter. */
  private readonly width: number;
  private readonly timeScale: number;
  private readonly activation1: number;
  private readonly activation2: number;
  private readonly damping: number;
  private readonly tendonCurve: ScalarFunction;
  private readonly activeCurve: ScalarFunction;
  /** Null: the default exponential. */
  private readonly passiveCurve: ScalarFunction | null;
  private readonly e = new SchutteEval();

  constructor(m: SchutteMuscle) {
    this.name = m.name;
    this.maxIsometricForce = m.maxIsometricForce;
    this.optimalFiberLength = m.optimalFiberLength;
    this.maxContractionVelocity = m.maxContractionVelocity;
    this.tendonSlackLength = m.tendonSlackLength;
    this.pennationAtOptimal = m.pennationAngleAtOptimal;
    this.width = m.optimalFiberLength * sin(m.pennationAngleAtOptimal);
    this.timeScale = m.timeScale;
    this.activation1 = m.activation1;
    this.activation2 = m.activation2;
    this.damping = m.damping;
    this.tendonCurve = compileFunction(m.tendonForceLengthCurve);
    this.activeCurve = compileFunction(m.activeForceLengthCurve);
    this.passiveCurve = m.passiveForceLengthCurve ? compileFunction(m.passiveForceLengthCurve) : null;
    // Muscle's min_control and max_control defaults (0, 1); absent: unbounded (inf in the file).
    this.minControl = m.minControl ?? Number.NEGATIVE_INFINITY;
    this.maxControl = m.maxControl ?? Number.POSITIVE_INFINITY;
  }

  /** ActivationFiberLengthMuscle_Deprecated::calcPennation. */
  private pennation(fiberLength: number, optimalFiberLength: number): number {
    if (fiberLength < EPS) return 0;
    const value = (optimalFiberLength * sin(this.pennationAtOptimal)) / fiberLength;
    if (Number.isNaN(value) || value <= 0) return 0;
    if (value >= 1) return HALF_PI;
    return asin(value);
  }

  /** calcNonzeroPassiveForce at zero velocity (normalized fiber length in, F_max out). */
  private passiveForce(normFiberLength: number): number {
    if (this.passiveCurve) return this.passiveCurve.value(normFiberLength);
    return exp(SCHUTTE_PASSIVE_EXPONENT * (normFiberLength - 1)) / exp(SCHUTTE_PASSIVE_OFFSET);
  }

  /** computeActuation at a state: forces, and the fiber velocity in L_opt per time_scale into `e`. */
  private compute(
    activation: number,
    fiberLength: number,
    mtuLength: number,
    mtuSpeed: number,
    e: SchutteEval,
  ): SchutteEval {
    const lopt = this.optimalFiberLength;
    const normL = fiberLength / lopt;
    const phi = this.pennation(normL, 1);
    const ca = cos(phi);
    const normMtu = mtuLength / lopt;
    const normTendon = normMtu - normL * ca;
    const normSlack = this.tendonSlackLength / lopt;
    const strain = (normTendon - normSlack) / normSlack;
    e.normFiberLength = normL;
    e.pennation = phi;
    e.cosPennation = ca;
    e.normTendonLength = normTendon;
    e.tendonForce = strain < 0 ? 0 : this.tendonCurve.value(strain);
    e.tendonSlope = strain < 0 ? 0 : this.tendonCurve.derivative(strain);
    e.passive = this.passiveForce(normL);
    e.activeCurve = this.activeCurve.value(normL);
    e.active = Math.max(e.activeCurve, 0);
    if (Math.abs(ca) <= ROUNDOFF_ERROR) {
      // Fibers at 90 deg: they move only once the tendon pulls, then with the MTU (a stiff tendon).
      if (Math.abs(e.tendonForce) <= ROUNDOFF_ERROR) e.velocity = 0;
      else {
        // As computeActuation writes it: a normalized MTU length less the metric slack length.
        const h = normMtu - this.tendonSlackLength;
        const w = this.width;
        const newFiberLength = Math.sqrt(h * h + w * w) / lopt;
        const newCa = cos(this.pennation(newFiberLength, 1));
        e.velocity = ((mtuSpeed * this.timeScale) / lopt) * newCa;
      }
    } else {
      let vdf = e.tendonForce / ca - e.passive;
      if (vdf < 0) vdf = 0;
      e.velocity = this.fiberVelocity(activation, e.active, vdf);
    }
    return e;
  }

  /** calcFiberVelocity: the inverse force-velocity relation with damping (normalized). */
  private fiberVelocity(activation: number, activeForce: number, vdf: number): number {
    const d = this.damping;
    const af = activation * activeForce;
    if (vdf < -d) return vdf / d;
    if (vdf < af) {
      const c = (SCHUTTE_KV * (vdf - af)) / d;
      const b = (-SCHUTTE_KV * (vdf / SCHUTTE_KV + af + d)) / d;
      return (-b - Math.sqrt(b * b - 4 * c)) / 2;
    }
    const c = -((SCHUTTE_SLOPE_K * SCHUTTE_KV) / (d * (SCHUTTE_KV + 1))) * (vdf - af);
    const b = -(vdf / d - (SCHUTTE_FMAX * af) / d - (SCHUTTE_SLOPE_K * SCHUTTE_KV) / (SCHUTTE_KV + 1));
    return (-b + Math.sqrt(b * b - 4 * c)) / 2;
  }

  /** Fiber velocity, m/s. */
  private velocityAt(a: number, fiberLength: number, mtuLength: number, mtuSpeed: number): number {
    return (
      (this.compute(a, fiberLength, mtuLength, mtuSpeed, this.e).velocity * this.optimalFiberLength) /
      this.timeScale
    );
  }

  evaluate(
    activation: number,
    fiber: number,
    mtuLength: number,
    mtuSpeed: number,
    out: MuscleModelOutput,
  ): MuscleModelOutput {
    this.compute(activation, fiber, mtuLength, mtuSpeed, this.e);
    this.fill(activation, fiber, mtuLength, out);
    return out;
  }

  private fill(activation: number, fiberLength: number, mtuLength: number, out: MuscleModelOutput): void {
    const e = this.e;
    const fmax = this.maxIsometricForce;
    const v = (e.velocity * this.optimalFiberLength) / this.timeScale;
    out.fiberVelocity = v;
    // OpenSim divides by v_max too (ActivationFiberLengthMuscle_Deprecated.cpp); a file's 0 reports NaN, not infinity.
    out.normFiberVelocity =
      this.maxContractionVelocity > 0
        ? e.velocity / this.timeScale / this.maxContractionVelocity
        : Number.NaN;
    out.tendonForce = e.tendonForce * fmax;
    out.passiveFiberForce = e.passive * fmax;
    out.passiveFiberElasticForce = e.passive * fmax;
    out.passiveFiberDampingForce = 0;
    // ActivationFiberLengthMuscle_Deprecated: the fiber force F_T / cos(phi) less the passive force.
    out.activeFiberForce = out.tendonForce / e.cosPennation - out.passiveFiberForce;
    out.pennationAngle = e.pennation;
    out.fiberLength = fiberLength;
    out.tendonLength = mtuLength - fiberLength * e.cosPennation;
    out.activation = activation;
    out.activeForceLength = e.activeCurve;
    out.passiveForceLength = e.passive;
    // The class leaves getForceVelocityMultiplier unset (NaN): its velocity comes from the inverse relation.
    out.forceVelocity = Number.NaN;
    out.tendonStiffness = (e.tendonSlope * fmax) / this.tendonSlackLength;
    out.stepStiffness = out.tendonStiffness;
    out.fiberStateDerivative = v;
    out.fiberClamped = false;
  }

  activationDerivative(activation: number, excitation: number): number {
    return (excitation - activation) * this.activationRate(activation, excitation);
  }

  /** The activation law's rate, 1/s: rising (u >= a) or falling. */
  private activationRate(activation: number, excitation: number): number {
    const k = excitation >= activation ? this.activation1 * excitation + this.activation2 : this.activation2;
    return k / this.timeScale;
  }

  /** The shortest fiber the step allows: just above the constant width (and 1e-3 L_opt without pennation). */
  private get minFiberLength(): number {
    return Math.max(this.width * (1 + 1e-9), 1e-3 * this.optimalFiberLength);
  }

  step(
    state: MuscleModelState,
    excitation: number,
    mtuLength: number,
    dt: number,
    out: MuscleModelOutput,
  ): void {
    const a0 = state.activation;
    // Exact at a constant excitation: either branch is linear in a and keeps the sign of u - a.
    const a = dt > 0 ? excitation + (a0 - excitation) * exp(-this.activationRate(a0, excitation) * dt) : a0;
    const speed = dt > 0 && Number.isFinite(state.mtuLength) ? (mtuLength - state.mtuLength) / dt : 0;
    const l = dt > 0 ? this.implicitFiberStep(a, state.fiber, mtuLength, speed, dt) : state.fiber;
    state.activation = a;
    state.fiber = l;
    state.mtuLength = mtuLength;
    this.compute(a, l, mtuLength, speed, this.e);
    this.fill(a, l, mtuLength, out);
    if (dt > 0 && out.tendonStiffness > 0) {
      // L1 solves L1 - L0 - h v(L1, M) = 0: dL1/dM = h v_M / (1 - h v_L); the tendon takes 1 - dL1/dM / cos(phi).
      const dl = DIFF * this.optimalFiberLength;
      const v = out.fiberVelocity;
      const vL = (this.velocityAt(a, l + dl, mtuLength, speed) - v) / dl;
      const vM = (this.velocityAt(a, l, mtuLength + dl, speed) - v) / dl;
      const den = 1 - dt * vL;
      const dLdM = den > 1e-9 ? (dt * vM) / den : 0;
      const cosPhi = cos(out.pennationAngle);
      out.stepStiffness = cosPhi > 1e-9 ? out.tendonStiffness * (1 - dLdM / cosPhi) : 0;
      this.compute(a, l, mtuLength, speed, this.e);
    }
  }

  /**
   * Backward Euler L1 = L0 + h v(a, L1, M): Newton's method (finite-difference slope) inside a bracket holding a
   * root. Above the fiber whose tendon is at its slack length the tendon is slack and v <= 0; below L0 a
   * shortening fiber stops at the shortest length where no root lies above it.
   */
  private implicitFiberStep(a: number, l0In: number, mtu: number, speed: number, h: number): number {
    const lmin = this.minFiberLength;
    const l0 = Math.max(l0In, lmin);
    const tol = TOLERANCE * this.optimalFiberLength;
    const g0 = this.residual(l0, l0, a, mtu, speed, h);
    if (g0 === 0) return l0;
    let lo: number;
    let hi: number;
    if (g0 < 0) {
      // Lengthening: at the slack tendon's fiber length (or farther) v <= 0, so g >= 0 there.
      lo = l0;
      const along = mtu - this.tendonSlackLength;
      hi = Math.max(Math.sqrt(along * along + this.width * this.width), l0 + tol);
      for (let i = 0; i < 60 && this.residual(hi, l0, a, mtu, speed, h) < 0; i++) hi = l0 + 2 * (hi - l0);
    } else {
      hi = l0;
      lo = lmin;
      if (this.residual(lo, l0, a, mtu, speed, h) >= 0) return lo;
    }
    let x = g0 < 0 ? lo : hi;
    let gx = g0;
    const dl = DIFF * this.optimalFiberLength;
    for (let i = 0; i < MAX_ITERATIONS; i++) {
      const slope = (this.residual(x + dl, l0, a, mtu, speed, h) - gx) / dl;
      let next = slope > 0 && Number.isFinite(slope) ? x - gx / slope : Number.NaN;
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (Math.abs(next - x) <= tol) return next;
      x = next;
      gx = this.residual(x, l0, a, mtu, speed, h);
      if (gx === 0) return x;
      if (gx < 0) lo = x;
      else hi = x;
      if (hi - lo <= tol) return x;
    }
    return x;
  }

  /** Backward Euler's residual L - L0 - h v(a, L, M), m. */
  private residual(l: number, l0: number, a: number, mtu: number, speed: number, h: number): number {
    return l - l0 - h * this.velocityAt(a, l, mtu, speed);
  }

  /**
   * computeIsometricForce: the fiber length where tendon and fiber forces agree within 0.01 N at zero speed, by
   * its own iteration (stiffness-scaled steps, regula falsi once the error changes sign), step for step.
   */
  equilibrium(activation: number, mtuLength: number): number {
    const lopt = this.optimalFiberLength;
    const slack = this.tendonSlackLength;
    const fmax = this.maxIsometricForce;
    const alpha = this.pennationAtOptimal;
    const { maxIterations, errorLimit, tendonElasticModulus, tendonMaxStress } = SCHUTTE_EQUILIBRIUM;
    if (lopt < ROUNDOFF_ERROR) return 0;
    const length = mtuLength;
    const width = lopt * sin(alpha);
    let fiberLength: number;
    let cosFactor: number;
    let tendonLength: number;
    if (slack < ROUNDOFF_ERROR) {
      cosFactor = cos(atan(width / length));
      return length / cosFactor;
    }
    if (length < slack) return width;
    fiberLength = lopt;
    cosFactor = cos(this.pennation(fiberLength, lopt));
    tendonLength = length - fiberLength * cosFactor;
    if (tendonLength < slack) {
      tendonLength = slack;
      cosFactor = cos(atan(width / (length - tendonLength)));
      fiberLength = (length - tendonLength) / cosFactor;
      if (fiberLength < width) fiberLength = width;
    }
    let oldFiberLength = Number.NaN;
    let errorForce = 0;
    for (let i = 0; i < maxIterations; i++) {
      const normL = fiberLength / lopt;
      let activeForce = this.activeCurve.value(normL) * activation;
      if (activeForce < 0) activeForce = 0;
      let passiveForce = this.passiveForce(normL);
      if (passiveForce < 0) passiveForce = 0;
      const fiberForce = (activeForce + passiveForce) * fmax * cosFactor;
      const tendonStrain = tendonLength / slack - 1;
      const tendonForce = tendonStrain < 0 ? 0 : this.tendonCurve.value(tendonStrain) * fmax;
      let oldErrorForce = errorForce;
      errorForce = tendonForce - fiberForce;
      if (Math.abs(errorForce) <= errorLimit) break;
      if (i === 0) oldErrorForce = errorForce;
      if (sign(errorForce) !== sign(oldErrorForce)) {
        const percent = Math.abs(errorForce) / (Math.abs(errorForce) + Math.abs(oldErrorForce));
        const tmp = oldFiberLength;
        oldFiberLength = fiberLength;
        fiberLength += percent * (tmp - fiberLength);
      } else {
        // As OpenSim estimates them: the tendon's "stiffness" from the curve's value, floored in proportion to
        // the fiber's normalized force; the fiber's from f_L (without activation) and f_PE.
        let tendonStiffness = (this.tendonCurve.value(tendonStrain) * fmax) / slack;
        const minTendonStiffness =
          ((activeForce + passiveForce) * tendonElasticModulus * fmax) / (tendonMaxStress * slack);
        if (tendonStiffness < minTendonStiffness) tendonStiffness = minTendonStiffness;
        const fiberStiffness = (fmax / lopt) * (this.activeCurve.value(normL) + this.passiveForce(normL));
        let lengthChange = Math.abs(errorForce / (fiberStiffness / cosFactor + tendonStiffness));
        if (Math.abs(lengthChange / lopt) > 0.5) lengthChange = 0.5 * lopt;
        oldFiberLength = fiberLength;
        if (errorForce > 0) fiberLength += lengthChange;
        else fiberLength -= lengthChange;
      }
      cosFactor = cos(this.pennation(fiberLength, lopt));
      tendonLength = length - fiberLength * cosFactor;
      if (tendonLength < slack) {
        tendonLength = slack;
        cosFactor = cos(atan(width / (length - tendonLength)));
        fiberLength = (length - tendonLength) / cosFactor;
      }
    }
    return fiberLength;
  }

  createState(activation: number, mtuLength: number): MuscleModelState {
    return { activation, fiber: this.equilibrium(activation, mtuLength), mtuLength };
  }

  fiberStateOf(fiberLength: number): number {
    return fiberLength;
  }

  heldTendonForce(mtuLength: number, fiberAlongTendon: number): number {
    const lopt = this.optimalFiberLength;
    const normSlack = this.tendonSlackLength / lopt;
    const strain = ((mtuLength - fiberAlongTendon) / lopt - normSlack) / normSlack;
    return strain < 0 ? 0 : this.maxIsometricForce * this.tendonCurve.value(strain);
  }
}

/** SimmMacros.h's DSIGN: 1 for a >= 0, else -1. */
function sign(a: number): number {
  return a >= 0 ? 1 : -1;
}
