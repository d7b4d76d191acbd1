import { describe, expect, it } from 'vitest';
import { FatSegments } from '../../../src/ui/scene/fatSegments.ts';

describe('wide segments', () => {
  const segments = new FatSegments(3, { width: 4 });
  const g = segments.mesh.geometry;
  const at = (name: string, v: number) => Array.from(g.getAttribute(name).array.slice(3 * v, 3 * v + 3));

  it('puts each end on two vertices, with the other end beside it, and draws only what was committed', () => {
    const src = Float32Array.of(9, 9, 9, 1, 2, 3, 4, 5, 6);
    segments.set(1, src, 3, 6);
    segments.setColour(1, 0.5, 0.25, 1);
    segments.commit(2);
    for (const v of [4, 5]) {
      expect(at('position', v)).toEqual([1, 2, 3]);
      expect(at('other', v)).toEqual([4, 5, 6]);
    }
    for (const v of [6, 7]) {
      expect(at('position', v)).toEqual([4, 5, 6]);
      expect(at('other', v)).toEqual([1, 2, 3]);
    }
    for (let v = 4; v < 8; v++) expect(at('segmentColour', v)).toEqual([0.5, 0.25, 1]);
    expect(g.drawRange).toMatchObject({ start: 0, count: 12 });
    expect(segments.mesh.visible).toBe(true);
    segments.commit(0);
    expect(segments.mesh.visible).toBe(false);
  });

  it('winds both triangles counter-clockwise on screen whichever way the segment runs (front faces)', () => {
    const corner = g.getAttribute('corner');
    const index = g.getIndex()!;
    // The vertex shader's offsets for a segment from a to b on screen (px), as in fatSegments.ts.
    for (const [a, b] of [
      [
        [0, 0],
        [10, 3],
      ],
      [
        [5, 5],
        [-7, 1],
      ],
      [
        [0, 0],
        [0, -9],
      ],
    ] as const) {
      const screen = (v: number) => {
        const end = corner.getX(v);
        const side = corner.getY(v);
        const here = end < 0 ? a : b;
        const there = end < 0 ? b : a;
        const d = [here[0] - there[0], here[1] - there[1]];
        const len = Math.hypot(d[0]!, d[1]!);
        const along = [(d[0]! / len) * end, (d[1]! / len) * end];
        const across = [-along[1]!, along[0]!];
        return [here[0] + across[0]! * side + along[0]! * end, here[1] + across[1]! * side + along[1]! * end];
      };
      for (let t = 0; t < 6; t += 3) {
        const [p, q, r] = [0, 1, 2].map((k) => screen(index.getX(t + k)));
        const cross = (q![0]! - p![0]!) * (r![1]! - p![1]!) - (q![1]! - p![1]!) * (r![0]! - p![0]!);
        expect(cross).toBeGreaterThan(0);
      }
    }
  });
});
