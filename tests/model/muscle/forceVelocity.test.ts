// The force-velocity relation both ways, in both presets: eqs. 7-8, OpenSim's linear extrapolation beyond
// F <= 0 and F >= thr F_len a f_L, continuity, monotonicity, partial derivatives and the exact inverse.
import { describe, expect, it } from 'vitest';
import {
  type ForceVelocityPartials,
  forceVelocityMultiplier,
  muscleParams,
  normFiberVelocity,
  normFiberVelocityPartials,
} from '../../../src/model/muscle/index.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const sar = model.muscles.find((m) => m.name === 'sar_r')!;
const presets = [muscleParams(sar, 'seed'), muscleParams(sar, 'opensim')];
const activations = [0.01, 0.1, 0.5, 1];
const limits = [0.01, 0.3, 1];

describe('normFiberVelocity (eqs. 7-8 with extrapolation)', () => {
  it('isometric at F = a f_L, -(0.25 + 0.75 a) at F = 0, and Thelen eq. 7 in between', () => {
    for (const p of presets) {
      for (const a of activations) {
        for (const afl of limits) {
          expect(normFiberVelocity(p, a, afl, afl)).toBe(0);
          expect(normFiberVelocity(p, a, afl, 0)).toBeCloseTo(-(0.25 + 0.75 * a), 14);
          const f = 0.5 * afl;
          const b = afl + f / p.af;
          expect(normFiberVelocity(p, a, afl, f)).toBeCloseTo(((0.25 + 0.75 * a) * (f - afl)) / b, 14);
          const fe = 1.2 * afl;
          const be = ((2 + 2 / p.af) * (afl * p.flen - fe)) / (p.flen - 1);
          expect(normFiberVelocity(p, a, afl, fe)).toBeCloseTo(((0.25 + 0.75 * a) * (fe - afl)) / be, 12);
        }
      }
    }
  });

  it('continuous across every region boundary and strictly increasing in force', () => {
    for (const p of presets) {
      for (const a of activations) {
        for (const afl of limits) {
          const edges = [0, afl, p.fvLinearExtrapThreshold * p.flen * afl];
          for (const x of edges) {
            const d = 1e-9 * afl;
            const jump = Math.abs(normFiberVelocity(p, a, afl, x + d) - normFiberVelocity(p, a, afl, x - d));
            expect(jump).toBeLessThan(1e-6);
          }
          let prev = -Infinity;
          for (let i = 0; i <= 400; i++) {
            const f = afl * (-2 + (5 * i) / 400);
            const v = normFiberVelocity(p, a, afl, f);
            expect(v).toBeGreaterThan(prev);
            prev = v;
          }
        }
      }
    }
  });

  it('partial derivatives match finite differences in all four regions', () => {
    const out: ForceVelocityPartials = { dForce: 0, dActiveLimit: 0 };
    let worst = 0;
    for (const p of presets) {
      for (const a of activations) {
        for (const afl of limits) {
          for (const r of [-1.5, -0.2, 0.3, 0.9, 1.1, 1.5, 2.5]) {
            const f = r * afl;
            const v = normFiberVelocityPartials(p, a, afl, f, out);
            const v0 = normFiberVelocity(p, a, afl, f);
            expect(Math.abs(v - v0)).toBeLessThan(1e-13 * Math.max(1, Math.abs(v0)));
            const d = 1e-7 * afl;
            const dF = (normFiberVelocity(p, a, afl, f + d) - normFiberVelocity(p, a, afl, f - d)) / (2 * d);
            const dA = (normFiberVelocity(p, a, afl + d, f) - normFiberVelocity(p, a, afl - d, f)) / (2 * d);
            worst = Math.max(
              worst,
              Math.abs(dF - out.dForce) / Math.max(1, Math.abs(dF)),
              Math.abs(dA - out.dActiveLimit) / Math.max(1, Math.abs(dA)),
            );
          }
        }
      }
    }
    expect(worst).toBeLessThan(1e-5);
  });
});

describe('forceVelocityMultiplier (the inverse, as OpenSim calcfvInv)', () => {
  it('f_V(0) = 1 and it inverts normFiberVelocity on all four regions; never negative', () => {
    let worst = 0;
    for (const p of presets) {
      for (const a of activations) {
        for (const fal of [0.05, 0.6, 1]) {
          expect(forceVelocityMultiplier(p, a, fal, 0)).toBeCloseTo(1, 14);
          for (const fv of [0, 0.01, 0.3, 0.9, 1, 1.2, 1.6, 1.75, 3, 10]) {
            const v = normFiberVelocity(p, a, a * fal, a * fal * fv);
            worst = Math.max(worst, Math.abs(forceVelocityMultiplier(p, a, fal, v) - fv) / Math.max(1, fv));
          }
          // Faster shortening than F = 0 allows: OpenSim clamps f_V at 0.
          expect(forceVelocityMultiplier(p, a, fal, -(0.25 + 0.75 * a) - 0.5)).toBe(0);
        }
      }
    }
    expect(worst).toBeLessThan(1e-12);
  });
});
