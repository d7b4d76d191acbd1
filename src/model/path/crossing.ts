// Which coordinates a muscle crosses: those whose change moves one of its path points relative to another.
// A joint does that when the bodies beyond it hold some, but not all, of the muscle's points; a moving or
// conditional point's own coordinate does it too.
import { isInSubtree, kinematicTree } from '../kinematics/tree.ts';
import type { Model, Muscle } from '../schema.ts';
import { musclePoints } from './musclePoints.ts';

/** Names of the coordinates crossing the muscle, in the model's coordinate order. */
export function coordinatesCrossing(model: Model, muscle: string | Muscle): string[] {
  const tree = kinematicTree(model);
  const { points, bodies } = musclePoints(model, muscle);
  const crossing = new Set<number>();
  for (const j of tree.joints) {
    const child = tree.bodyIndex.get(j.child)!;
    const beyond = Array.from(bodies, (b) => isInSubtree(tree, child, b));
    if (beyond.some(Boolean) && !beyond.every(Boolean)) {
      for (const c of j.coordinates) if (c >= 0) crossing.add(c);
    }
  }
  for (const p of points) for (const c of p.ownCoordinates()) crossing.add(c);
  return tree.coordinates.filter((_, i) => crossing.has(i));
}

/** Names of the muscles the coordinate crosses, in the model's muscle order. */
export function musclesCrossing(model: Model, coordinate: string): string[] {
  if (!model.coordinates.some((c) => c.name === coordinate))
    throw new Error(`unknown coordinate ${coordinate}`);
  return model.muscles.filter((m) => coordinatesCrossing(model, m).includes(coordinate)).map((m) => m.name);
}
