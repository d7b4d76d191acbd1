// Per-muscle parameters of the Thelen 2003 muscle, in two presets:
// - 'opensim': every value as the muscle's own in the .osim (what OpenSim 4.6's Thelen2003Muscle uses);
// - 'seed':    the 2014 report's Table 1 for every muscle, zero pennation.
// In both, F_max, L_opt and L_slack come from the model, and derived constants are precomputed here so the
// hot path does no work that depends only on the muscle.
import { acos, cos, exp, sin } from '../math/libm.ts';
import type { Preset } from '../preset.ts';
import type { ThelenMuscle } from '../schema.ts';

/** Thelen's tendon toe: F_toe = 0.33 F_max at the toe strain (Thelen 2003 eq. 3; seed Table 1). */
export const TENDON_F_TOE = 0.33;
/** Thelen's tendon toe shape factor k_toe (Thelen 2003 eq. 3; seed Table 1; OpenSim 4.6 Thelen2003Muscle.cpp). */
export const TENDON_K_TOE = 3;

/** Table 1 of the seed report (corrected as in Thelen 2003, see the notes): the 'seed' preset's constants. */
export const SEED_TABLE_1 = {
  /** v_max, L_opt/s (Table 1 "-12 L_opt/s": the minus marks shortening). */
  maxContractionVelocity: 12,
  /** gamma, force-length shape factor (Table 1, eq. 5). */
  kShapeActive: 0.45,
  /** F_len, maximum normalised lengthening force (Table 1, eq. 8). */
  flen: 1.4,
  /** eps_0^M, passive muscle strain at F_max (Table 1, eq. 2). */
  fmaxMuscleStrain: 0.6,
  /** k^PE, passive shape factor (Table 1, eq. 2). */
  kShapePassive: 4,
  /** eps_ref, tendon strain at F_max (Table 1 "0.04 L_slack"). */
  fmaxTendonStrain: 0.04,
  /** A_f, force-velocity shape factor (Table 1, eq. 8). */
  af: 0.3,
  /** eps_toe = 0.609 eps_ref (Table 1, typo corrected per Thelen 2003). */
  eToeOverEpsRef: 0.609,
  /** k_lin = 1.712 / eps_ref (Table 1, typo corrected per Thelen 2003). */
  kLinTimesEpsRef: 1.712,
} as const;

/** OpenSim 4.6 Thelen2003Muscle.cpp defaults, used by 'seed' for what Table 1 does not give. */
export const OPENSIM_DEFAULTS = {
  /** fv_linear_extrap_threshold: f-v is linear beyond 0.95 F_len a f_L (OpenSim 4.6 Thelen2003Muscle.cpp). */
  fvLinearExtrapThreshold: 0.95,
  /** minimum_activation (OpenSim 4.6 Thelen2003Muscle.cpp). */
  minimumActivation: 0.01,
  /** maximum_pennation_angle = acos(0.1) (OpenSim 4.6 Thelen2003Muscle.cpp). */
  maximumPennationAngle: acos(0.1),
} as const;

/** Everything the muscle equations need, SI units, plus constants derived from them. Treat as read-only. */
export interface MuscleParams {
  readonly name: string;
  readonly preset: Preset;
  /** F_max, N. */
  readonly maxIsometricForce: number;
  /** L_opt, m. */
  readonly optimalFiberLength: number;
  /** L_slack, m. */
  readonly tendonSlackLength: number;
  /** Pennation angle at L_opt, rad. */
  readonly pennationAngleAtOptimal: number;
  /** v_max, L_opt/s (positive; shortening velocities are negative). */
  readonly maxContractionVelocity: number;
  /** gamma (KshapeActive). */
  readonly kShapeActive: number;
  /** k^PE (KshapePassive). */
  readonly kShapePassive: number;
  /** eps_0^M (FmaxMuscleStrain). */
  readonly fmaxMuscleStrain: number;
  /** eps_ref (FmaxTendonStrain). */
  readonly fmaxTendonStrain: number;
  /** Tendon strain where the toe ends. */
  readonly eToe: number;
  /** Slope of the linear tendon region, F_max per unit strain. */
  readonly kLin: number;
  readonly af: number;
  readonly flen: number;
  readonly fvLinearExtrapThreshold: number;
  readonly maximumPennationAngle: number;
  readonly minimumActivation: number;
  /** s */
  readonly activationTimeConstant: number;
  /** s */
  readonly deactivationTimeConstant: number;

  // Derived (MuscleFixedWidthPennationModel and precomputed curve constants).
  /** L_opt sin(pennation at optimal): the constant height of the fixed-width parallelogram, m. */
  readonly parallelogramHeight: number;
  readonly maximumSinPennation: number;
  /** cos(max pennation): cos(phi) of a fiber at its minimum length. */
  readonly maximumCosPennation: number;
  /** OpenSim's minimum fiber length (height / sin(max pennation); 0 for an unpennated muscle), m. */
  readonly minimumFiberLength: number;
  /** Section 4.1 eq. 10: rest MTU length L_opt + L_slack, m. */
  readonly restMtuLength: number;
  /** v_max L_opt, m/s. */
  readonly maxFiberVelocity: number;
  /** 1 / (exp(k^PE) - 1). */
  readonly passiveScale: number;
  /** F_toe / (exp(k_toe) - 1). */
  readonly toeScale: number;
}

/** OpenSim's exact toe strain: eps_toe = 99 eps0 e^3 / (166 e^3 - 67) (OpenSim 4.6 Thelen2003Muscle.cpp calcfse). */
export function openSimToeStrain(eps0: number): number {
  const e3 = exp(3);
  return (99 * eps0 * e3) / (166 * e3 - 67);
}

