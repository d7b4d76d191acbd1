// The linear muscle-force models of static optimisation against the muscle core they summarise.

import { describe, expect, it } from 'vitest';
import {
  createLinearForces,
  heldFiberForce,
  modelForceAt,
  rigidTendonForce,
} from '../../src/control/muscleForce.ts';
import { musclesFor } from '../../src/model/muscle/choice.ts';
import { staticEquilibriumFiberLength } from '../../src/model/muscle/equilibrium.ts';
import { createMuscleModel, createMuscleModelOutput } from '../../src/model/muscle/model.ts';
import { muscleParams } from '../../src/model/muscle/params.ts';
import { MTU_MAX_RATIO, OPENSIM_RULES, SIMULATION_RULES } from '../../src/model/muscle/rules.ts';
import { computeMuscleState, createMuscleOutput } from '../../src/model/muscle/thelen.ts';
import { loadRepoMillardModel, loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const f = createLinearForces(1);

describe('heldFiberForce', () => {
  it('equals the tendon force of the muscle core at the static equilibrium of that activation', () => {
    const out = createMuscleOutput();
    for (const preset of ['seed', 'opensim'] as const) {
      for (const muscle of model.muscles) {
        const p = muscleParams(muscle, preset);
        for (const [a, stretch] of [
          [0.05, 1.0],
          [0.3, 1.05],
          [0.9, 0.97],
        ] as const) {
          const mtu = p.restMtuLength * stretch;
          const fiber = staticEquilibriumFiberLength(p, a, mtu, SIMULATION_RULES);
          heldFiberForce(p, fiber, mtu, 0, a, SIMULATION_RULES, f, 0);
          computeMuscleState(p, a, fiber, mtu, out, SIMULATION_RULES);
          const predicted = Math.min(
            f.passive[0]! + a * f.gain[0]!,
            f.passive[0]! + f.maxActivation[0]! * f.gain[0]!,
          );
          expect(Math.abs(predicted - out.tendonForce)).toBeLessThan(1e-6 * p.maxIsometricForce + 1e-9);
        }
      }
    }
  });

  it('adds force when the MTU lengthens and loses it when it shortens (force-velocity)', () => {
    const p = muscleParams(model.muscles.find((m) => m.name === 'vas_int_r')!, 'seed');
    const mtu = p.restMtuLength;
    const fiber = staticEquilibriumFiberLength(p, 0.2, mtu, SIMULATION_RULES);
    const gain = (speed: number) => {
      heldFiberForce(p, fiber, mtu, speed, 0.2, SIMULATION_RULES, f, 0);
      return f.gain[0]!;
    };
    expect(gain(0.05)).toBeGreaterThan(gain(0));
    expect(gain(-0.05)).toBeLessThan(gain(0));
  });

  it('caps the force at what the tendon carries with the fiber at its minimum length', () => {
    const p = muscleParams(model.muscles.find((m) => m.name === 'semimem_r')!, 'seed');
    // The MTU so short that even a fiber at 0.5 L_opt (section 4.1) leaves the tendon slack: no force at all.
    const slack = p.tendonSlackLength + 0.45 * p.optimalFiberLength;
    heldFiberForce(p, 0.5 * p.optimalFiberLength, slack, 0, 0.5, SIMULATION_RULES, f, 0);
    expect(f.gain[0]).toBe(0);
    expect(f.passive[0]).toBe(0);
    // A little longer: some force, but activation beyond the cap adds none.
    const mtu = p.tendonSlackLength * 1.01 + 0.5 * p.optimalFiberLength;
    heldFiberForce(p, 0.55 * p.optimalFiberLength, mtu, 0, 0.5, SIMULATION_RULES, f, 0);
    expect(f.maxActivation[0]).toBeGreaterThan(p.minimumActivation);
    expect(f.maxActivation[0]).toBeLessThan(1);
  });

  it('gives no force outside the section 4.1 MTU range, and some there without the rule', () => {
    const p = muscleParams(model.muscles[0]!, 'seed');
    const mtu = p.restMtuLength * (MTU_MAX_RATIO + 0.01);
    heldFiberForce(p, p.optimalFiberLength, mtu, 0, 0.5, SIMULATION_RULES, f, 0);
    expect([f.passive[0], f.gain[0]]).toEqual([0, 0]);
    heldFiberForce(p, p.optimalFiberLength, mtu, 0, 0.5, OPENSIM_RULES, f, 0);
    expect(f.gain[0]).toBeGreaterThan(0);
  });
});

describe('rigidTendonForce (OpenSim StaticOptimization)', () => {
  it('is F_max f_L cos(phi) at the fiber a slack tendon leaves, with no passive part', () => {
    const p = muscleParams(model.muscles.find((m) => m.name === 'soleus_r')!, 'opensim');
    const mtu = p.tendonSlackLength + 1.1 * p.optimalFiberLength;
    rigidTendonForce(p, mtu, f, 0);
    const along = 1.1 * p.optimalFiberLength;
    const h = p.optimalFiberLength * Math.sin(p.pennationAngleAtOptimal);
    const fiber = Math.hypot(along, h);
    const fl = Math.exp(-((fiber / p.optimalFiberLength - 1) ** 2) / p.kShapeActive);
    expect(f.passive[0]).toBe(0);
    expect(f.gain[0]).toBeCloseTo(p.maxIsometricForce * fl * (along / fiber), 9);
  });
});

describe('modelForceAt (Millard and De Groote muscles)', () => {
  const model = loadRepoModel();
  const millard = loadRepoMillardModel();
  for (const name of ['millard', 'degroote'] as const) {
    it(`${name}: at the static equilibrium of every muscle, passive + a gain is the tendon force`, () => {
      const muscles = musclesFor(name, model, millard);
      const out = createLinearForces(1);
      const scratch = createMuscleModelOutput();
      let worst = 0;
      let loaded = 0;
      muscles.forEach((m, i) => {
        const mm = createMuscleModel(m);
        const base = model.muscles[i]!;
        const mtu = base.optimalFiberLength + base.tendonSlackLength * 1.02;
        const a = 0.5;
        const state = mm.createState(a, mtu);
        const e = mm.evaluate(a, state.fiber, mtu, 0, scratch);
        const fiberLengths = Float64Array.of(e.fiberLength);
        const tendon = e.tendonForce;
        modelForceAt(
          mm,
          {
            fiberLengths,
            mtuLengths: Float64Array.of(mtu),
            mtuSpeeds: null,
            activations: Float64Array.of(a),
          },
          0,
          out,
          0,
          scratch,
        );
        if (tendon > 0.05 * mm.maxIsometricForce) loaded++;
        worst = Math.max(worst, Math.abs(out.passive[0]! + a * out.gain[0]! - tendon) / mm.maxIsometricForce);
      });
      expect(loaded).toBeGreaterThan(50);
      // Measured: the equilibrium's own tolerance.
      expect(worst).toBeLessThan(1e-6);
    });
  }
});
