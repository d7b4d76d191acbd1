// A muscle's path points compiled against the model's own coordinate order, and its wrapping (WrappedPath of
// src/model/path/wrap/) when it has path wraps, cached per Model; the readable path API builds on it.
import { bodyIndexOf, type KinematicTree, kinematicTree } from '../kinematics/tree.ts';
import type { AnyModel, AnyMuscle } from '../schema.ts';
import { CompiledPoint, coordinateRanges } from './point.ts';
import { type WrapEntry, WrappedPath } from './wrap/wrappedPath.ts';

export interface MusclePoints {
  readonly muscle: AnyMuscle;
  readonly points: readonly CompiledPoint[];
  /** Tree body index of each point. */
  readonly bodies: Int32Array;
  /**
   * The path wrapped over its wrap objects (null without path wraps). It keeps, as OpenSim's PathWraps do, what
   * its last wrap found, so a sequence of poses computes as OpenSim computes the same sequence.
   */
  readonly wrapped: WrappedPath | null;
  /** Tree body index of each wrap object of the path (they move the path as its points' bodies do). */
  readonly wrapBodies: Int32Array;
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
    compiled = compileMuscle(model, kinematicTree(model), m);
    byName.set(name, compiled);
  }
  return compiled;
}

function compileMuscle(model: AnyModel, tree: KinematicTree, muscle: AnyMuscle): MusclePoints {
  const indexOf = (c: string) => {
    const i = tree.coordinateIndex.get(c);
    if (i === undefined) throw new Error(`muscle ${muscle.name}: unknown coordinate ${c}`);
    return i;
  };
  const rangeOf = coordinateRanges(model.coordinates);
  const points = muscle.path.map((p) => CompiledPoint.of(p, indexOf, rangeOf));
  const bodies = Int32Array.from(points, (p) => bodyIndexOf(tree, p.body));
  const entries: WrapEntry[] = (muscle.wraps ?? []).map((pathWrap) => {
    const object = model.wrapObjects?.find((o) => o.name === pathWrap.wrapObject);
    if (!object) throw new Error(`muscle ${muscle.name}: unknown wrap object ${pathWrap.wrapObject}`);
    return { pathWrap, object, body: bodyIndexOf(tree, object.body) };
  });
  return {
    muscle,
    points,
    bodies,
    wrapped: entries.length > 0 ? new WrappedPath(entries, Array.from(bodies)) : null,
    wrapBodies: Int32Array.from(entries, (e) => e.body),
  };
}
