import { describe, expect, it } from 'vitest';
import {
  closestPointOnLine,
  closestPointOnUnitLine,
  distanceSquaredPointToLine,
  dsign,
  intersectLineSegPlane,
  intersectLines,
  lines,
  normalizeOrZero,
} from '../../../../src/model/path/wrap/wrapMath.ts';

const v = (x: number, y: number, z: number) => new Float64Array([x, y, z]);

describe('WrapMath', () => {
  it('finds the closest points of two skew lines and their parameters along each segment', () => {
    // x axis from (-1,0,0) to (1,0,0); a line along y at z = 2 through x = 0.5
    const a = v(0, 0, 0);
    const b = v(0, 0, 0);
    expect(intersectLines(v(-1, 0, 0), v(1, 0, 0), v(0.5, -2, 2), v(0.5, 2, 2), a, b)).toBe(true);
    expect(Array.from(a)).toEqual([0.5, 0, 0]);
    expect(Array.from(b)).toEqual([0.5, 0, 2]);
    expect(lines.s).toBeCloseTo(0.75, 15);
    expect(lines.t).toBeCloseTo(0.5, 15);
    // parallel lines have no answer: NaN parameters
    expect(intersectLines(v(0, 0, 0), v(1, 0, 0), v(0, 1, 0), v(2, 1, 0), a, b)).toBe(false);
    expect(lines.s).toBeNaN();
  });

  it('projects on a unit axis as closestPointOnLine does, bit for bit', () => {
    const axis = v(0, 0, 1);
    const a = v(0, 0, 0);
    const b = v(0, 0, 0);
    let seed = 7;
    const rnd = () => {
      seed = (seed * 16807) % 2147483647;
      return seed / 2147483647 - 0.5;
    };
    for (let k = 0; k < 200; k++) {
      const pt = v(rnd(), rnd(), rnd());
      const at = v(rnd(), rnd(), rnd());
      expect(closestPointOnUnitLine(pt, at, axis, a)).toBe(closestPointOnLine(pt, at, axis, b));
      expect(Array.from(a)).toEqual(Array.from(b));
    }
  });

  it('projects a point on a line, with t in units of the line vector', () => {
    const c = v(0, 0, 0);
    expect(closestPointOnLine(v(3, 4, 0), v(1, 0, 0), v(2, 0, 0), c)).toBeCloseTo(1, 15);
    expect(Array.from(c)).toEqual([3, 0, 0]);
    expect(distanceSquaredPointToLine(v(3, 4, 0), v(1, 0, 0), v(2, 0, 0))).toBeCloseTo(16, 14);
  });

  it('meets a plane only within the segment (to 1e-5 of its length)', () => {
    const at = v(0, 0, 0);
    const up = v(0, 0, 1);
    expect(intersectLineSegPlane(v(0, 0, -1), v(0, 0, 1), up, -0.5, at)).toBe(true);
    expect(Array.from(at)).toEqual([0, 0, 0.5]);
    expect(intersectLineSegPlane(v(0, 0, -1), v(0, 0, 1), up, -1.5, at)).toBe(false);
    // a segment in the plane's direction never meets it
    expect(intersectLineSegPlane(v(0, 0, 0), v(1, 0, 0), up, 0, at)).toBe(false);
  });

  it('normalizes, or zeroes below machine epsilon; DSIGN counts zero as positive', () => {
    const out = v(9, 9, 9);
    expect(normalizeOrZero(out, v(0, 3, 4))).toBe(5);
    expect(out[1]).toBeCloseTo(0.6, 15);
    expect(normalizeOrZero(out, v(1e-17, 0, 0))).toBe(1e-17);
    expect(Array.from(out)).toEqual([0, 0, 0]);
    expect(dsign(0)).toBe(1);
    expect(dsign(-0)).toBe(1);
    expect(dsign(-1e-300)).toBe(-1);
  });
});
