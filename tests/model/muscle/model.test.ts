// The common muscle interface: each class behind it, the Thelen adapter equal to the existing Thelen functions.
import { describe, expect, it } from 'vitest';
import { replaceMusclesWithDeGroote } from '../../../src/model/muscle/degroote/convert.ts';
import {
  computeMuscleState,
  createMuscleOutput,
  muscleParams,
  OPENSIM_RULES,
} from '../../../src/model/muscle/index.ts';
import { createMuscleModel, createMuscleModelOutput } from '../../../src/model/muscle/model.ts';
import { loadRepoModel } from '../../helpers/model.ts';
import { millardMuscleOf } from '../../opensim/millardFixture.ts';

const thelen = loadRepoModel();

describe('createMuscleModel', () => {
  it('builds each class behind one interface', () => {
    expect(createMuscleModel(thelen.muscles[0]!).muscleClass).toBe('Thelen2003Muscle');
    expect(createMuscleModel(millardMuscleOf('sar_r')).muscleClass).toBe('Millard2012EquilibriumMuscle');
    const dg = createMuscleModel(replaceMusclesWithDeGroote(thelen).muscles[0]!);
    expect([dg.muscleClass, dg.fiberState]).toEqual(['DeGrooteFregly2016Muscle', 'normalizedTendonForce']);
  });

  it('the Thelen adapter reports computeMuscleState with plain OpenSim rules, field for field', () => {
    const m = thelen.muscles.find((x) => x.name === 'vas_int_r')!;
    const model = createMuscleModel(m);
    const out = createMuscleModelOutput();
    const ref = createMuscleOutput();
    const p = muscleParams(m, 'opensim');
    for (const lf of [0.6, 1, 1.3]) {
      const l = lf * p.optimalFiberLength;
      model.evaluate(0.4, l, p.restMtuLength, 0, out);
      computeMuscleState(p, 0.4, l, p.restMtuLength, ref, OPENSIM_RULES);
      expect([
        out.fiberVelocity,
        out.tendonForce,
        out.activeFiberForce,
        out.passiveFiberForce,
        out.pennationAngle,
      ]).toEqual([
        ref.fiberVelocity,
        ref.tendonForce,
        ref.activeFiberForce,
        ref.passiveFiberForce,
        ref.pennationAngle,
      ]);
    }
  });

  it('every class holds a muscle at static equilibrium still: the step from equilibrium does not move it', () => {
    const out = createMuscleModelOutput();
    const muscles = [
      thelen.muscles[3]!,
      millardMuscleOf(thelen.muscles[3]!.name),
      replaceMusclesWithDeGroote(thelen).muscles[3]!,
    ];
    for (const m of muscles) {
      const model = createMuscleModel(m);
      const mtu = m.optimalFiberLength + m.tendonSlackLength * 1.02;
      const state = model.createState(0.3, mtu);
      const start = state.fiber;
      model.step(state, 0.3, mtu, 0.008, out);
      expect(Math.abs(state.fiber - start) / Math.max(1, start), model.muscleClass).toBeLessThan(1e-8);
      expect(Math.abs(out.fiberStateDerivative), model.muscleClass).toBeLessThan(1e-5);
    }
  });
});

describe('the tendon with the fiber held, and the fiber state of a length', () => {
  const classes = [
    thelen.muscles.find((m) => m.name === 'vas_int_r')!,
    millardMuscleOf('vas_int_r'),
    replaceMusclesWithDeGroote(thelen).muscles.find((m) => m.name === 'vas_int_r')!,
  ];
  for (const spec of classes) {
    const model = createMuscleModel(spec);
    it(`${model.muscleClass}: heldTendonForce at the state's own fiber is its tendon force`, () => {
      const out = createMuscleModelOutput();
      const rest = spec.optimalFiberLength + spec.tendonSlackLength;
      for (const [a, stretch] of [
        [0.05, 1],
        [0.5, 1.05],
        [1, 1.1],
      ] as const) {
        const mtu = rest * stretch;
        const s = model.createState(a, mtu);
        model.evaluate(s.activation, s.fiber, mtu, 0, out);
        const along = mtu - out.tendonLength;
        expect(model.heldTendonForce(mtu, along)).toBeCloseTo(out.tendonForce, 6);
        // The MTU lengthened by 1 mm with the fiber held: the tendon takes it all, its force grows.
        expect(model.heldTendonForce(mtu + 1e-3, along)).toBeGreaterThan(out.tendonForce);
        // fiberStateOf inverts the state's fiber length.
        expect(model.fiberStateOf(out.fiberLength, mtu)).toBeCloseTo(s.fiber, 9);
      }
      expect(model.rigidTendon).toBe(false);
      expect(model.maxControl).toBe(1);
      // The optimiser's floor: Thelen's and Millard's minimum activation, De Groote's min_control.
      expect(Math.max(model.minControl, model.minimumActivation)).toBe(0.01);
    });
  }
  it('De Groote: no pennated fiber narrower than its width; control bounds from the conversion', () => {
    const spec = replaceMusclesWithDeGroote(thelen).muscles.find((m) => m.name === 'soleus_r')!;
    const model = createMuscleModel(spec);
    const width = spec.optimalFiberLength * Math.sin(spec.pennationAngleAtOptimal);
    expect(model.fiberStateOf(0.5 * width, 0.3)).toBeNaN();
    expect(model.minControl).toBe(0.01);
  });
});
