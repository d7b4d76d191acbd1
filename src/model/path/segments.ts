// Length and force directions of a polyline of path points (xyz triples), for the readable path API
// (geometry.ts); compiled.ts's passes inline the same arithmetic in the same order
// (tests/model/path/compiled.test.ts holds them equal to 1e-12).

/**
 * Length of the `count` points starting at point `first` of `p` (the sum of its segment lengths). When
 * `directions` is given, also writes there, in the layout of `p`, the force a unit tension exerts on each
 * point: each segment pulls its two ends toward each other, so a point gets the unit vector toward its
 * successor plus the one toward its predecessor. Coincident neighbours (a zero-length segment) add nothing.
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
    const dx = p[o + 3]! - p[o]!;
    const dy = p[o + 4]! - p[o + 1]!;
    const dz = p[o + 5]! - p[o + 2]!;
    const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
    length += len;
    if (directions && len > 0) {
      const inv = 1 / len;
      const ux = dx * inv;
      const uy = dy * inv;
      const uz = dz * inv;
      directions[o] = directions[o]! + ux;
      directions[o + 1] = directions[o + 1]! + uy;
      directions[o + 2] = directions[o + 2]! + uz;
      directions[o + 3] = directions[o + 3]! - ux;
      directions[o + 4] = directions[o + 4]! - uy;
      directions[o + 5] = directions[o + 5]! - uz;
    }
  }
  return length;
}
