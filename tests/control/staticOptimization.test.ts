// Static optimisation on problems with a known answer.
import { describe, expect, it } from 'vitest';
import { createLinearForces } from '../../src/control/muscleForce.ts';
import { StaticOptimizer } from '../../src/control/staticOptimization.ts';

describe('StaticOptimizer', () => {
  it('shares a torque between two muscles as the closed-form minimum of a1^2 + a2^2', () => {
    // Moment arms r1, r2, gains g1, g2: a_i = c_i tau / (c1^2 + c2^2) with c_i = r_i g_i.
    const so = new StaticOptimizer(2, 1);
    const f = createLinearForces(2);
    so.momentArms.set([0.05, 0.03]);
    f.gain.set([1000, 2000]);
    so.torques[0] = 20;
    const a = new Float64Array(2);
    const r = so.solve(f, a);
    const c = [50, 60];
    const s = c[0]! ** 2 + c[1]! ** 2;
    expect(a[0]).toBeCloseTo((c[0]! * 20) / s, 8);
    expect(a[1]).toBeCloseTo((c[1]! * 20) / s, 8);
    expect(r.maxResidual).toBeLessThan(1e-6);
    expect(r.sumSquares).toBeCloseTo(a[0]! ** 2 + a[1]! ** 2, 12);
  });

  it('takes passive force off the torque the activations must give', () => {
    const so = new StaticOptimizer(1, 1);
    const f = createLinearForces(1);
    so.momentArms[0] = 0.04;
    f.gain[0] = 1000;
    f.passive[0] = 100; // 4 N m for free
    so.torques[0] = 10;
    const a = new Float64Array(1);
    so.solve(f, a);
    expect(a[0]).toBeCloseTo(6 / 40, 8);
  });

  it('keeps antagonists at their lower bound when one muscle suffices', () => {
    const so = new StaticOptimizer(2, 1);
    const f = createLinearForces(2);
    so.momentArms.set([0.05, -0.05]);
    f.gain.set([1000, 1000]);
    so.lower.fill(0.01);
    so.torques[0] = 10;
    const a = new Float64Array(2);
    const r = so.solve(f, a);
    expect(a[1]).toBe(0.01);
    // The flexor also balances the antagonist's minimum: (10 + 0.5) / 50.
    expect(a[0]).toBeCloseTo(10.5 / 50, 8);
    expect(r.maxResidual).toBeLessThan(1e-6);
  });

  it('saturates at the upper bound and reports the torque it cannot reach', () => {
    const so = new StaticOptimizer(1, 1);
    const f = createLinearForces(1);
    so.momentArms[0] = 0.05;
    f.gain[0] = 1000;
    so.torques[0] = 100;
    const a = new Float64Array(1);
    const r = so.solve(f, a);
    expect(a[0]).toBe(1);
    expect(so.achieved[0]).toBeCloseTo(50, 9);
    expect(r.maxResidual).toBeCloseTo(50, 9);
  });

  it('fits unreachable torques in the least-squares sense, weighted by rho', () => {
    // One muscle on two coordinates asking for a = 0.2 and a = 5: min (50 a - 10)^2 + (20 a - 100)^2 (the
    // a^2 cost is negligible next to rho) gives a = 2500 / 2900; weighting the second row 4x moves it to 1.
    const so = new StaticOptimizer(1, 2);
    const f = createLinearForces(1);
    so.momentArms.set([0.05, 0.02]);
    f.gain[0] = 1000;
    so.torques.set([10, 100]);
    const a = new Float64Array(1);
    so.solve(f, a);
    expect(a[0]).toBeCloseTo(2500 / 2900, 5);
    so.rho[1] = 4 * so.rho[0]!;
    so.solve(f, a);
    // 50 (50 a - 10) + 4 * 20 (20 a - 100) = 0: a = 8500 / 4100 > 1, so the bound.
    expect(a[0]).toBe(1);
  });
});
