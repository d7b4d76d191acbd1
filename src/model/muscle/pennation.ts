// OpenSim's fixed-width pennation model (MuscleFixedWidthPennationModel, OpenSim 4.6): the fiber spans a
// parallelogram of constant height h = L_opt sin(pennation at optimal), so sin(phi) = h / L_CE, capped at the
// maximum pennation angle; the tendon takes the rest of the MTU along its line: L_T = L_MTU - L_CE cos(phi).
import { asin } from '../math/libm.ts';
import type { MuscleParams } from './params.ts';

/** OpenSim only computes pennation when the optimal angle exceeds SimTK::Eps. */
const PENNATED_EPS = 2.220446049250313e-16;

export function isPennated(p: MuscleParams): boolean {
  return p.pennationAngleAtOptimal > PENNATED_EPS;
}

/** Pennation angle phi for a fiber length (calcPennationAngle). */
export function pennationAngle(p: MuscleParams, fiberLength: number): number {
  if (!isPennated(p)) return 0;
  if (fiberLength > p.minimumFiberLength) {
    const s = p.parallelogramHeight / fiberLength;
    return s < p.maximumSinPennation ? asin(s) : p.maximumPennationAngle;
  }
  return p.maximumPennationAngle;
}

/** cos(phi) without the trigonometric round trip (sqrt(1 - (h/L)^2) below the cap). */
export function cosPennation(p: MuscleParams, fiberLength: number): number {
  if (!isPennated(p)) return 1;
  if (fiberLength > p.minimumFiberLength) {
    const s = p.parallelogramHeight / fiberLength;
    if (s < p.maximumSinPennation) return Math.sqrt(1 - s * s);
  }
  return p.maximumCosPennation;
}

/** L_T = L_MTU - L_CE cos(phi) (calcTendonLength). */
export function tendonLength(p: MuscleParams, fiberLength: number, mtuLength: number): number {
  return mtuLength - fiberLength * cosPennation(p, fiberLength);
}

/** Fiber length for a given MTU and tendon length (calcFiberLength), at least the minimum fiber length. */
export function fiberLengthFromTendon(p: MuscleParams, mtuLength: number, tendonLen: number): number {
  const along = mtuLength - tendonLen;
  const minAlong = p.minimumFiberLength * p.maximumCosPennation;
  if (along >= minAlong) {
    const h = p.parallelogramHeight;
    return Math.sqrt(h * h + along * along);
  }
  return p.minimumFiberLength;
}
