// The two presets: per-muscle F_max, L_opt, L_slack always from the model; 'seed' Table 1 and zero pennation;
// 'opensim' each muscle's own values.
import { describe, expect, it } from 'vitest';
import { muscleParams, OPENSIM_DEFAULTS, SEED_TABLE_1 } from '../../../src/model/muscle/index.ts';
import type { Muscle } from '../../../src/model/schema.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();

describe('muscleParams', () => {
  it('seed: Table 1 for every muscle, zero pennation, the model F_max, L_opt, L_slack and time constants', () => {
    for (const m of model.muscles) {
      const p = muscleParams(m, 'seed');
      expect(p.preset).toBe('seed');
      expect([p.maxIsometricForce, p.optimalFiberLength, p.tendonSlackLength]).toEqual([
        m.maxIsometricForce,
        m.optimalFiberLength,
        m.tendonSlackLength,
      ]);
      expect(p.pennationAngleAtOptimal).toBe(0);
      expect(p.parallelogramHeight).toBe(0);
      expect(p.maxContractionVelocity).toBe(12);
      expect(p.kShapeActive).toBe(0.45);
      expect(p.flen).toBe(1.4);
      expect(p.fmaxMuscleStrain).toBe(0.6);
      expect(p.kShapePassive).toBe(4);
      expect(p.fmaxTendonStrain).toBe(0.04);
      expect(p.af).toBe(0.3);
      expect(p.eToe).toBeCloseTo(0.609 * 0.04, 15);
      expect(p.kLin).toBeCloseTo(1.712 / 0.04, 12);
      expect(p.fvLinearExtrapThreshold).toBe(0.95);
      expect(p.minimumActivation).toBe(0.01);
      expect(p.activationTimeConstant).toBe(m.activationTimeConstant);
      expect(p.deactivationTimeConstant).toBe(m.deactivationTimeConstant);
      expect(p.restMtuLength).toBe(m.optimalFiberLength + m.tendonSlackLength);
      expect(p.maxFiberVelocity).toBeCloseTo(12 * m.optimalFiberLength, 15);
    }
    expect(SEED_TABLE_1.maxContractionVelocity).toBe(12);
  });

  it("opensim: each muscle's own values, and OpenSim's minimum fiber length", () => {
    let pennated = 0;
    for (const m of model.muscles) {
      const p = muscleParams(m, 'opensim');
      expect(p.pennationAngleAtOptimal).toBe(m.pennationAngleAtOptimal);
      expect(p.maxContractionVelocity).toBe(m.maxContractionVelocity);
      expect(p.kShapeActive).toBe(m.kShapeActive);
      expect(p.kShapePassive).toBe(m.kShapePassive);
      expect(p.flen).toBe(m.flen);
      expect(p.af).toBe(m.af);
      expect(p.fmaxTendonStrain).toBe(m.fmaxTendonStrain);
      expect(p.fvLinearExtrapThreshold).toBe(m.fvLinearExtrapThreshold);
      expect(p.minimumActivation).toBe(m.minimumActivation);
      expect(p.maximumPennationAngle).toBe(m.maximumPennationAngle);
      const h = m.optimalFiberLength * Math.sin(m.pennationAngleAtOptimal);
      expect(p.parallelogramHeight).toBeCloseTo(h, 15);
      expect(p.minimumFiberLength).toBeCloseTo(h / Math.sin(m.maximumPennationAngle), 15);
      if (m.pennationAngleAtOptimal > 0) pennated++;
    }
    // gait2392 (measured with OpenSim 4.6): v_max 10, gamma 0.5, Flen 1.8, eps0 0.033, the OpenSim defaults.
    const sar = muscleParams(model.muscles.find((m) => m.name === 'sar_r')!, 'opensim');
    expect([sar.maxContractionVelocity, sar.kShapeActive, sar.flen, sar.fmaxTendonStrain]).toEqual([
      10, 0.5, 1.8, 0.033,
    ]);
    expect(sar.fvLinearExtrapThreshold).toBe(OPENSIM_DEFAULTS.fvLinearExtrapThreshold);
    expect(pennated).toBeGreaterThan(40);
  });

  it('rejects values OpenSim rejects', () => {
    const m = model.muscles[0]!;
    const bad = (patch: Partial<Muscle>) => () => muscleParams({ ...m, ...patch }, 'opensim');
    expect(bad({ flen: 1 })).toThrow(/Flen/);
    expect(bad({ fvLinearExtrapThreshold: 0.5 })).toThrow(/extrap/);
    expect(bad({ pennationAngleAtOptimal: Math.PI / 2 })).toThrow(/pennation/);
    expect(bad({ minimumActivation: 1 })).toThrow(/activation/);
  });
});
