// The two presets: the seed report's (Table 1: an 86 kg ragdoll, g = 9.81, its muscle constants, its section
// 4.1 muscle rules) and the model's own (gait2392's 75.16 kg and 9.80665, every muscle as in the .osim and as
// OpenSim 4.6's Thelen2003Muscle runs it: none of the section 4.1 rules).

import { hypot3 } from './math/libm.ts';
import { type MuscleRules, OPENSIM_RULES, SIMULATION_RULES } from './muscle/rules.ts';
import type { Model } from './schema.ts';

/** The same names as the model core's muscle presets (src/model/muscle/params.ts). */
export type Preset = 'seed' | 'opensim';
export const PRESETS: readonly Preset[] = ['seed', 'opensim'];

/** Seed report Table 1: "Ragdoll weight 86 kg". */
const SEED_TOTAL_MASS = 86;
/** Seed report Table 1: "Gravity 9.81 m/s^2". */
const SEED_GRAVITY = 9.81;

export interface PresetValues {
  /** Total ragdoll mass, kg (masses and inertias scale uniformly to it). */
  readonly totalMass: number;
  /** Gravity magnitude, m/s^2, pointing along the model's gravity direction (-y). */
  readonly gravity: number;
}

export function presetValues(model: Model, preset: Preset): PresetValues {
  if (preset === 'seed') return { totalMass: SEED_TOTAL_MASS, gravity: SEED_GRAVITY };
  const [gx, gy, gz] = model.gravity;
  return { totalMass: model.bodies.reduce((s, b) => s + b.mass, 0), gravity: hypot3(gx, gy, gz) };
}

/** The muscle rules a preset runs by default: the seed report's section 4.1 for 'seed', OpenSim's for 'opensim'. */
export function presetRules(preset: Preset): MuscleRules {
  return preset === 'seed' ? SIMULATION_RULES : OPENSIM_RULES;
}
