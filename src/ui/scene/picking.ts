// Which muscle is under the pointer. What the user sees is what they pick: where the pointer is on the drawn
// pixels of one or more lines, the one in front (the one the depth test shows there); elsewhere, among path
// segments passing within a few pixels, the nearest, and among those about as near, the one in front.
// Pure, on screen coordinates the caller projected (NaN for points behind the camera).

/** Segments whose screen distances differ by less than this (px) count as equally near: depth decides. */
export const SAME_DISTANCE = 3;

/**
 * @param screen x, y (pixels) and depth (NDC z, smaller is nearer) per point slot
 * @param first, count each muscle's first slot and active point count
 * @param covered half the drawn line width (px): a segment this near covers the pointer's pixel (negative: by
 *   distance and depth alone)
 * @returns the muscle index, or -1 when no segment passes within maxDistance pixels of (x, y)
 */
export function nearestMuscle(
  screen: Float32Array,
  first: readonly number[],
  count: ArrayLike<number>,
  x: number,
  y: number,
  maxDistance: number,
  covered = -1,
): number {
  let best = -1;
  let bestD = Number.POSITIVE_INFINITY;
  let bestZ = Number.POSITIVE_INFINITY;
  // The frontmost segment whose drawn pixels the pointer is on.
  let under = -1;
  let underZ = Number.POSITIVE_INFINITY;
  for (let m = 0; m < first.length; m++) {
    const start = first[m]!;
    const end = start + count[m]!;
    for (let s = start; s + 1 < end; s++) {
      const a = 3 * s;
      const b = a + 3;
      const t = closestParameter(screen[a]!, screen[a + 1]!, screen[b]!, screen[b + 1]!, x, y);
      if (Number.isNaN(t)) continue;
      const px = screen[a]! + t * (screen[b]! - screen[a]!) - x;
      const py = screen[a + 1]! + t * (screen[b + 1]! - screen[a + 1]!) - y;
      const d = Math.sqrt(px * px + py * py);
      if (d > maxDistance) continue;
      const z = screen[a + 2]! + t * (screen[b + 2]! - screen[a + 2]!);
      if (d <= covered && z < underZ) {
        under = m;
        underZ = z;
      }
      const nearer = d < bestD - SAME_DISTANCE;
      const asNear = Math.abs(d - bestD) <= SAME_DISTANCE;
      if (nearer || (asNear && z < bestZ) || (asNear && z === bestZ && d < bestD)) {
        best = m;
        bestD = d;
        bestZ = z;
      }
    }
  }
  return under >= 0 ? under : best;
}

/** Parameter in [0, 1] of the point of segment a-b closest to (x, y); NaN if either end is off screen. */
export function closestParameter(
  ax: number,
  ay: number,
  bx: number,
  by: number,
  x: number,
  y: number,
): number {
  if (Number.isNaN(ax) || Number.isNaN(ay) || Number.isNaN(bx) || Number.isNaN(by)) return Number.NaN;
  const dx = bx - ax;
  const dy = by - ay;
  const len2 = dx * dx + dy * dy;
  return len2 > 0 ? Math.min(1, Math.max(0, ((x - ax) * dx + (y - ay) * dy) / len2)) : 0;
}
