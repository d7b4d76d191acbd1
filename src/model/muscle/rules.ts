// The seed report's section 4.1 assumptions, as switches. The 'seed' preset runs with all of them on; OpenSim has
// none of them, so the 'opensim' preset (src/model/preset.ts presetRules) and every comparison with OpenSim run
// OPENSIM_RULES.

export interface MuscleRules {
  /** No force while the MTU is shorter than 50% or longer than 150% of its rest length L_opt + L_slack. */
  readonly mtuRange: boolean;
  /** The fiber cannot shorten below 0.5 L_opt (in addition to OpenSim's own minimum fiber length). */
  readonly minFiberLength: boolean;
  /** f_L is floored at 0.01 (keeps eq. 7 away from its singularity). */
  readonly activeForceLengthFloor: boolean;
}

/** Section 4.1: "beyond the 150% or less than 50% of their rest length, they don't produce any force". */
export const MTU_MIN_RATIO = 0.5;
export const MTU_MAX_RATIO = 1.5;
/** Section 4.1: "when the fiber length L_CE ... is less than 50% of the optimal fiber length ... cannot contract". */
export const MIN_NORM_FIBER_LENGTH = 0.5;
/** Section 4.1: f_L "is no smaller than 0.01". */
export const ACTIVE_FORCE_LENGTH_FLOOR = 0.01;

/** The 'seed' preset's rules: every section 4.1 assumption on. */
export const SIMULATION_RULES: MuscleRules = Object.freeze({
  mtuRange: true,
  minFiberLength: true,
  activeForceLengthFloor: true,
});

/** Plain OpenSim 4.6 Thelen2003Muscle: no section 4.1 rule. */
export const OPENSIM_RULES: MuscleRules = Object.freeze({
  mtuRange: false,
  minFiberLength: false,
  activeForceLengthFloor: false,
});
