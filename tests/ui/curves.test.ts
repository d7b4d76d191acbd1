// The selected muscle's plotted curves: the three muscle models side by side, the operating point under the one
// that runs.
import { describe, expect, it } from 'vitest';
import { replaceMusclesWithDeGroote } from '../../src/model/muscle/degroote/convert.ts';
import { muscleParams } from '../../src/model/muscle/params.ts';
import type { DeGrooteMuscle, MillardMuscle } from '../../src/model/schema.ts';
import { lengthCurves, muscleCurves, operatingPoint, velocityCurves } from '../../src/ui/curves.ts';
import { loadRepoMillardModel, loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const i = model.muscles.findIndex((m) => m.name === 'vas_int_r');
const curves = (current: 'thelen' | 'millard' | 'degroote') =>
  muscleCurves(
    current,
    muscleParams(model.muscles[i]!, 'opensim'),
    loadRepoMillardModel().muscles[i] as MillardMuscle,
    replaceMusclesWithDeGroote(model).muscles[i] as DeGrooteMuscle,
  );

describe('muscle curves in three models', () => {
  it('every active force-length curve peaks at a near L_opt, every force-velocity curve is 1 at rest', () => {
    const lc = lengthCurves(curves('thelen'), 0.5, 71);
    const at1 = lc.lceN.findIndex((x) => Math.abs(x - 1) < 1e-9);
    for (const m of ['thelen', 'millard', 'degroote'] as const) {
      expect(lc[m][at1]).toBeCloseTo(0.5, 6);
      // De Groote's Gaussian sum peaks a hair off L_opt (f_L 1.0008 there).
      expect(Math.max(...lc[m])).toBeLessThan(0.5 * 1.001);
    }
    const vc = velocityCurves(curves('thelen'), 1, 81);
    const at0 = vc.vN.findIndex((v) => Math.abs(v) < 1e-9);
    for (const m of ['thelen', 'millard', 'degroote'] as const) {
      expect(vc[m][at0]).toBeCloseTo(1, 6);
      // Shortening at v_max: no force left (Thelen's and De Groote's exactly 0, Millard's at its floor).
      expect(vc[m][0]).toBeLessThan(0.02);
    }
    // The models differ (the point of plotting them together).
    expect(lc.millard).not.toEqual(lc.thelen);
    expect(lc.degroote).not.toEqual(lc.thelen);
  });

  it('the passive curve and the operating point are the running model', () => {
    const t = lengthCurves(curves('thelen'), 0.5);
    const d = lengthCurves(curves('degroote'), 0.5);
    expect(d.passive).not.toEqual(t.passive);
    expect(d.thelen).toEqual(t.thelen);
    const lopt = model.muscles[i]!.optimalFiberLength;
    for (const m of ['thelen', 'millard', 'degroote'] as const) {
      const op = operatingPoint(curves(m), 0.5, 1.2 * lopt, 0);
      const lc = lengthCurves(curves(m), 0.5, 71);
      const k = lc.lceN.findIndex((x) => Math.abs(x - 1.2) < 1e-9);
      expect(op.lceN).toBeCloseTo(1.2, 12);
      expect(op.lengthForce).toBeCloseTo(lc.total[k]!, 12);
      expect(op.fv).toBeCloseTo(1, 6);
    }
  });
});
