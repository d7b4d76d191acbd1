// Static equilibrium: the fiber length at which a muscle held at an MTU length neither shortens nor lengthens,
// (a f_L + f_PE) cos(phi) = f_SE, as OpenSim's computeInitialFiberEquilibrium finds it with zero MTU velocity.
// Solved by Newton's method inside a bracket that always holds a root, so it cannot diverge.

import type { MuscleParams } from './params.ts';
import { fiberLengthFromTendon } from './pennation.ts';
import { type MuscleRules, SIMULATION_RULES } from './rules.ts';
import { evaluateFiber, FiberEval, minimumFiberLength } from './thelen.ts';

const e = new FiberEval();
const MAX_ITERATIONS = 200;
/** Convergence in fiber length, relative to L_opt (1e-12 L_opt moves the tendon force by < 1e-9 F_max). */
const TOLERANCE = 1e-12;

/**
 * The static-equilibrium fiber length (m) for an activation and MTU length. Returns the minimum fiber length
 * when the fiber would shorten even there (slack tendon), as OpenSim's "fiber at lower bound". The MTU-range
 * rule does not matter: it zeroes the forces the muscle exerts, not the fiber's own balance.
 */
export function staticEquilibriumFiberLength(
  p: MuscleParams,
  activation: number,
  mtuLength: number,
  rules: MuscleRules = SIMULATION_RULES,
): number {
  const lmin = minimumFiberLength(p, rules);
  evaluateFiber(p, activation, lmin, mtuLength, rules, false, e);
  if (e.force - e.afl <= 0) return lmin;
  // At the length where the tendon goes slack the fiber must shorten: f_SE = 0 so a f_L + f_PE > 0 = f_SE.
  let hi = fiberLengthFromTendon(p, mtuLength, p.tendonSlackLength);
  if (!(hi > lmin)) return lmin;
  let lo = lmin;
  // OpenSim's starting guess: the tendon at 1.01 L_slack.
  let x = fiberLengthFromTendon(p, mtuLength, 1.01 * p.tendonSlackLength);
  if (!(x > lo && x < hi)) x = 0.5 * (lo + hi);
  const tol = TOLERANCE * p.optimalFiberLength;
  for (let i = 0; i < MAX_ITERATIONS; i++) {
    evaluateFiber(p, activation, x, mtuLength, rules, true, e);
    const err = e.force - e.afl;
    if (err === 0) return x;
    if (err > 0) lo = x;
    else hi = x;
    const slope = e.dForceDL - e.dAflDL;
    let next = x - err / slope;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (Math.abs(next - x) <= tol || hi - lo <= tol) return next;
    x = next;
  }
  return x;
}
