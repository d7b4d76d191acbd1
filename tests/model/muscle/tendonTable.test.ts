import { describe, expect, it } from 'vitest';
import { tendonForceLength } from '../../../src/model/muscle/curves.ts';
import { muscleParams } from '../../../src/model/muscle/params.ts';
import { OPENSIM_RULES, SIMULATION_RULES } from '../../../src/model/muscle/rules.ts';
import { TendonTable } from '../../../src/model/muscle/tendonTable.ts';
import { isForceless } from '../../../src/model/muscle/thelen.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();

describe('TendonTable', () => {
  for (const [preset, rules] of [
    ['seed', SIMULATION_RULES],
    ['opensim', OPENSIM_RULES],
  ] as const) {
    it(`gives tendonForceLength's bits, off where isForceless (${preset})`, () => {
      const params = model.muscles.map((m) => muscleParams(m, preset));
      const table = new TendonTable(params, rules);
      const n = params.length;
      const along = Float64Array.from(params, (p) => p.optimalFiberLength);
      const tensions = new Float64Array(n);
      let forceless = 0;
      let toe = 0;
      let linear = 0;
      // MTU lengths from slack tendons to past the toe, and outside the 50-150% rule's range.
      for (const ratio of [0.3, 0.9, 0.99, 1, 1.005, 1.01, 1.02, 1.05, 1.2, 1.6]) {
        const lengths = Float64Array.from(params, (p) => ratio * p.restMtuLength);
        tensions.fill(-1);
        table.held(lengths, along, tensions, 2, 3);
        params.forEach((p, m) => {
          if ((m - 2) % 3 === 0) {
            expect(tensions[m], 'skipped').toBe(-1);
            return;
          }
          const tlN = (lengths[m]! - along[m]!) / p.tendonSlackLength;
          const off = isForceless(p, lengths[m]!, rules);
          const expected = off ? 0 : p.maxIsometricForce * tendonForceLength(p, tlN);
          expect(Object.is(tensions[m], expected), `${p.name} at ${ratio}`).toBe(true);
          if (off) forceless++;
          else if (tlN - 1 > p.eToe) linear++;
          else if (tlN > 1) toe++;
        });
      }
      // Every branch was taken (the MTU-range rule only in the seed preset).
      expect(toe).toBeGreaterThan(0);
      expect(linear).toBeGreaterThan(0);
      if (preset === 'seed') expect(forceless).toBeGreaterThan(0);
      else expect(forceless).toBe(0);
    });
  }
});
