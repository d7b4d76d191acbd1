// The De Groote model's curves, partial derivatives and implicit step.
import { describe, expect, it } from 'vitest';
import {
  activeForceLength,
  forceVelocity,
  forceVelocityInverse,
  tendonForce,
  tendonLengthOfForce,
  tendonStiffnessParameter,
} from '../../../../src/model/muscle/degroote/curves.ts';
import { DeGrooteEval, evaluateDeGroote } from '../../../../src/model/muscle/degroote/degroote.ts';
import { DeGrooteModel } from '../../../../src/model/muscle/degroote/model.ts';
import { createMuscleModelOutput } from '../../../../src/model/muscle/model.ts';
import { deGrooteFixture, deGrooteMuscleOf } from '../../../opensim/degrooteFixture.ts';

const names = Object.keys(deGrooteFixture.converted);

describe('De Groote curves', () => {
  it('pass through (1, 1) (active), (-1, 0) and (0, 1) (force-velocity), (1, 0) and (1 + e_T, 1) (tendon)', () => {
    expect(activeForceLength(1, 1)).toBeCloseTo(1, 12);
    expect(forceVelocity(-1)).toBeCloseTo(0, 12);
    expect(forceVelocity(0)).toBeCloseTo(1, 12);
    const kT = tendonStiffnessParameter(0.033);
    expect(tendonForce(1, kT)).toBeCloseTo(0, 15);
    expect(tendonForce(1.033, kT)).toBeCloseTo(1, 14);
  });

  it('the inverse curves invert the forward ones', () => {
    const kT = tendonStiffnessParameter(0.049);
    for (let v = -1; v <= 1; v += 0.05) expect(forceVelocityInverse(forceVelocity(v))).toBeCloseTo(v, 12);
    for (let f = 0; f <= 5; f += 0.25) expect(tendonForce(tendonLengthOfForce(f, kT), kT)).toBeCloseTo(f, 13);
  });
});

describe('evaluateDeGroote partials', () => {
  it('d(d f_T/dt)/d f_T and d(d f_T/dt)/d MTU equal central differences at the explicit fixture states', () => {
    const e = new DeGrooteEval();
    let checked = 0;
    deGrooteFixture.states.forEach((s, i) => {
      if (
        deGrooteFixture.groups[i] === 'implicit' ||
        Math.abs(deGrooteFixture.results[i]!.normalized_fiber_velocity!) > 5
      )
        return;
      const p = new DeGrooteModel(deGrooteMuscleOf(s.muscle)).params;
      evaluateDeGroote(p, s.activation, s.normalized_tendon_force, s.mtu_length, 0, 0, true, e);
      const { dFdfT, dFdM } = e;
      const F = (f: number, m: number) => evaluateDeGroote(p, s.activation, f, m, 0, 0, false, e).dfT;
      const hf = 1e-7;
      const hm = 1e-8;
      const f0 = s.normalized_tendon_force;
      const fdF = (F(f0 + hf, s.mtu_length) - F(f0 - hf, s.mtu_length)) / (2 * hf);
      const fdM = (F(f0, s.mtu_length + hm) - F(f0, s.mtu_length - hm)) / (2 * hm);
      expect(Math.abs(dFdfT - fdF), s.muscle).toBeLessThan(1e-4 * Math.max(1, Math.abs(fdF)));
      expect(Math.abs(dFdM - fdM), s.muscle).toBeLessThan(1e-4 * Math.max(1, Math.abs(fdM)));
      checked++;
    });
    expect(checked).toBeGreaterThan(100);
  });
});

describe('DeGrooteModel.step', () => {
  it('settles every muscle at its static equilibrium at 8 ms steps, from any tendon force, without NaN', () => {
    const out = createMuscleModelOutput();
    for (const [i, name] of names.entries()) {
      const m = new DeGrooteModel(deGrooteMuscleOf(name));
      const p = m.params;
      const mtu = p.tendonSlackLength * 1.01 + p.optimalFiberLength * (0.8 + (0.4 * ((i * 7) % 10)) / 10);
      const a = [0.01, 0.3, 1][i % 3]!;
      const state = { activation: a, fiber: [0, 0.5, 2][i % 3]!, mtuLength: mtu };
      for (let k = 0; k < 250; k++) m.step(state, a, mtu, 0.008, out);
      expect(Number.isFinite(out.tendonForce), name).toBe(true);
      expect(Math.abs(state.fiber - m.equilibrium(a, mtu)), name).toBeLessThan(1e-6);
    }
  });

  it('activation follows the tanh-smoothed law: the RK4 step agrees with a fine integration', () => {
    const m = new DeGrooteModel(deGrooteMuscleOf(names[0]!));
    const out = createMuscleModelOutput();
    const p = m.params;
    const mtu = p.tendonSlackLength + p.optimalFiberLength;
    const coarse = { activation: 0.05, fiber: 0.1, mtuLength: mtu };
    for (let k = 0; k < 10; k++) m.step(coarse, 1, mtu, 0.008, out);
    let a = 0.05;
    for (let k = 0; k < 80000; k++) a += 1e-6 * m.activationDerivative(a, 1);
    expect(Math.abs(coarse.activation - a)).toBeLessThan(1e-4);
  });
});