/** OpenSim's exact linear stiffness: k_lin = 0.67 / (eps0 - eps_toe) (OpenSim 4.6 Thelen2003Muscle.cpp calcfse). */
export function openSimLinearStiffness(eps0: number): number {
  return 0.67 / (eps0 - openSimToeStrain(eps0));
}

interface Shape {
  maxContractionVelocity: number;
  kShapeActive: number;
  kShapePassive: number;
  fmaxMuscleStrain: number;
  fmaxTendonStrain: number;
  eToe: number;
  kLin: number;
  af: number;
  flen: number;
  fvLinearExtrapThreshold: number;
  maximumPennationAngle: number;
  minimumActivation: number;
  pennationAngleAtOptimal: number;
}

function seedShape(): Shape {
  const t = SEED_TABLE_1;
  return {
    maxContractionVelocity: t.maxContractionVelocity,
    kShapeActive: t.kShapeActive,
    kShapePassive: t.kShapePassive,
    fmaxMuscleStrain: t.fmaxMuscleStrain,
    fmaxTendonStrain: t.fmaxTendonStrain,
    eToe: t.eToeOverEpsRef * t.fmaxTendonStrain,
    kLin: t.kLinTimesEpsRef / t.fmaxTendonStrain,
    af: t.af,
    flen: t.flen,
    fvLinearExtrapThreshold: OPENSIM_DEFAULTS.fvLinearExtrapThreshold,
    maximumPennationAngle: OPENSIM_DEFAULTS.maximumPennationAngle,
    minimumActivation: OPENSIM_DEFAULTS.minimumActivation,
    // Seed report section 2.2: "all muscles appear to have pennation angle equal to 0".
    pennationAngleAtOptimal: 0,
  };
}

function openSimShape(m: ThelenMuscle): Shape {
  return {
    maxContractionVelocity: m.maxContractionVelocity,
    kShapeActive: m.kShapeActive,
    kShapePassive: m.kShapePassive,
    fmaxMuscleStrain: m.fmaxMuscleStrain,
    fmaxTendonStrain: m.fmaxTendonStrain,
    eToe: openSimToeStrain(m.fmaxTendonStrain),
    kLin: openSimLinearStiffness(m.fmaxTendonStrain),
    af: m.af,
    flen: m.flen,
    fvLinearExtrapThreshold: m.fvLinearExtrapThreshold,
    maximumPennationAngle: m.maximumPennationAngle,
    minimumActivation: m.minimumActivation,
    pennationAngleAtOptimal: m.pennationAngleAtOptimal,
  };
}

/** The parameters of one muscle in a preset. Throws on values OpenSim would reject. */
export function muscleParams(muscle: ThelenMuscle, preset: Preset): MuscleParams {
  const s = preset === 'seed' ? seedShape() : openSimShape(muscle);
  if (!(s.flen > 1)) throw new Error(`${muscle.name}: Flen must exceed 1`);
  if (!(s.fvLinearExtrapThreshold > 1 / s.flen)) {
    throw new Error(`${muscle.name}: fv_linear_extrap_threshold must exceed 1/Flen`);
  }
  if (!(s.minimumActivation >= 0 && s.minimumActivation < 1)) {
    throw new Error(`${muscle.name}: minimum activation must lie in [0, 1)`);
  }
  if (!(s.pennationAngleAtOptimal >= 0 && s.pennationAngleAtOptimal < Math.PI / 2)) {
    throw new Error(`${muscle.name}: pennation angle at optimal must lie in [0, pi/2)`);
  }
  const ofl = muscle.optimalFiberLength;
  const height = ofl * sin(s.pennationAngleAtOptimal);
  const maxSin = sin(s.maximumPennationAngle);
  // MuscleFixedWidthPennationModel::extendFinalizeFromProperties (OpenSim 4.6).
  const minimumFiberLength = s.maximumPennationAngle > 1e-14 ? height / maxSin : 0.01 * ofl;
  return {
    name: muscle.name,
    preset,
    maxIsometricForce: muscle.maxIsometricForce,
    optimalFiberLength: ofl,
    tendonSlackLength: muscle.tendonSlackLength,
    pennationAngleAtOptimal: s.pennationAngleAtOptimal,
    maxContractionVelocity: s.maxContractionVelocity,
    kShapeActive: s.kShapeActive,
    kShapePassive: s.kShapePassive,
    fmaxMuscleStrain: s.fmaxMuscleStrain,
    fmaxTendonStrain: s.fmaxTendonStrain,
    eToe: s.eToe,
    kLin: s.kLin,
    af: s.af,
    flen: s.flen,
    fvLinearExtrapThreshold: s.fvLinearExtrapThreshold,
    maximumPennationAngle: s.maximumPennationAngle,
    minimumActivation: s.minimumActivation,
    // Both presets use the model's time constants (the seed had no activation dynamics at all).
    activationTimeConstant: muscle.activationTimeConstant,
    deactivationTimeConstant: muscle.deactivationTimeConstant,
    parallelogramHeight: height,
    maximumSinPennation: maxSin,
    maximumCosPennation: cos(s.maximumPennationAngle),
    minimumFiberLength,
    restMtuLength: ofl + muscle.tendonSlackLength,
    maxFiberVelocity: s.maxContractionVelocity * ofl,
    passiveScale: 1 / (exp(s.kShapePassive) - 1),
    toeScale: TENDON_F_TOE / (exp(TENDON_K_TOE) - 1),
  };
}
