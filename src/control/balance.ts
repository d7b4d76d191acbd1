// The free-pelvis balances, named apart from their code so that the page can name them without loading it.

/**
 * How the body is balanced with the pelvis free: 'stance' (the quasi-static ground forces added to the joints'
 * hold torques, then static optimisation: stance.ts) or 'qp' (the whole-body QP over activations and contact
 * forces under the equations of motion: wholeBody.ts).
 */
export const BALANCES = ['stance', 'qp'] as const;
export type Balance = (typeof BALANCES)[number];

/**
 * The balance where none is named (controller, CLI, link, worker): the whole-body QP, the formulation of
 * Lee et al. 2014 (measured against the stance in README "Standing").
 */
export const DEFAULT_BALANCE: Balance = 'qp';

/**
 * Rapier's solver substeps (SimulationOptions.solverIterations) a balance needs where the Simulation's own do not
 * do, or undefined: on subtalar feet the quasi-static stance needs 3 of 16 PGS iterations (on the Simulation's
 * 2 x 16 it held 4 and 1 of the 7 single-leg cases of `bench-stance.ts --balance stance --subtalar true --only mid`,
 * seed and opensim, and 7 and 7 on 3 x 16); the whole-body QP holds them all on 2 x 16.
 */
export function solverIterationsFor(balance: Balance, subtalar: boolean): number | undefined {
  return balance === 'stance' && subtalar ? 3 : undefined;
}
