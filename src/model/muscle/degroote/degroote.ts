// OpenSim 4.6's DeGrooteFregly2016Muscle at one state (OpenSim/Actuators/DeGrooteFregly2016Muscle.cpp:
// calcMuscleLengthInfoHelper, calcFiberVelocityInfoHelper, calcMuscleDynamicsInfoHelper). The state is the
// normalized tendon force f_T: it fixes the tendon length, hence the fiber length; explicit mode inverts the
// force-velocity curve for the fiber velocity and integrates f_T at d f_T / dt = v_T/L_slack * d f_SE / d tlN.
// Like OpenSim: no minimum activation or fiber length, damping left out of the explicit velocity, and the
// fiber velocity along the tendon taken as v / cos(phi).
import { exp } from '../../math/libm.ts';
import {
  activeForceLengthWithSlope,
  C1,
  C2,
  C3,
  D1,
  D2,
  D4,
  forceVelocity,
  forceVelocityInverse,
  KPE,
  tendonLengthOfForce,
} from './curves.ts';
import type { DeGrooteParams } from './params.ts';

/** activeForceLengthWithSlope's slope, reused (no allocation per evaluation). */
const SLOPE = { value: 0 };

/** Smallest a f_L used as a divisor: keeps a zero activation finite, as no OpenSim state reaches it. */
const MIN_ACTIVE = 1e-300;

export class DeGrooteEval {
  a = 0;
  fT = 0;
  tlN = 0;
  tendonLength = 0;
  fiberLengthAlongTendon = 0;
  fiberLength = 0;
  lceN = 0;
  cosPhi = 1;
  sinPhi = 0;
  fal = 0;
  dfal = 0;
  fpe = 0;
  dfpe = 0;
  fv = 1;
  dlceN = 0;
  /** Fiber velocity (m/s), along the tendon as OpenSim takes it, tendon velocity (m/s). */
  velocity = 0;
  velocityAlongTendon = 0;
  tendonVelocity = 0;
  /** d f_T / dt: the state derivative (explicit) or the given one (implicit). */
  dfT = 0;
  /** d (d f_T/dt) / d f_T and d (d f_T/dt) / d MTU length (1/m), explicit mode with partials. */
  dFdfT = 0;
  dFdM = 0;
  activeFiberForce = 0;
  passiveElastic = 0;
  passiveDamping = 0;
  fiberForce = 0;
  tendonForce = 0;
  /** d tendon force / d tendon length, N/m. */
  tendonStiffness = 0;
  /** The implicit form's equilibrium residual f_T - F_M cos(phi) / F_max. */
  residual = 0;
}

/**
 * Evaluates the muscle at activation, normalized tendon force fT, MTU length (m) and MTU lengthening speed (m/s).
 * `fTdot` is the implicit mode's d f_T / dt (OpenSim's discrete variable; unused in explicit mode).
 */
