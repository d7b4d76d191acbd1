// MuscleSet with each muscle model: the Thelen path unchanged (bit for bit) when its muscles are given, Millard and
// De Groote muscles stepping by their own models in the same turns, the tendons of the others following the MTU.
import { describe, expect, it } from 'vitest';
import { musclesFor } from '../../../src/model/muscle/choice.ts';
import { MuscleSet, type MuscleSetOptions } from '../../../src/model/muscle/muscleSet.ts';
import { OPENSIM_RULES, SIMULATION_RULES } from '../../../src/model/muscle/rules.ts';
import { loadRepoMillardModel, loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const millard = loadRepoMillardModel();
const n = model.muscles.length;
const rest = Float64Array.from(model.muscles, (m) => m.optimalFiberLength + m.tendonSlackLength);
const options: MuscleSetOptions = {
  preset: 'seed',
  rules: SIMULATION_RULES,
  activationDynamics: true,
  substeps: 1,
  fiberInterval: 4,
};

/** 200 steps of 2 ms with every MTU moving by up to 2% of its rest length and excitations changing. */
function run(set: MuscleSet): Float64Array[] {
  const lengths = new Float64Array(n);
  const trace: Float64Array[] = [];
  set.excitations.fill(0.2);
  set.equilibrate(rest);
  for (let k = 1; k <= 200; k++) {
    for (let m = 0; m < n; m++) lengths[m] = rest[m]! * (1 + 0.02 * Math.sin(0.05 * k + m));
    if (k === 50) set.excitations.fill(0.8);
    if (k === 120) set.excitations.fill(0);
    set.step(lengths, 0.002);
    trace.push(Float64Array.from(set.tensions));
  }
  return trace;
}

describe('MuscleSet muscle models', () => {
  it('Thelen muscles given explicitly run the Thelen step exactly as by default', () => {
    const a = run(new MuscleSet(model, options));
    const b = run(new MuscleSet(model, { ...options, muscles: musclesFor('thelen', model, null) }));
    expect(b).toEqual(a);
    expect(new MuscleSet(model, options).muscleModel).toBe('thelen');
  });

  for (const name of ['millard', 'degroote'] as const) {
    it(`${name}: steps every muscle, finite and deterministic, activations following the excitations`, () => {
      const muscles = musclesFor(name, model, millard);
      const set = new MuscleSet(model, { ...options, muscles });
      expect(set.muscleModel).toBe(name);
      const a = run(set);
      for (const t of a) for (const f of t) expect(Number.isFinite(f) && f >= 0).toBe(true);
      // Activation rose towards 0.8, then fell towards the floor (0.01 for both: Millard's minimum activation,
      // De Groote's min_control from the conversion).
      expect(Math.max(...set.activations)).toBeLessThan(0.2);
      expect(Math.min(...set.activations)).toBeGreaterThanOrEqual(0.01);
      expect(run(new MuscleSet(model, { ...options, muscles }))).toEqual(a);
      // The preset and rules do not reach these muscles.
      const plain = run(
        new MuscleSet(model, { ...options, preset: 'opensim', rules: OPENSIM_RULES, muscles }),
      );
      expect(plain).toEqual(a);
    });

    it(`${name}: between fiber steps the tendon follows the MTU (tension changes every step)`, () => {
      const set = new MuscleSet(model, { ...options, muscles: musclesFor(name, model, millard) });
      const trace = run(set);
      const m = model.muscles.findIndex((x) => x.name === 'vas_int_r');
      let changed = 0;
      let taut = 0;
      for (let k = 1; k < trace.length; k++) {
        if (trace[k]![m]! > 0 && trace[k - 1]![m]! > 0) taut++;
        if (trace[k]![m] !== trace[k - 1]![m]) changed++;
      }
      // Every step where the tendon is taut (a slack one carries 0 in both).
      expect(taut).toBeGreaterThan(150);
      expect(changed).toBeGreaterThanOrEqual(taut);
    });
  }

  it('without activation dynamics, activation is the excitation', () => {
    const set = new MuscleSet(model, {
      ...options,
      activationDynamics: false,
      fiberInterval: 1,
      muscles: musclesFor('millard', model, millard),
    });
    set.excitations.fill(0.6);
    set.equilibrate(rest);
    set.step(rest, 0.002);
    expect([...new Set(set.activations)]).toEqual([0.6]);
  });

  it('refuses muscles out of order, naming the muscle', () => {
    const d = musclesFor('degroote', model, null);
    expect(() => new MuscleSet(model, { ...options, muscles: [d[1]!, d[0]!, ...d.slice(2)] })).toThrow(
      `muscles[0] (${d[1]!.name}): expected ${d[0]!.name} in this place`,
    );
  });

  it('runs each muscle its own class: a mix steps every muscle as its own class alone would', () => {
    const d = musclesFor('degroote', model, null);
    const mixed = new MuscleSet(model, { ...options, muscles: [model.muscles[0]!, ...d.slice(1)] });
    expect(mixed.muscleModel).toBeNull();
    expect(mixed.models!.map((x) => x.muscleClass).slice(0, 2)).toEqual([
      'Thelen2003Muscle',
      'DeGrooteFregly2016Muscle',
    ]);
    // The model's muscles are Thelen's: their parameters stay for the ragdoll's statics.
    expect(mixed.params).toHaveLength(n);
    const a = run(mixed);
    const b = run(new MuscleSet(model, { ...options, muscles: d }));
    for (let k = 0; k < a.length; k++) expect(a[k]!.slice(1)).toEqual(b[k]!.slice(1));
    // The Thelen muscle among them runs as OpenSim's plain Thelen2003Muscle (ThelenModel), bit for bit the Thelen
    // step under the opensim preset, not the seed preset the set was given.
    const thelen = run(new MuscleSet(model, { ...options, preset: 'opensim', rules: OPENSIM_RULES }));
    for (let k = 0; k < a.length; k++) expect(a[k]![0]).toBe(thelen[k]![0]);
  });

  it("runs a model file's own Millard muscles as the ragdoll runs them, with no Thelen parameters", () => {
    const own = new MuscleSet(millard, options);
    expect(own.muscleModel).toBe('millard');
    expect(own.params).toBeNull();
    expect(run(own)).toEqual(
      run(new MuscleSet(model, { ...options, muscles: musclesFor('millard', model, millard) })),
    );
  });
});
