import { describe, expect, it } from 'vitest';
import { BALANCES, FEET } from '../../src/host/protocol.ts';
import { balanceNote } from '../../src/ui/balanceNote.ts';

describe('balance note', () => {
  it('says what each balance does standing, and on one-axis ankles what the QP cannot; nothing on the bench', () => {
    expect(balanceNote('stance', 'hinge', 'free')).toMatch(/^Quasi-static stance/);
    expect(balanceNote('stance', 'subtalar', 'free')).toBe(balanceNote('stance', 'hinge', 'free'));
    expect(balanceNote('qp', 'subtalar', 'free')).toMatch(/^Whole-body QP: .*pelvis rows included\.$/);
    expect(balanceNote('qp', 'hinge', 'free')).toMatch(
      /a lifted leg waits .* needs Feet "ankle \+ subtalar"\.$/,
    );
    for (const b of BALANCES) for (const f of FEET) expect(balanceNote(b, f, 'fixed')).toBe('');
  });
});
