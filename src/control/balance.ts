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
