// The selected muscle's curves in the three muscle models (Thelen 2003 under the preset, Millard 2012 from its
// model file, De Groote 2016 converted from Thelen), sampled for the plots, with its live operating point under
// the muscle model that runs. Uses the model core's curve functions, so the plots show exactly what the
// simulation computes.

import { exp } from '../model/math/libm.ts';
import type { MuscleModelName } from '../model/muscle/choice.ts';
import { activeForceLength, passiveForceLength } from '../model/muscle/curves.ts';
import {
  activeForceLength as deGrooteActive,
  forceVelocity as deGrooteForceVelocity,
  KPE,
} from '../model/muscle/degroote/curves.ts';
import { type DeGrooteParams, deGrooteParams } from '../model/muscle/degroote/params.ts';
import { forceVelocityMultiplier } from '../model/muscle/forceVelocity.ts';
import { type MillardParams, millardParams } from '../model/muscle/millard/params.ts';
import type { MuscleParams } from '../model/muscle/params.ts';
import type { DeGrooteMuscle, MillardMuscle } from '../model/schema.ts';

/** Normalised fiber lengths plotted (L / L_opt); the active curves are ~0 outside. */
export const LENGTH_RANGE: readonly [number, number] = [0.4, 1.8];
/** Normalised fiber velocities plotted (v / (v_max L_opt)): v_max shortening to v_max lengthening. */
export const VELOCITY_RANGE: readonly [number, number] = [-1, 1];

/** One muscle in the three models, and which of them runs. */
export interface MuscleCurves {
  readonly current: MuscleModelName;
  readonly thelen: MuscleParams;
  /** null: the Millard model file did not load. */
  readonly millard: MillardParams | null;
  readonly degroote: DeGrooteParams;
}

export function muscleCurves(
  current: MuscleModelName,
  thelen: MuscleParams,
  millard: MillardMuscle | null,
  degroote: DeGrooteMuscle,
): MuscleCurves {
  return {
    current,
    thelen,
    millard: millard ? millardParams(millard) : null,
    degroote: deGrooteParams(degroote),
  };
}

/** f_L, f_PE and f_V (at activation a) of one model. */
interface Curves {
  active(lceN: number): number;
  passive(lceN: number): number;
  velocity(vN: number, a: number): number;
  /** v_max L_opt, m/s, and L_opt, m. */
  readonly maxFiberVelocity: number;
  readonly optimalFiberLength: number;
}

function curvesOf(c: MuscleCurves, model: MuscleModelName): Curves | null {
  if (model === 'thelen') {
    const p = c.thelen;
    return {
      active: (x) => activeForceLength(p, x),
      passive: (x) => passiveForceLength(p, x),
      // Thelen's f_V depends on activation (its force-velocity curve is a function of a f_L).
      velocity: (v, a) => forceVelocityMultiplier(p, Math.max(a, p.minimumActivation, 1e-3), 1, v),
      maxFiberVelocity: p.maxFiberVelocity,
      optimalFiberLength: p.optimalFiberLength,
    };
  }
  if (model === 'millard') {
    const p = c.millard;
    if (!p) return null;
    return {
      active: (x) => p.activeForceLength.value(x),
      passive: (x) => p.fiberForceLength.value(x),
      velocity: (v) => p.forceVelocity.value(v),
      maxFiberVelocity: p.maxFiberVelocity,
      optimalFiberLength: p.optimalFiberLength,
    };
  }
  const p = c.degroote;
  return {
    active: (x) => deGrooteActive(x, p.activeForceWidthScale),
    passive: (x) =>
      p.ignorePassiveFiberForce
        ? 0
        : (exp((KPE * (x - 1)) / p.passiveFiberStrainAtOneNormForce) - p.passiveOffset) /
          p.passiveDenominator,
    velocity: (v) => deGrooteForceVelocity(v),
    maxFiberVelocity: p.maxFiberVelocity,
    optimalFiberLength: p.optimalFiberLength,
  };
}

export interface LengthCurves {
  readonly lceN: number[];
  /** a f_L per model (NaN where a model is missing). */
  readonly thelen: number[];
  readonly millard: number[];
  readonly degroote: number[];
  /** f_PE of the current model. */
  readonly passive: number[];
  /** a f_L + f_PE of the current model (isometric fiber force / F_max). */
  readonly total: number[];
}

const MODELS: readonly MuscleModelName[] = ['thelen', 'millard', 'degroote'];

export function lengthCurves(c: MuscleCurves, activation: number, samples = 71): LengthCurves {
  const out: LengthCurves = { lceN: [], thelen: [], millard: [], degroote: [], passive: [], total: [] };
  const models = MODELS.map((m) => curvesOf(c, m));
  const current = curvesOf(c, c.current)!;
  for (let i = 0; i < samples; i++) {
    const x = LENGTH_RANGE[0] + ((LENGTH_RANGE[1] - LENGTH_RANGE[0]) * i) / (samples - 1);
    out.lceN.push(x);
    MODELS.forEach((m, k) => {
      const curves = models[k];
      out[m].push(curves ? activation * curves.active(x) : Number.NaN);
    });
    const pe = current.passive(x);
    out.passive.push(pe);
    out.total.push(activation * current.active(x) + pe);
  }
  return out;
}

export interface VelocityCurves {
  readonly vN: number[];
  /** f_V per model (f_L = 1; Thelen's at the given activation). */
  readonly thelen: number[];
  readonly millard: number[];
  readonly degroote: number[];
}

export function velocityCurves(c: MuscleCurves, activation: number, samples = 81): VelocityCurves {
  const out: VelocityCurves = { vN: [], thelen: [], millard: [], degroote: [] };
  const models = MODELS.map((m) => curvesOf(c, m));
  for (let i = 0; i < samples; i++) {
    const v = VELOCITY_RANGE[0] + ((VELOCITY_RANGE[1] - VELOCITY_RANGE[0]) * i) / (samples - 1);
    out.vN.push(v);
    MODELS.forEach((m, k) => {
      const curves = models[k];
      out[m].push(curves ? curves.velocity(v, activation) : Number.NaN);
    });
  }
  return out;
}

/** Where the muscle works now, on both plots, under the current model. */
export interface OperatingPoint {
  readonly lceN: number;
  /** a f_L(lceN) + f_PE(lceN) */
  readonly lengthForce: number;
  /** Normalised fiber velocity, from the change of fiber length between two frames. */
  readonly vN: number;
  readonly fv: number;
}

export function operatingPoint(
  c: MuscleCurves,
  activation: number,
  fiberLength: number,
  fiberVelocity: number,
): OperatingPoint {
  const curves = curvesOf(c, c.current)!;
  const lceN = fiberLength / curves.optimalFiberLength;
  const vN = fiberVelocity / curves.maxFiberVelocity;
  return {
    lceN,
    lengthForce: activation * curves.active(lceN) + curves.passive(lceN),
    vN,
    fv: curves.velocity(vN, activation),
  };
}
