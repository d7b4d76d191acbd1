// Which coordinates a muscle crosses: those whose change moves one of its path points relative to another.
// A joint does that when the bodies beyond it hold some, but not all, of the muscle's points and wrap objects (for
// a wrapped path, any of them); a moving or conditional point's own coordinate does it too.
import { isInSubtree, kinematicTree } from '../kinematics/tree.ts';
import type { AnyModel, AnyMuscle } from '../schema.ts';
import { musclePoints } from './musclePoints.ts';

/** Names of the coordinates crossing the muscle, in the model's coordinate order. */
export function coordinatesCrossing(model: AnyModel, muscle: string | AnyMuscle): string[] {
  const tree = kinematicTree(model);
  const { points, bodies, wrapBodies } = musclePoints(model, muscle);
  const crossing = new Set<number>();
  const moving = [...bodies, ...wrapBodies];
  for (const j of tree.joints) {
    const child = tree.bodyIndex.get(j.child)!;
    const beyond = moving.map((b) => isInSubtree(tree, child, b));
    // A wrapped path's unit-tension forces need not balance on a joint that carries all of it (OpenSim's
    // tangent points are read from where an earlier wrap pass put them): every joint above it gets its share.
    if (beyond.some(Boolean) && (wrapBodies.length > 0 || !beyond.every(Boolean))) {
      for (const c of j.coordinates) if (c >= 0) crossing.add(c);
    }
  }
  for (const p of points) for (const c of p.ownCoordinates()) crossing.add(c);
  return tree.coordinates.filter((_, i) => crossing.has(i));
}

/** Names of the muscles the coordinate crosses, in the model's muscle order. */
export function musclesCrossing(model: AnyModel, coordinate: string): string[] {
  if (!model.coordinates.some((c) => c.name === coordinate))
    throw new Error(`unknown coordinate ${coordinate}`);
  return model.muscles.filter((m) => coordinatesCrossing(model, m).includes(coordinate)).map((m) => m.name);
}

/**
 * The coordinates the muscle has a moment arm about: the independent ones among those crossing it, and the
 * independent coordinate of every coupler whose dependent one crosses it (in the model's coordinate order).
 */
export function momentArmCoordinates(model: AnyModel, muscle: string | AnyMuscle): string[] {
  const tree = kinematicTree(model);
  const out = new Set(coordinatesCrossing(model, muscle).map((c) => tree.coordinateIndex.get(c)!));
  // Couplers are ordered independent first, so walking them backwards carries a chain to its root.
  for (let k = tree.couplers.length - 1; k >= 0; k--) {
    const c = tree.couplers[k]!;
    if (out.has(c.dependent)) out.add(c.independent);
  }
  return tree.coordinates.filter((_, i) => out.has(i) && tree.dependent[i] === 0);
}
