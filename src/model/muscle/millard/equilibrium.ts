// Static fiber-tendon equilibrium of the Millard 2012 muscle: OpenSim 4.6's
// Millard2012EquilibriumMuscle::estimateMuscleFiberState with zero path speed (computeFiberEquilibrium's static
// solution), the same damped Newton iteration on the fiber length from the tendon at 1.01 L_slack, the same
// tolerance (1e-8 F_max) and the same answer at the lower bound.
import { SIGNIFICANT_REAL } from './curves.ts';
import { fiberLengthFromTendon, type MillardParams } from './params.ts';

const SQRT_EPS = Math.sqrt(2.220446049250313e-16);
/** computeFiberEquilibrium's iteration limit. */
const MAX_ITERATIONS = 200;

export class MillardEquilibriumError extends Error {
  override name = 'MillardEquilibriumError';
}

/**
 * The fiber length (m) at which the fiber and tendon forces balance with both at rest, for an activation (clamped
 * as OpenSim clamps it) and MTU length; the minimum fiber length when the fiber would shorten even there. A rigid
 * tendon has no fiber state: its fiber length from the slack tendon is returned.
 */
export function millardEquilibriumFiberLength(
  p: MillardParams,
  activation: number,
  mtuLength: number,
): number {
  const ml = mtuLength;
  const tsl = p.tendonSlackLength;
  const ofl = p.optimalFiberLength;
  const fiso = p.maxIsometricForce;
  const minL = p.minimumFiberLength;
  if (p.ignoreTendonCompliance) return Math.max(fiberLengthFromTendon(p, ml, tsl), minL);
  const ma = activation < p.minimumActivation ? p.minimumActivation : Math.min(activation, 1);
  const beta = p.fiberDamping;
  const tol = Math.max(1e-8 * fiso, SIGNIFICANT_REAL * 10);
  const falC = p.activeForceLength;
  const fpeC = p.fiberForceLength;
  const fseC = p.tendonForceLength;
  let lce = Math.max(fiberLengthFromTendon(p, ml, tsl * 1.01), minL);
  let cosphi = 1;
  let sinphi = 0;
  let dphi = 0;
  let lceN = 0;
  let tlN = 0;
  let fal = 0;
  let fpe = 0;
  let fse = 0;
  let ferr = 0;
  let fm = 0;
  const position = () => {
    sinphi = 0;
    cosphi = 1;
    dphi = 0;
    if (p.pennated) {
      if (lce > p.pennationMinimumFiberLength && p.parallelogramHeight / lce < p.maximumSinPennation) {
        sinphi = p.parallelogramHeight / lce;
        cosphi = Math.sqrt(1 - sinphi * sinphi);
      } else {
        sinphi = p.maximumSinPennation;
        cosphi = Math.sqrt(1 - sinphi * sinphi);
      }
      // calc_DPennationAngle_DfiberLength, which OpenSim evaluates without the cap.
      const s = p.parallelogramHeight / lce;
      dphi = -s / lce / Math.sqrt(1 - s * s);
    }
    lceN = lce / ofl;
    tlN = (ml - lce * cosphi) / tsl;
  };
  const multipliers = () => {
    fal = falC.value(lceN);
    fpe = fpeC.value(lceN);
    fse = fseC.value(tlN);
  };
  // fv = 1 and zero fiber velocity throughout (static solution), so the damping force is 0.
  const ferrFunc = () => {
    fm = fiso * (ma * fal * 1) + (fiso * fpe + fiso * beta * 0);
    ferr = fm * cosphi - fse * fiso;
  };
  let dFmATdlce = 0;
  let dFtdlce = 0;
  const partialsFunc = () => {
    falC.evaluate(lceN);
    fpeC.evaluate(lceN);
    fseC.evaluate(tlN);
    const dFm = fiso * ((ma * falC.slope) / ofl + fpeC.slope / ofl);
    dFmATdlce = dFm * cosphi + fm * (-sinphi * dphi);
    const dFtdtl = (fseC.slope * fiso) / tsl;
    dFtdlce = dFtdtl * (lce * sinphi * dphi - cosphi);
  };
  position();
  multipliers();
  ferrFunc();
  partialsFunc();
  let ferrPrev = ferr;
  let lcePrev = lce;
  for (let iter = 0; Math.abs(ferr) > tol && iter < MAX_ITERATIONS; iter++) {
    const slope = dFmATdlce - dFtdlce;
    let h = 1;
    while (Math.abs(ferr) >= Math.abs(ferrPrev)) {
      const delta = (-h * ferrPrev) / slope;
      if (Math.abs(delta) > SIGNIFICANT_REAL) lce = lcePrev + delta;
      else {
        // Stagnated: approach from the other side (OpenSim's SimTK::sign(0) is 0).
        lce = lcePrev - Math.sign(delta) * SQRT_EPS;
        h = 0;
      }
      if (lce < minL) lce = minL;
      position();
      multipliers();
      ferrFunc();
      if (h <= SQRT_EPS) break;
      h *= 0.5;
    }
    ferrPrev = ferr;
    lcePrev = lce;
    partialsFunc();
  }
  if (Math.abs(ferr) < tol) return Math.max(lce, minL);
  if (lce <= minL) return minL;
  throw new MillardEquilibriumError(
    `${p.name}: no fiber equilibrium (error ${Math.abs(ferr)} N exceeds ${tol} N after ${MAX_ITERATIONS} iterations)`,
  );
}
