// Length and force directions of a polyline of path points (xyz triples): the readable path API's
// (geometry.ts) segments in a row, each by segment.ts as the compiled passes do, so the two agree bit for bit
// (tests/model/path/fullPass.test.ts).
import { segment } from './segment.ts';

/**
 * Length of the `count` points starting at point `first` of `p` (the sum of its segment lengths, in path
 * order). When `directions` is given, also writes there, in the layout of `p`, the force a unit tension
 * exerts on each point: each segment pulls its two ends toward each other, so a point gets the unit vector
 * toward its successor plus the one toward its predecessor. Coincident neighbours (a zero-length segment)
 * add nothing (their units are zero).
 */
export function polyline(
  p: Float64Array,
  first: number,
  count: number,
  directions: Float64Array | null,
): number {
  // A plain loop: TypedArray.fill on a few elements costs more than the rest of a short path.
  if (directions) for (let i = 3 * first, end = 3 * (first + count); i < end; i++) directions[i] = 0;
  let length = 0;
  for (let i = first, end = first + count - 1; i < end; i++) {
    const o = 3 * i;
    const g = segment(p[o]!, p[o + 1]!, p[o + 2]!, p[o + 3]!, p[o + 4]!, p[o + 5]!);
    length += g.length;
    if (directions) {
      directions[o] = directions[o]! + g.sx;
      directions[o + 1] = directions[o + 1]! + g.sy;
      directions[o + 2] = directions[o + 2]! + g.sz;
      directions[o + 3] = directions[o + 3]! - g.ex;
      directions[o + 4] = directions[o + 4]! - g.ey;
      directions[o + 5] = directions[o + 5]! - g.ez;
    }
  }
  return length;
}
