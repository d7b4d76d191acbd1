// The selected muscle's Thelen curves, sampled for the plots, with its live operating point. Uses the model
// core's curve functions, so the plots show exactly what the simulation computes.
import { activeForceLength, passiveForceLength } from '../model/muscle/curves.ts';
import { forceVelocityMultiplier } from '../model/muscle/forceVelocity.ts';
import type { MuscleParams } from '../model/muscle/params.ts';

/** Normalised fiber lengths plotted (L / L_opt); Thelen's active curve is ~0 outside. */
export const LENGTH_RANGE: readonly [number, number] = [0.4, 1.8];
/** Normalised fiber velocities plotted (v / (v_max L_opt)): v_max shortening to v_max lengthening. */
export const VELOCITY_RANGE: readonly [number, number] = [-1, 1];

export interface LengthCurves {
  readonly lceN: number[];
  /** a f_L */
  readonly active: number[];
  /** f_PE */
  readonly passive: number[];
  /** a f_L + f_PE (isometric fiber force / F_max) */
  readonly total: number[];
}

export function lengthCurves(p: MuscleParams, activation: number, samples = 71): LengthCurves {
  const out: LengthCurves = { lceN: [], active: [], passive: [], total: [] };
  for (let i = 0; i < samples; i++) {
    const x = LENGTH_RANGE[0] + ((LENGTH_RANGE[1] - LENGTH_RANGE[0]) * i) / (samples - 1);
    const a = activation * activeForceLength(p, x);
    const pe = passiveForceLength(p, x);
    out.lceN.push(x);
    out.active.push(a);
    out.passive.push(pe);
    out.total.push(a + pe);
  }
  return out;
}

export interface VelocityCurve {
  readonly vN: number[];
  /** f_V at the given activation (f_L = 1). */
  readonly fv: number[];
}

export function velocityCurve(p: MuscleParams, activation: number, samples = 81): VelocityCurve {
  const a = Math.max(activation, p.minimumActivation, 1e-3);
  const out: VelocityCurve = { vN: [], fv: [] };
  for (let i = 0; i < samples; i++) {
    const v = VELOCITY_RANGE[0] + ((VELOCITY_RANGE[1] - VELOCITY_RANGE[0]) * i) / (samples - 1);
    out.vN.push(v);
    out.fv.push(forceVelocityMultiplier(p, a, 1, v));
  }
  return out;
}

/** Where the muscle works now, on both plots. */
export interface OperatingPoint {
  readonly lceN: number;
  /** a f_L(lceN) + f_PE(lceN) */
  readonly lengthForce: number;
  /** Normalised fiber velocity, from the change of fiber length between two frames. */
  readonly vN: number;
  readonly fv: number;
}

export function operatingPoint(
  p: MuscleParams,
  activation: number,
  fiberLength: number,
  fiberVelocity: number,
): OperatingPoint {
  const lceN = fiberLength / p.optimalFiberLength;
  const vN = fiberVelocity / p.maxFiberVelocity;
  const a = Math.max(activation, p.minimumActivation, 1e-3);
  return {
    lceN,
    lengthForce: activation * activeForceLength(p, lceN) + passiveForceLength(p, lceN),
    vN,
    fv: forceVelocityMultiplier(p, a, 1, vN),
  };
}
