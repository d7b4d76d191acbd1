// The muscle model gait2392's muscles run with: 'thelen' (Thelen2003Muscle, the model file's own and the
// presets'), 'millard' (Millard2012EquilibriumMuscle: OpenSim's own Millard version of gait2392, a second model
// file) or 'degroote' (DeGrooteFregly2016Muscle: the Thelen muscles converted as OpenSim 4.6's
// DeGrooteFregly2016Muscle::replaceMuscles converts them). A muscle model is not a preset: the preset (seed |
// opensim) sets the body's mass and gravity for every muscle model, and its Thelen constants and section 4.1
// rules for Thelen only.
import type { AnyModel, AnyMuscle, Model, MuscleClass } from '../schema.ts';
import { muscleClassOf } from '../schema.ts';
import { replaceMusclesWithDeGroote } from './degroote/convert.ts';

export type MuscleModelName = 'thelen' | 'millard' | 'degroote';
export const MUSCLE_MODELS: readonly MuscleModelName[] = ['thelen', 'millard', 'degroote'];

/** The OpenSim class each muscle model runs. */
export const MUSCLE_CLASS: Readonly<Record<MuscleModelName, MuscleClass>> = {
  thelen: 'Thelen2003Muscle',
  millard: 'Millard2012EquilibriumMuscle',
  degroote: 'DeGrooteFregly2016Muscle',
};

/**
 * The muscle model a class belongs to; null for a class only a model file brings (Schutte1993Muscle_Deprecated,
 * RigidTendonMuscle),
 * which runs as its own but is no choice for gait2392.
 */
export function muscleModelOf(c: MuscleClass): MuscleModelName | null {
  switch (c) {
    case 'Thelen2003Muscle':
      return 'thelen';
    case 'Millard2012EquilibriumMuscle':
      return 'millard';
    case 'DeGrooteFregly2016Muscle':
      return 'degroote';
    case 'Schutte1993Muscle_Deprecated':
    case 'RigidTendonMuscle':
      return null;
  }
}

/** A second model file that does not fit the Thelen model it stands beside. */
export class MuscleModelError extends Error {
  override name = 'MuscleModelError';
}

/**
 * Checks that `other` is the Thelen model `model` with its muscles of class `muscleClass`: the same muscles in
 * the same order with the same paths (the simulation builds the body and the paths from `model`), every one of
 * that class. Throws a MuscleModelError naming the first muscle that differs and how.
 */
export function checkMuscleModel(other: AnyModel, model: Model, muscleClass: MuscleClass): void {
  const source = `${other.source.file}`;
  if (other.muscles.length !== model.muscles.length) {
    throw new MuscleModelError(
      `${source}: ${other.muscles.length} muscles, the model has ${model.muscles.length}`,
    );
  }
  other.muscles.forEach((m, i) => {
    const t = model.muscles[i]!;
    const at = `${source}: muscles[${i}] (${m.name})`;
    if (m.name !== t.name) throw new MuscleModelError(`${at}: expected ${t.name} in this place`);
    if (muscleClassOf(m) !== muscleClass) {
      throw new MuscleModelError(`${at}: is a ${muscleClassOf(m)}, expected ${muscleClass}`);
    }
    if (JSON.stringify(m.path) !== JSON.stringify(t.path)) {
      throw new MuscleModelError(`${at}.path: differs from the model's path of ${t.name}`);
    }
  });
}

/**
 * The muscles `model` runs under a muscle model: its own Thelen muscles, the Millard model file's muscles (which
 * must be given and fit the model: checkMuscleModel), or its Thelen muscles as replaceMuscles converts them.
 */
export function musclesFor(
  name: MuscleModelName,
  model: Model,
  millard: AnyModel | null | undefined,
): readonly AnyMuscle[] {
  switch (name) {
    case 'thelen':
      return model.muscles;
    case 'degroote':
      return replaceMusclesWithDeGroote(model).muscles;
    case 'millard':
      if (!millard)
        throw new MuscleModelError('the Millard muscle model needs its model file (muscles-millard.json)');
      checkMuscleModel(millard, model, MUSCLE_CLASS.millard);
      return millard.muscles;
  }
}
