// Advancing one muscle by a time step: activation by its first-order law (exactly), then the fiber length by
// eq. 9 made implicit. Eq. 9 as printed (forward Euler) is unstable at game time steps: over activations
// 0.01..1 and MTU lengths 0.5..1.5 of rest, d v_CE / d L_CE reaches -9e4 /s at equilibrium and -5.6e6 /s off it
// (stiff tendon, OpenSim's steep linear f-v extrapolation at low a f_L; measured on gait2392), so explicit
// Euler would need sub-microsecond steps. Backward Euler, L1 = L0 + h v_CE(L1), is stable for any h, and on
// this scalar equation it never reverses: L1 lies on the side of L0 that v_CE(L0) points to, and the iteration
// settles on an equilibrium without overshoot. Each step solves that equation by Newton's method inside a
// bracket that always holds a root (v_CE < 0 once the tendon is slack; v_CE >= 0 at the lower bound).
import { clampActivation, stepActivation } from './activation.ts';
import { staticEquilibriumFiberLength } from './equilibrium.ts';
import type { MuscleParams } from './params.ts';
import { fiberLengthFromTendon } from './pennation.ts';
import { type MuscleRules, SIMULATION_RULES } from './rules.ts';
import { evaluateFiber, FiberEval, fillOutput, type MuscleOutput, minimumFiberLength } from './thelen.ts';

/** A muscle's state variables. stepMuscle updates them in place. */
export interface MuscleState {
  /** Activation, in [minimum activation, 1]. */
  activation: number;
  /** Fiber length L_CE, m. */
  fiberLength: number;
  /** The MTU length the state was last stepped to, m (sub-steps interpolate from it). */
  mtuLength: number;
}

export interface StepOptions {
  /** Section 4.1 rules (SIMULATION_RULES for the app). */
  readonly rules: MuscleRules;
  /** false: activation equals excitation at once, as in the seed. */
  readonly activationDynamics: boolean;
  /** Implicit sub-steps per step, >= 1 (1 is stable; more only reduces the transient error). */
  readonly substeps: number;
}

export const DEFAULT_STEP_OPTIONS: StepOptions = Object.freeze({
  rules: SIMULATION_RULES,
  activationDynamics: true,
  substeps: 1,
});

/** How a new muscle's fiber starts: section 4.1 ('rest': L_CE = L_opt) or at static equilibrium. */
export type MuscleInit = 'rest' | 'equilibrium';

/** A new state (allocates; call once per muscle). */
export function createMuscleState(
  p: MuscleParams,
  activation: number,
  mtuLength: number,
  init: MuscleInit = 'rest',
  rules: MuscleRules = SIMULATION_RULES,
): MuscleState {
  const a = clampActivation(p, activation);
  const fiberLength =
    init === 'rest' ? p.optimalFiberLength : staticEquilibriumFiberLength(p, a, mtuLength, rules);
  return { activation: a, fiberLength, mtuLength };
}

const e = new FiberEval();
const MAX_ITERATIONS = 100;
/** Newton convergence in fiber length, relative to L_opt (moves the tendon force by < 1e-9 F_max). */
const TOLERANCE = 1e-10;

/**
 * One backward-Euler step of the fiber: returns L1 with L1 = L0 + h v_CE(a, L1, mtuLength), leaving `e`
 * evaluated (with partials) at L1. A fiber at its lower bound that would shorten stays there.
 */
export function implicitFiberStep(
  p: MuscleParams,
  activation: number,
  fiberLength: number,
  mtuLength: number,
  h: number,
  rules: MuscleRules,
  ev: FiberEval = e,
): number {
  const lmin = minimumFiberLength(p, rules);
  const l0 = Math.max(fiberLength, lmin);
  evaluateFiber(p, activation, l0, mtuLength, rules, true, ev);
  // Clamped at the lower bound, or already at rest.
  if (ev.velocity === 0 || h <= 0) return l0;
  const tol = TOLERANCE * p.optimalFiberLength;
  // g(L) = L - l0 - h v(L): g(l0) = -h v(l0). Lengthening: the root lies in (l0, L_slack-tendon], where v < 0.
  // Shortening: in [lmin, l0), and g(lmin) <= 0 because v(lmin) >= 0 (clamped fibers do not move).
  let lo: number;
  let hi: number;
  if (ev.velocity > 0) {
    lo = l0;
    hi = fiberLengthFromTendon(p, mtuLength, p.tendonSlackLength);
    if (!(hi > l0)) hi = l0 + h * ev.velocity;
  } else {
    lo = lmin;
    hi = l0;
  }
  let x = l0;
  let g = -h * ev.velocity;
  let boundChecked = false;
  for (let i = 0; i < MAX_ITERATIONS; i++) {
    let next = x - g / (1 - h * ev.dvdL);
    if (!(next > lo) && !boundChecked && lo === lmin) {
      // Newton points below the bound: if g >= 0 just above it, the fiber ends the step clamped there;
      // otherwise go on from that point, which now bounds the root from below.
      boundChecked = true;
      const xb = lmin + tol;
      evaluateFiber(p, activation, xb, mtuLength, rules, true, ev);
      const gb = xb - l0 - h * ev.velocity;
      if (gb >= 0) {
        evaluateFiber(p, activation, lmin, mtuLength, rules, true, ev);
        return lmin;
      }
      lo = xb;
      x = xb;
      g = gb;
      next = x - g / (1 - h * ev.dvdL);
    }
    // x was evaluated last and lies within tol of the root.
    if (Math.abs(next - x) <= tol) break;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    x = next;
    evaluateFiber(p, activation, x, mtuLength, rules, true, ev);
    g = x - l0 - h * ev.velocity;
    if (g === 0) break;
    if (g < 0) lo = x;
    else hi = x;
    if (hi - lo <= tol) break;
  }
  return x;
}

/**
 * Advances `state` by dt (s) to the given excitation and MTU length (m) and fills `out` at the new state.
 * No allocation. out.stepStiffness is d(tendon force)/d(MTU length) of this step.
 */
export function stepMuscle(
  p: MuscleParams,
  state: MuscleState,
  excitation: number,
  mtuLength: number,
  dt: number,
  options: StepOptions,
  out: MuscleOutput,
): void {
  const rules = options.rules;
  const n = options.substeps > 1 ? Math.floor(options.substeps) : 1;
  const h = dt / n;
  const m0 = Number.isFinite(state.mtuLength) ? state.mtuLength : mtuLength;
  let a = state.activation;
  let l = state.fiberLength;
  let m = mtuLength;
  for (let i = 1; i <= n; i++) {
    a = options.activationDynamics ? stepActivation(p, a, excitation, h) : clampActivation(p, excitation);
    m = i === n ? mtuLength : m0 + ((mtuLength - m0) * i) / n;
    l = implicitFiberStep(p, a, l, m, h, rules, e);
  }
  state.activation = a;
  state.fiberLength = l;
  state.mtuLength = mtuLength;
  fillOutput(p, e, out);
  // Step stiffness: L1 solves L1 - L0 - h v(L1, M) = 0, so dL1/dM = h v_M / (1 - h v_L); the tendon length
  // L_MTU - L1 cos(phi) then changes by 1 - dL1/dM / cos(phi).
  if (!e.forceless && !e.clamped && l > minimumFiberLength(p, rules)) {
    const den = 1 - h * e.dvdL;
    const dl = den > 1e-9 ? (h * e.dvdM) / den : 0;
    out.stepStiffness = out.tendonStiffness * (1 - dl / e.cosPhi);
  }
}
