import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { closestParameter, nearestMuscle, SAME_DISTANCE } from '../../../src/ui/scene/picking.ts';

/** Screen slots from [x, y, z] triples. */
const slots = (...p: [number, number, number][]) => Float32Array.from(p.flat());

describe('muscle picking', () => {
  // Muscle 0: a horizontal line at y = 10 (depth 0.5); muscle 1: a vertical line at x = 50 (depth 0.2).
  const screen = slots([0, 10, 0.5], [100, 10, 0.5], [50, 0, 0.2], [50, 100, 0.2], [0, 0, 0]);
  const first = [0, 2];
  const count = [2, 2];

  it('picks the segment under the pointer, or nothing beyond the distance', () => {
    expect(nearestMuscle(screen, first, count, 20, 12, 8)).toBe(0);
    expect(nearestMuscle(screen, first, count, 52, 80, 8)).toBe(1);
    expect(nearestMuscle(screen, first, count, 20, 40, 8)).toBe(-1);
    // Beyond a segment's end the distance is to the end point.
    expect(nearestMuscle(screen, first, count, 105, 10, 8)).toBe(0);
    expect(nearestMuscle(screen, first, count, 115, 10, 8)).toBe(-1);
  });

  it('prefers the line in front where two pass about as near', () => {
    // At the crossing both are within SAME_DISTANCE: the vertical line is nearer the camera.
    expect(nearestMuscle(screen, first, count, 51, 11, 8)).toBe(1);
    // Clearly nearer to the horizontal line: distance wins over depth.
    expect(nearestMuscle(screen, first, count, 50 + SAME_DISTANCE + 4, 10, 8)).toBe(0);
  });

  it('on the drawn pixels of a line, picks the line shown there, not a nearer-to-camera one beside it', () => {
    // Muscle 0 at y = 10 (depth 0.5), muscle 1 in front at y = 12.5 (depth 0.2); lines 4 px wide.
    const side = slots([0, 10, 0.5], [100, 10, 0.5], [0, 12.5, 0.2], [100, 12.5, 0.2]);
    const half = 2;
    // At y = 10 the pixel shows muscle 0 (muscle 1's pixels end at y = 10.5): muscle 0, though 1 is as near.
    expect(nearestMuscle(side, [0, 2], [2, 2], 50, 10, 8, half)).toBe(0);
    expect(nearestMuscle(side, [0, 2], [2, 2], 50, 10, 8)).toBe(1);
    // Where both lines are drawn (y = 11), the front one shows and is picked.
    expect(nearestMuscle(side, [0, 2], [2, 2], 50, 11, 8, half)).toBe(1);
    // Off both lines the nearest is picked (y = 16), or where they are about as near, the front one (y = 7).
    expect(nearestMuscle(side, [0, 2], [2, 2], 50, 16, 8, half)).toBe(1);
    expect(nearestMuscle(side, [0, 2], [2, 2], 50, 7, 8, half)).toBe(1);
    // At the edge of muscle 0's pixels (y = 8) it is shown, and picked.
    expect(nearestMuscle(side, [0, 2], [2, 2], 50, 8, 8, half)).toBe(0);
  });

  it("uses only each muscle's active points and skips points off screen", () => {
    expect(nearestMuscle(screen, first, [1, 2], 20, 10, 8)).toBe(-1);
    const behind = slots([Number.NaN, Number.NaN, 0], [100, 10, 0.5]);
    expect(nearestMuscle(behind, [0], [2], 99, 10, 8)).toBe(-1);
  });

  it('finds the closest point of a segment', () => {
    expect(closestParameter(0, 0, 10, 0, 5, 3)).toBe(0.5);
    expect(closestParameter(0, 0, 10, 0, -5, 3)).toBe(0);
    expect(closestParameter(0, 0, 0, 0, 5, 3)).toBe(0);
    fc.assert(
      fc.property(
        fc.array(fc.double({ min: -1e3, max: 1e3, noNaN: true }), { minLength: 6, maxLength: 6 }),
        (v) => {
          const t = closestParameter(v[0]!, v[1]!, v[2]!, v[3]!, v[4]!, v[5]!);
          expect(t).toBeGreaterThanOrEqual(0);
          expect(t).toBeLessThanOrEqual(1);
        },
      ),
    );
  });
});
