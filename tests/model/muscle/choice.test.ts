// The muscle models gait2392 runs with: Thelen (the model's own), Millard (the second model file, which must fit
// the first) and De Groote (the Thelen muscles converted by replaceMuscles).
import { describe, expect, it } from 'vitest';
import {
  checkMuscleModel,
  MUSCLE_MODELS,
  MuscleModelError,
  muscleModelOf,
  musclesFor,
} from '../../../src/model/muscle/choice.ts';
import { replaceMusclesWithDeGroote } from '../../../src/model/muscle/degroote/convert.ts';
import { muscleClassOf } from '../../../src/model/schema.ts';
import { loadRepoMillardModel, loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const millard = loadRepoMillardModel();

describe('musclesFor', () => {
  it('thelen: the model file itself; degroote: replaceMuscles of it; millard: the Millard file', () => {
    expect(musclesFor('thelen', model, null)).toBe(model.muscles);
    expect(musclesFor('degroote', model, null)).toEqual(replaceMusclesWithDeGroote(model).muscles);
    expect(musclesFor('millard', model, millard)).toBe(millard.muscles);
    for (const name of MUSCLE_MODELS) {
      const classes = new Set(musclesFor(name, model, millard).map(muscleClassOf));
      expect([...classes].map(muscleModelOf)).toEqual([name]);
    }
  });

  it('millard without its file is refused, naming the file', () => {
    expect(() => musclesFor('millard', model, null)).toThrow(/muscles-millard\.json/);
  });
});

describe('public/muscles-millard.json', () => {
  it("is OpenSim's Millard gait2392 with the Thelen model's bodies, joints, coordinates and paths", () => {
    expect(millard.source.file).toBe('gait2392_millard2012muscle.osim');
    const { source: _a, muscles: _b, ...rest } = millard;
    const { source: _c, muscles: _d, ...thelenRest } = model;
    expect(rest).toEqual(thelenRest);
    expect(() => checkMuscleModel(millard, model, 'Millard2012EquilibriumMuscle')).not.toThrow();
  });

  it('a file that does not fit is refused naming the muscle and what differs', () => {
    const swapped = {
      ...millard,
      muscles: [millard.muscles[1]!, millard.muscles[0]!, ...millard.muscles.slice(2)],
    };
    expect(() => checkMuscleModel(swapped, model, 'Millard2012EquilibriumMuscle')).toThrow(
      `muscles[0] (${millard.muscles[1]!.name}): expected ${model.muscles[0]!.name} in this place`,
    );
    const moved = {
      ...millard,
      muscles: millard.muscles.map((m, i) => (i === 3 ? { ...m, path: m.path.slice(1) } : m)),
    };
    expect(() => checkMuscleModel(moved, model, 'Millard2012EquilibriumMuscle')).toThrow(MuscleModelError);
    expect(() => checkMuscleModel(moved, model, 'Millard2012EquilibriumMuscle')).toThrow(
      `muscles[3] (${model.muscles[3]!.name}).path: differs`,
    );
    expect(() => checkMuscleModel(model, model, 'Millard2012EquilibriumMuscle')).toThrow(
      'is a Thelen2003Muscle, expected Millard2012EquilibriumMuscle',
    );
    expect(() =>
      checkMuscleModel(
        { ...millard, muscles: millard.muscles.slice(1) },
        model,
        'Millard2012EquilibriumMuscle',
      ),
    ).toThrow('91 muscles, the model has 92');
  });
});
