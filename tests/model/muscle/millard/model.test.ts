// The Millard model's partial derivatives and its implicit step (at the simulation's 8 ms fiber step).
import { describe, expect, it } from 'vitest';
import { evaluateMillard, MillardEval } from '../../../../src/model/muscle/millard/millard.ts';
import { MillardModel } from '../../../../src/model/muscle/millard/model.ts';
import { createMuscleModelOutput } from '../../../../src/model/muscle/model.ts';
import { millardFixture, millardMuscleOf } from '../../../opensim/millardFixture.ts';

const names = Object.keys(millardFixture.muscle_parameters);
const model = (name: string) => new MillardModel(millardMuscleOf(name));

describe('evaluateMillard partials', () => {
  it('d v / d lce and d v / d MTU equal central differences (damped model, every fixture state not clamped)', () => {
    const e = new MillardEval();
    let checked = 0;
    for (const s of millardFixture.states) {
      const p = model(s.muscle).params;
      evaluateMillard(p, s.activation, s.fiber_length, s.mtu_length, 0, true, e);
      if (e.clamped) continue;
      const { dvdL, dvdM } = e;
      const h = 1e-7 * p.optimalFiberLength;
      const v = (l: number, m: number) => evaluateMillard(p, s.activation, l, m, 0, false, e).velocity;
      const fdL = (v(s.fiber_length + h, s.mtu_length) - v(s.fiber_length - h, s.mtu_length)) / (2 * h);
      const fdM = (v(s.fiber_length, s.mtu_length + h) - v(s.fiber_length, s.mtu_length - h)) / (2 * h);
      expect(Math.abs(dvdL - fdL), `${s.muscle}`).toBeLessThan(1e-4 * Math.max(1, Math.abs(fdL)));
      expect(Math.abs(dvdM - fdM), `${s.muscle}`).toBeLessThan(1e-4 * Math.max(1, Math.abs(fdM)));
      checked++;
    }
    expect(checked).toBeGreaterThan(250);
  });
});

describe('MillardModel.step', () => {
  it('settles every muscle at its static equilibrium at 8 ms steps, from any fiber length, without NaN', () => {
    const out = createMuscleModelOutput();
    for (const [i, name] of names.entries()) {
      const m = model(name);
      const p = m.params;
      const mtu = p.tendonSlackLength * 1.02 + p.optimalFiberLength * (0.8 + (0.4 * ((i * 7) % 10)) / 10);
      const a = [0.01, 0.3, 1][i % 3]!;
      const state = { activation: a, fiber: p.optimalFiberLength * (0.5 + (i % 5) * 0.25), mtuLength: mtu };
      for (let k = 0; k < 250; k++) m.step(state, a, mtu, 0.008, out);
      expect(Number.isFinite(out.tendonForce), name).toBe(true);
      const eq = m.equilibrium(a, mtu);
      expect(Math.abs(state.fiber - eq) / p.optimalFiberLength, name).toBeLessThan(1e-6);
    }
  });

  it("stepStiffness is the step's own d(tendon force)/d(MTU length)", () => {
    const m = model('vas_int_r');
    const p = m.params;
    const mtu = p.tendonSlackLength + p.optimalFiberLength;
    const out = createMuscleModelOutput();
    const start = () => ({ activation: 0.5, fiber: p.optimalFiberLength, mtuLength: mtu });
    m.step(start(), 0.5, mtu, 0.008, out);
    const k = out.stepStiffness;
    const h = 1e-7;
    m.step(start(), 0.5, mtu + h, 0.008, out);
    const fp = out.tendonForce;
    m.step(start(), 0.5, mtu - h, 0.008, out);
    const fm = out.tendonForce;
    expect(Math.abs(k - (fp - fm) / (2 * h)) / Math.abs(k)).toBeLessThan(1e-4);
    expect(k).toBeLessThan(out.tendonStiffness);
  });
});

describe('a rigid Millard tendon of slack length 0', () => {
  it("runs as OpenSim 4.6 runs the thoracoscapular shoulder's SerratusAnterior_I; a compliant one is refused", () => {
    const base = millardMuscleOf(names[0]!);
    const rigid = new MillardModel({ ...base, tendonSlackLength: 0, ignoreTendonCompliance: true });
    const out = createMuscleModelOutput();
    const mtu = rigid.params.optimalFiberLength * 1.1;
    const state = rigid.createState(0.3, mtu);
    rigid.step(state, 0.3, mtu, 0.002, out);
    // The fiber is the path (its pennation aside), and its force is finite: the tendon's stiffness reads 0.
    expect(out.tendonForce).toBeGreaterThan(0);
    expect(Number.isFinite(out.tendonForce)).toBe(true);
    expect(out.tendonStiffness).toBe(0);
    expect(() => new MillardModel({ ...base, tendonSlackLength: 0, ignoreTendonCompliance: false })).toThrow(
      /tendon_slack_length 0 with a compliant tendon/,
    );
  });
});
