// The support polygon's hull: Andrew's monotone chain against the points it must and must not keep.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { convexHull } from '../../../src/ui/scene/balanceMarkers.ts';

/** The hull's point indices for points given as [x, z] pairs, through the allocation-free API. */
function hullOf(points: readonly (readonly [number, number])[]): number[] {
  const out = new Int32Array(2 * points.length);
  const count = convexHull(
    points.map((p) => p[0]),
    points.map((p) => p[1]),
    points.length,
    new Int32Array(points.length),
    out,
  );
  return Array.from(out.subarray(0, count));
}

describe('convexHull', () => {
  it('keeps the outer corners of two feet side by side, counter-clockwise, and drops the inner ones', () => {
    // Right sole (z > 0) and left sole (z < 0), heel at x = 0, toe at x = 0.24.
    const points: [number, number][] = [
      [0, 0.13],
      [0.24, 0.13],
      [0.24, 0.04],
      [0, 0.04],
      [0, -0.04],
      [0.24, -0.04],
      [0.24, -0.13],
      [0, -0.13],
    ];
    const hull = hullOf(points);
    expect(hull.map((i) => points[i]).sort()).toEqual(
      [
        [0, -0.13],
        [0, 0.13],
        [0.24, -0.13],
        [0.24, 0.13],
      ].sort(),
    );
  });

  it('every point lies inside or on the hull, which turns one way', () => {
    fc.assert(
      fc.property(
        fc.array(
          fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true })),
          {
            minLength: 3,
            maxLength: 16,
          },
        ),
        (points) => {
          const hull = hullOf(points);
          for (let i = 0; i < hull.length; i++) {
            const [ax, az] = points[hull[i]!]!;
            const [bx, bz] = points[hull[(i + 1) % hull.length]!]!;
            for (const [px, pz] of points)
              expect((bx - ax) * (pz - az) - (bz - az) * (px - ax)).toBeGreaterThanOrEqual(-1e-12);
          }
        },
      ),
    );
  });
});
