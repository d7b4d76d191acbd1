// A muscle's path points compiled against the model's own coordinate order, cached per Model; the
// readable path API below builds on it.
import { bodyIndexOf, type KinematicTree, kinematicTree } from '../kinematics/tree.ts';
import type { AnyModel, AnyMuscle } from '../schema.ts';
import { CompiledPoint } from './point.ts';

export interface MusclePoints {
  readonly muscle: AnyMuscle;
  readonly points: readonly CompiledPoint[];
  /** Tree body index of each point. */
  readonly bodies: Int32Array;
}

const cache = new WeakMap<AnyModel, Map<string, MusclePoints>>();

export function musclePoints(model: AnyModel, muscle: string | AnyMuscle): MusclePoints {
  const name = typeof muscle === 'string' ? muscle : muscle.name;
  let byName = cache.get(model);
  if (!byName) {
    byName = new Map();
    cache.set(model, byName);
  }
  let compiled = byName.get(name);
  if (!compiled) {
    const m = model.muscles.find((x) => x.name === name);
    if (!m) throw new Error(`unknown muscle ${name}`);
    compiled = compileMuscle(kinematicTree(model), m);
    byName.set(name, compiled);
  }
  return compiled;
}

function compileMuscle(tree: KinematicTree, muscle: AnyMuscle): MusclePoints {
  const indexOf = (c: string) => {
    const i = tree.coordinateIndex.get(c);
    if (i === undefined) throw new Error(`muscle ${muscle.name}: unknown coordinate ${c}`);
    return i;
  };
  const points = muscle.path.map((p) => CompiledPoint.of(p, indexOf));
  return { muscle, points, bodies: Int32Array.from(points, (p) => bodyIndexOf(tree, p.body)) };
}
