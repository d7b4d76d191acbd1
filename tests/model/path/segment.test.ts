import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { segment } from '../../../src/model/path/segment.ts';

const coordinate = fc.double({ min: -2, max: 2, noNaN: true });
const point = fc.tuple(coordinate, coordinate, coordinate);

describe('segment', () => {
  it('is the distance and, at both ends, the direction from start to end (one reciprocal, three products)', () => {
    fc.assert(
      fc.property(point, point, ([ax, ay, az], [bx, by, bz]) => {
        const g = segment(ax, ay, az, bx, by, bz);
        const [dx, dy, dz] = [bx - ax, by - ay, bz - az];
        const length = Math.sqrt(dx * dx + dy * dy + dz * dz);
        expect(g.length).toBe(length);
        expect(g.length).toBeCloseTo(Math.hypot(dx, dy, dz), 15);
        if (length === 0) return;
        const inv = 1 / length;
        expect([g.sx, g.sy, g.sz]).toEqual([dx * inv, dy * inv, dz * inv]);
        // A straight segment pulls its two ends along one line.
        expect([g.ex, g.ey, g.ez]).toEqual([g.sx, g.sy, g.sz]);
        // Unit length, but for squares below the smallest normal double (there the length is rounded coarsely).
        if (length > 1e-150) expect(Math.hypot(g.sx, g.sy, g.sz)).toBeCloseTo(1, 15);
      }),
      { seed: 11, numRuns: 500 },
    );
  });

  it('pulls nothing between coincident points', () => {
    const g = segment(0.3, -0.1, 2, 0.3, -0.1, 2);
    expect(g).toEqual({ length: 0, sx: 0, sy: 0, sz: 0, ex: 0, ey: 0, ez: 0 });
    expect(Object.is(g.sx, 0) && Object.is(g.ex, 0)).toBe(true);
  });

  it('reverses its units, not its length, when its ends swap', () => {
    const a = segment(1, 2, 3, -1, 0.5, 4);
    const b = segment(-1, 0.5, 4, 1, 2, 3);
    expect(b.length).toBe(a.length);
    expect([b.sx, b.sy, b.sz]).toEqual([-a.sx, -a.sy, -a.sz]);
  });
});
