// Thelen's force-velocity relation, both ways, with OpenSim's linear extrapolation.
//
// Eqs. 7-8 give the normalised fiber velocity from the active fiber force F = a f_L f_V (normalised by F_max).
// They are singular where F reaches F_len a f_L and meaningless for F < 0 (passive force above tendon force), so
// OpenSim 4.6 (Thelen2003Muscle::calcdlceN) continues them linearly beyond F <= 0 and F >= thr F_len a f_L with
// thr = fv_linear_extrap_threshold. Velocities are in L_opt / s divided by v_max (so -1 is v_max shortening).
import type { MuscleParams } from './params.ts';

/**
 * The activation scaling of the maximum shortening velocity, 0.25 + 0.75 a (seed report eq. 7, after Thelen 2003;
 * OpenSim 4.6 Thelen2003Muscle::calcdlceN): a fully active fiber shortens at up to v_max, a barely active one v_max / 4.
 */
export const velocityScale = (a: number): number => 0.25 + 0.75 * a;

/** Partial derivatives of the normalised fiber velocity, filled by normFiberVelocityPartials. */
export interface ForceVelocityPartials {
  /** d dlceN / d F (F normalised by F_max). */
  dForce: number;
  /** d dlceN / d (a f_L). */
  dActiveLimit: number;
}

/**
 * The inverted force-velocity relation (eqs. 7-8, OpenSim's calcdlceN): normalised fiber velocity for
 * activation `a`, `afl` = a f_L and active fiber force `force` = a f_L f_V (all normalised by F_max).
 */
export function normFiberVelocity(p: MuscleParams, a: number, afl: number, force: number): number {
  const af = p.af;
  const flen = p.flen;
  const c = velocityScale(a);
  const thr = p.fvLinearExtrapThreshold;
  const asyE = afl * flen;
  if (force > 0 && force < asyE * thr) {
    // Thelen 2003: concentric below a f_L, eccentric above.
    const b = force <= afl ? afl + force / af : ((2 + 2 / af) * (afl * flen - force)) / (flen - 1);
    return (c * (force - afl)) / b;
  }
  // Linear extrapolation from the last point where eqs. 7-8 hold.
  let f0: number;
  let b: number;
  let db: number;
  if (force <= 0) {
    f0 = 0;
    b = afl + f0 / af;
    db = 1 / af;
  } else {
    f0 = thr * asyE;
    b = ((2 + 2 / af) * (afl * flen - f0)) / (flen - 1);
    db = -(2 + 2 / af) / (flen - 1);
  }
  const v0 = (c * (f0 - afl)) / b;
  const slope = c / b - ((c * (f0 - afl)) / (b * b)) * db;
  return v0 + slope * (force - f0);
}

/** normFiberVelocity, also writing its partial derivatives into `out`. */
export function normFiberVelocityPartials(
  p: MuscleParams,
  a: number,
  afl: number,
  force: number,
  out: ForceVelocityPartials,
): number {
  const af = p.af;
  const flen = p.flen;
  const c = velocityScale(a);
  const thr = p.fvLinearExtrapThreshold;
  const k = (2 + 2 / af) / (flen - 1);
  if (force > 0 && force < afl * flen * thr) {
    const d = force - afl;
    if (force <= afl) {
      const b = afl + force / af;
      out.dForce = c / b - (c * d) / (b * b) / af;
      out.dActiveLimit = -c / b - (c * d) / (b * b);
      return (c * d) / b;
    }
    const b = k * (afl * flen - force);
    out.dForce = c / b + (c * d * k) / (b * b);
    out.dActiveLimit = -c / b - (c * d * k * flen) / (b * b);
    return (c * d) / b;
  }
  // In both extrapolated regions dlceN = v0 + S force / afl with v0, S independent of afl.
  let s: number;
  let v0: number;
  if (force <= 0) {
    s = c * (1 + 1 / af);
    v0 = -c;
  } else {
    const q = 1 - thr;
    s = (c * (flen - 1)) / (k * flen * flen * q * q);
    v0 = (c * (thr * flen - 1)) / (k * flen * q) - s * thr * flen;
  }
  out.dForce = s / afl;
  out.dActiveLimit = (-s * force) / (afl * afl);
  return v0 + (s * force) / afl;
}

/**
 * The force-velocity multiplier f_V for a normalised fiber velocity: the inverse of normFiberVelocity
 * (OpenSim's calcfvInv, which solves it by Newton; each piece is linear-fractional, so here it is exact).
 * Like OpenSim, never negative.
 */
export function forceVelocityMultiplier(p: MuscleParams, a: number, fal: number, dlceN: number): number {
  const af = p.af;
  const flen = p.flen;
  const thr = p.fvLinearExtrapThreshold;
  const c = velocityScale(a);
  const k = (2 + 2 / af) / (flen - 1);
  const afl = a * fal;
  const q = 1 - thr;
  const vThr = (c * (thr * flen - 1)) / (k * flen * q);
  let force: number;
  if (dlceN <= -c) {
    force = ((dlceN + c) * afl) / (c * (1 + 1 / af));
  } else if (dlceN <= 0) {
    force = (afl * (c + dlceN)) / (c - dlceN / af);
  } else if (dlceN < vThr) {
    force = (afl * (c + dlceN * k * flen)) / (c + dlceN * k);
  } else {
    const s = (c * (flen - 1)) / (k * flen * flen * q * q);
    force = thr * flen * afl + ((dlceN - vThr) * afl) / s;
  }
  return Math.max(0, force / afl);
}
