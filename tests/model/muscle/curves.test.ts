// The length curves: the seed report's checks (eqs. 2, 3, 5 with Table 1), OpenSim's exact tendon constants,
// slopes against finite differences, and the hot path's inlined copies against curves.ts.
import { describe, expect, it } from 'vitest';
import {
  activeForceLength,
  activeForceLengthSlope,
  muscleParams,
  OPENSIM_RULES,
  openSimLinearStiffness,
  openSimToeStrain,
  passiveForceLength,
  passiveForceLengthSlope,
  tendonForceLength,
  tendonForceLengthSlope,
} from '../../../src/model/muscle/index.ts';
import { evaluateFiber, FiberEval } from '../../../src/model/muscle/thelen.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const sar = model.muscles.find((m) => m.name === 'sar_r')!;
const seed = muscleParams(sar, 'seed');
const osim = muscleParams(sar, 'opensim');

function slopeCheck(f: (x: number) => number, df: (x: number) => number, xs: number[]): number {
  let worst = 0;
  for (const x of xs) {
    const d = 1e-6;
    const fd = (f(x + d) - f(x - d)) / (2 * d);
    worst = Math.max(worst, Math.abs(fd - df(x)) / Math.max(1, Math.abs(df(x))));
  }
  return worst;
}

describe('seed preset curves (Table 1)', () => {
  it('f_L(1) = 1 and f_L at 0.5 and 1.5 L_opt is exp(-0.25 / 0.45) (eq. 5)', () => {
    expect(activeForceLength(seed, 1)).toBe(1);
    const expected = Math.exp(-0.25 / 0.45);
    expect(activeForceLength(seed, 0.5)).toBeCloseTo(expected, 14);
    expect(activeForceLength(seed, 1.5)).toBeCloseTo(expected, 14);
    expect(expected).toBeCloseTo(0.5738, 4);
  });

  it('tendon force is 0.33 F_max at eps_toe = 0.609 eps_ref, 0 while slack (eq. 3)', () => {
    const eToe = 0.609 * 0.04;
    expect(seed.eToe).toBe(eToe);
    expect(tendonForceLength(seed, 1 + eToe)).toBeCloseTo(0.33, 14);
    expect(tendonForceLength(seed, 1)).toBe(0);
    expect(tendonForceLength(seed, 0.9)).toBe(0);
    // Linear above the toe with k_lin = 1.712 / eps_ref.
    expect(seed.kLin).toBeCloseTo(1.712 / 0.04, 12);
    expect(tendonForceLength(seed, 1 + eToe + 0.01)).toBeCloseTo(0.33 + 0.01 * (1.712 / 0.04), 12);
    // Continuous at the toe's end (the rounded 0.609 and 1.712 leave a 0.07% kink in slope, not in value).
    expect(tendonForceLength(seed, 1 + eToe - 1e-12)).toBeCloseTo(0.33, 9);
  });

  it('passive force is 0 up to L_opt and F_max at a strain of eps_0 = 0.6 (eq. 2)', () => {
    expect(passiveForceLength(seed, 1)).toBe(0);
    expect(passiveForceLength(seed, 0.7)).toBe(0);
    expect(passiveForceLength(seed, 1.6)).toBeCloseTo(1, 14);
  });
});

describe('opensim preset tendon', () => {
  it('uses OpenSim 4.6 exact toe strain and stiffness, which round to 0.609 and 1.712', () => {
    const e0 = sar.fmaxTendonStrain;
    expect(osim.eToe).toBe(openSimToeStrain(e0));
    expect(osim.kLin).toBe(openSimLinearStiffness(e0));
    expect(osim.eToe / e0).toBeCloseTo(0.609, 3);
    expect(osim.kLin * e0).toBeCloseTo(1.712, 3);
    // C1 at the toe's end with the exact constants.
    expect(tendonForceLength(osim, 1 + osim.eToe)).toBeCloseTo(0.33, 14);
    const toeSlopeAtEnd = tendonForceLengthSlope(osim, 1 + osim.eToe);
    expect(Math.abs(toeSlopeAtEnd - osim.kLin) / osim.kLin).toBeLessThan(1e-12);
    // F_max at the strain eps0 (Thelen 2003's definition of FmaxTendonStrain).
    expect(tendonForceLength(osim, 1 + e0)).toBeCloseTo(1, 12);
  });
});

describe('slopes', () => {
  const xs = [0.3, 0.5, 0.8, 0.99, 1.01, 1.2, 1.5, 1.9];
  for (const [name, p] of [
    ['seed', seed],
    ['opensim', osim],
  ] as const) {
    it(`${name}: slopes match finite differences`, () => {
      expect(
        slopeCheck(
          (x) => activeForceLength(p, x),
          (x) => activeForceLengthSlope(p, x),
          xs,
        ),
      ).toBeLessThan(1e-7);
      expect(
        slopeCheck(
          (x) => passiveForceLength(p, x),
          (x) => passiveForceLengthSlope(p, x),
          xs,
        ),
      ).toBeLessThan(1e-7);
      const ts = [1.001, 1.01, 1 + p.eToe / 2, 1 + p.eToe * 1.5, 1.05];
      expect(
        slopeCheck(
          (x) => tendonForceLength(p, x),
          (x) => tendonForceLengthSlope(p, x),
          ts,
        ),
      ).toBeLessThan(1e-6);
    });
  }
});

describe('the fiber evaluation uses the same curves', () => {
  it('f_SE, f_L, f_PE inside evaluateFiber equal curves.ts for every muscle', () => {
    const e = new FiberEval();
    let worst = 0;
    for (const m of model.muscles) {
      for (const preset of ['seed', 'opensim'] as const) {
        const p = muscleParams(m, preset);
        for (const lceN of [0.55, 0.9, 1, 1.1, 1.4, 1.7]) {
          for (const strain of [-0.01, 0.001, 0.02, 0.05]) {
            const l = lceN * p.optimalFiberLength;
            const mtu =
              (1 + strain) * p.tendonSlackLength + l * Math.cos(Math.asin(p.parallelogramHeight / l));
            evaluateFiber(p, 0.5, l, mtu, OPENSIM_RULES, true, e);
            const tlN = e.tendonLength / p.tendonSlackLength;
            worst = Math.max(
              worst,
              Math.abs(e.fse - tendonForceLength(p, tlN)),
              Math.abs(e.dfse - tendonForceLengthSlope(p, tlN)),
              Math.abs(e.fal - activeForceLength(p, lceN)),
              Math.abs(e.fpe - passiveForceLength(p, lceN)),
            );
          }
        }
      }
    }
    expect(worst).toBeLessThan(1e-12);
  });
});