export function evaluateDeGroote(
  p: DeGrooteParams,
  activation: number,
  fT: number,
  mtuLength: number,
  mtuSpeed: number,
  fTdot: number,
  partials: boolean,
  e: DeGrooteEval,
): DeGrooteEval {
  const ofl = p.optimalFiberLength;
  const tsl = p.tendonSlackLength;
  const fiso = p.maxIsometricForce;
  const kT = p.tendonStiffness;
  const rigid = p.ignoreTendonCompliance;
  const a = activation;
  const tlN = rigid ? 1 : tendonLengthOfForce(fT, kT);
  const tl = tsl * tlN;
  const along = mtuLength - tl;
  const lf = Math.sqrt(along * along + p.squareFiberWidth);
  const lceN = lf / ofl;
  const cosPhi = along / lf;
  const sinPhi = p.fiberWidth / lf;
  let fpe = 0;
  let dfpe = 0;
  if (!p.ignorePassiveFiberForce) {
    const e0 = p.passiveFiberStrainAtOneNormForce;
    const x = exp((KPE * (lceN - 1.0)) / e0);
    fpe = (x - p.passiveOffset) / p.passiveDenominator;
    dfpe = (KPE * x) / (e0 * p.passiveDenominator);
  }
  const fal = activeForceLengthWithSlope(lceN, p.activeForceWidthScale, SLOPE);
  const dfal = SLOPE.value;
  let afl = a * fal;
  if (!(Math.abs(afl) >= MIN_ACTIVE)) afl = MIN_ACTIVE;
  let fv: number;
  let dlceN: number;
  let v: number;
  let vAlong: number;
  let vT: number;
  let dfT: number;
  // d f_SE / d tlN = c1 kT exp(kT (tlN - c2)).
  const dfse = C1 * kT * exp(kT * (tlN - C2));
  if (p.explicitTendonDynamics && !rigid) {
    fv = (fT / cosPhi - fpe) / afl;
    dlceN = forceVelocityInverse(fv);
    v = dlceN * p.maxFiberVelocity;
    vAlong = v / cosPhi;
    vT = mtuSpeed - vAlong;
    dfT = (vT / tsl) * dfse;
  } else {
    const vTN = rigid ? 0 : fTdot / dfse;
    vT = tsl * vTN;
    vAlong = mtuSpeed - vT;
    v = vAlong * cosPhi;
    dlceN = v / p.maxFiberVelocity;
    fv = forceVelocity(dlceN);
    dfT = rigid ? 0 : fTdot;
  }
  const aFm = fiso * (a * fal * fv);
  const p1 = fiso * fpe;
  const p2 = fiso * p.fiberDamping * dlceN;
  const fm = aFm + p1 + p2;
  e.a = a;
  e.fT = fT;
  e.tlN = tlN;
  e.tendonLength = tl;
  e.fiberLengthAlongTendon = along;
  e.fiberLength = lf;
  e.lceN = lceN;
  e.cosPhi = cosPhi;
  e.sinPhi = sinPhi;
  e.fal = fal;
  e.dfal = dfal;
  e.fpe = fpe;
  e.dfpe = dfpe;
  e.fv = fv;
  e.dlceN = dlceN;
  e.velocity = v;
  e.velocityAlongTendon = vAlong;
  e.tendonVelocity = vT;
  e.dfT = dfT;
  e.activeFiberForce = aFm;
  e.passiveElastic = p1;
  e.passiveDamping = p2;
  e.fiberForce = fm;
  e.tendonForce = rigid ? fm * cosPhi : fiso * fT;
  e.tendonStiffness = rigid ? Number.POSITIVE_INFINITY : (fiso / tsl) * dfse;
  e.residual = (rigid ? (fm * cosPhi) / fiso : fT) - (fm * cosPhi) / fiso;
  e.dFdfT = 0;
  e.dFdM = 0;
  if (!partials || rigid) return e;
  // Explicit form F(f_T, A) = (mtuSpeed - v/cos) / L_slack * kT (f_T + c3) (as c1 exp(kT (tlN - c2)) = f_T + c3),
  // A = MTU length - L_slack tlN(f_T) the fiber length along the tendon.
  const q = kT * (fT + C3);
  const dvdfv = (cosh((1 / D1) * (fv - D4)) / (D1 * D2)) * p.maxFiberVelocity;
  const cos2 = cosPhi * cosPhi;
  // d/dA at fixed f_T.
  const dcosA = (sinPhi * sinPhi) / lf;
  const dlceNA = cosPhi / ofl;
  const dfvA = (-fT * dcosA) / cos2 / afl - (dfpe * dlceNA) / afl - (fv * dfal * dlceNA) / fal;
  const dvA = dvdfv * dfvA;
  const dvAlongA = dvA / cosPhi - (v * dcosA) / cos2;
  const dFdA = (-dvAlongA / tsl) * q;
  // d/df_T at fixed A.
  const dvAlongF = dvdfv / (cosPhi * afl) / cosPhi;
  const dFdF = (-dvAlongF / tsl) * q + (vT / tsl) * kT;
  const dAdF = -tsl / q;
  e.dFdfT = dFdF + dFdA * dAdF;
  e.dFdM = dFdA;
  return e;
}

/** cosh from libm's exp (d f_V^-1 / d f_V = cosh((f_V - d4) / d1) / (d1 d2)). */
function cosh(x: number): number {
  const ex = exp(x);
  return 0.5 * (ex + 1 / ex);
}
