// Length and force directions of a polyline of path points (xyz triples), shared by both path APIs.

/** Sum of the segment lengths of the `count` points starting at point `first` of `p`. */
export function polylineLength(p: Float64Array, first: number, count: number): number {
  let length = 0;
  for (let i = first, end = first + count - 1; i < end; i++) {
    const o = 3 * i;
    const dx = p[o + 3]! - p[o]!;
    const dy = p[o + 4]! - p[o + 1]!;
    const dz = p[o + 5]! - p[o + 2]!;
    length += Math.sqrt(dx * dx + dy * dy + dz * dz);
  }
  return length;
}

/**
 * Per point, the force a unit tension exerts on it: each segment pulls its two ends toward each other, so a
 * point gets the unit vector toward its predecessor plus the one toward its successor. Writes `out` in the
 * layout of `p`. Coincident neighbours (zero-length segments) contribute nothing.
 */
export function polylineForceDirections(
  p: Float64Array,
  first: number,
  count: number,
  out: Float64Array,
): void {
  for (let i = first, end = first + count; i < end; i++) out.fill(0, 3 * i, 3 * i + 3);
  for (let i = first, end = first + count - 1; i < end; i++) {
    const o = 3 * i;
    const dx = p[o + 3]! - p[o]!;
    const dy = p[o + 4]! - p[o + 1]!;
    const dz = p[o + 5]! - p[o + 2]!;
    const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
    if (!(len > 0)) continue;
    const ux = dx / len;
    const uy = dy / len;
    const uz = dz / len;
    out[o] = out[o]! + ux;
    out[o + 1] = out[o + 1]! + uy;
    out[o + 2] = out[o + 2]! + uz;
    out[o + 3] = out[o + 3]! - ux;
    out[o + 4] = out[o + 4]! - uy;
    out[o + 5] = out[o + 5]! - uz;
  }
}
