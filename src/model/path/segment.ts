// One straight path segment: its length and the unit vectors along it at its two ends. The one copy of this
// arithmetic: the compiled passes, the path tables' rest lengths and the readable API's polyline all call it.
// A segment pulls each end toward the other along these units (per newton of tension). A wrapped segment (a
// later wrap object between two points) is to give the same result, with the tangents where the path leaves
// its start and reaches its end as the two units, so its callers need no other arithmetic.
//
// The result is a fresh object of seven doubles: the passes call this where V8 inlines it, and then its
// escape analysis keeps the fields in registers (no allocation, no boxed doubles; bench-paths.ts counts the
// garbage collections of the hot passes to show it). A call V8 did not inline would box the doubles passed
// and allocate the result, so a pass keeps its calls of this and of placement.ts's place few.

export interface Segment {
  /** Length (m). */
  readonly length: number;
  /** Unit vector where the segment leaves its start (zero for a zero length: coincident points pull nothing). */
  readonly sx: number;
  readonly sy: number;
  readonly sz: number;
  /** Unit vector where the segment reaches its end (a straight segment's is the start's). */
  readonly ex: number;
  readonly ey: number;
  readonly ez: number;
}

/** The straight segment from (ax, ay, az) to (bx, by, bz); the unit is one reciprocal, then three products. */
export function segment(ax: number, ay: number, az: number, bx: number, by: number, bz: number): Segment {
  const dx = bx - ax;
  const dy = by - ay;
  const dz = bz - az;
  const length = Math.sqrt(dx * dx + dy * dy + dz * dz);
  let ux = 0;
  let uy = 0;
  let uz = 0;
  if (length > 0) {
    const inv = 1 / length;
    ux = dx * inv;
    uy = dy * inv;
    uz = dz * inv;
  }
  return { length, sx: ux, sy: uy, sz: uz, ex: ux, ey: uy, ez: uz };
}
