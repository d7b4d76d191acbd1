// Which muscle is under the pointer: the nearest path segment on screen, within a few pixels. Pure, on screen
// coordinates the caller projected (NaN for points behind the camera).

/**
 * @param screen x, y in pixels per point slot
 * @param first, count each muscle's first slot and active point count
 * @returns the muscle index, or -1 when no segment passes within maxDistance pixels of (x, y)
 */
export function nearestMuscle(
  screen: Float32Array,
  first: readonly number[],
  count: ArrayLike<number>,
  x: number,
  y: number,
  maxDistance: number,
): number {
  let best = -1;
  let bestD2 = maxDistance * maxDistance;
  for (let m = 0; m < first.length; m++) {
    const start = first[m]!;
    const end = start + count[m]!;
    for (let s = start; s + 1 < end; s++) {
      const d2 = segmentDistance2(
        screen[2 * s]!,
        screen[2 * s + 1]!,
        screen[2 * s + 2]!,
        screen[2 * s + 3]!,
        x,
        y,
      );
      if (d2 <= bestD2) {
        bestD2 = d2;
        best = m;
      }
    }
  }
  return best;
}

/** Squared distance from (x, y) to the segment a-b; Infinity if either end is not on screen. */
export function segmentDistance2(
  ax: number,
  ay: number,
  bx: number,
  by: number,
  x: number,
  y: number,
): number {
  if (Number.isNaN(ax) || Number.isNaN(ay) || Number.isNaN(bx) || Number.isNaN(by))
    return Number.POSITIVE_INFINITY;
  const dx = bx - ax;
  const dy = by - ay;
  const len2 = dx * dx + dy * dy;
  const t = len2 > 0 ? Math.min(1, Math.max(0, ((x - ax) * dx + (y - ay) * dy) / len2)) : 0;
  const px = ax + t * dx - x;
  const py = ay + t * dy - y;
  return px * px + py * py;
}
