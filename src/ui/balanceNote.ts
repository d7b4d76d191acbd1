// What the Balance control's choice does, as the panel says it under the control (standing only).

import type { Balance, Feet, PelvisMode } from '../host/protocol.ts';

/** The panel's words for a balance on these feet; empty with the pelvis fixed (nothing to balance). */
export function balanceNote(balance: Balance, feet: Feet, pelvis: PelvisMode): string {
  if (pelvis === 'fixed') return '';
  if (balance === 'stance') {
    return 'Quasi-static stance: each tick the ground forces a linear inverted pendulum needs, under the soles, then the muscles by static optimisation.';
  }
  const qp =
    "Whole-body QP: each tick one quadratic programme over the muscle activations and the ground forces under the body's equations of motion, pelvis rows included.";
  return feet === 'hinge'
    ? `${qp} On one-axis ankles a lifted leg waits (the feet cannot roll the COM over one of them): single-leg stance needs Feet "ankle + subtalar".`
    : qp;
}
