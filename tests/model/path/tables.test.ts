import { describe, expect, it } from 'vitest';
import { CONDITIONAL, FIXED, MOVING } from '../../../src/model/path/point.ts';
import { pathTables } from '../../../src/model/path/tables.ts';
import type { PathPoint } from '../../../src/model/schema.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
// Deliberately not the model's orders.
const bodies = model.bodies.map((b) => b.name).reverse();
const coordinates = model.coordinates.map((c) => c.name).sort();
const tables = pathTables(model, bodies, coordinates);

/** The pairs (i, j), i < j, of a path's points that are neighbours for some set of active conditional points. */
function possibleNeighbours(path: readonly PathPoint[]): [number, number][] {
  const conditional = path.flatMap((p, i) => (p.type === 'conditional' ? [i] : []));
  const pairs = new Set<string>();
  for (let mask = 0; mask < 1 << conditional.length; mask++) {
    const active = path.flatMap((p, i) =>
      p.type !== 'conditional' || mask & (1 << conditional.indexOf(i)) ? [i] : [],
    );
    for (let k = 0; k + 1 < active.length; k++) pairs.add(`${active[k]},${active[k + 1]}`);
  }
  return [...pairs].map((p) => p.split(',').map(Number) as [number, number]);
}

describe('pathTables', () => {
  it('gives each muscle its schema path as a run of source points, with kinds and bodies', () => {
    let next = 0;
    model.muscles.forEach((m, k) => {
      expect(tables.first[k]).toBe(next);
      expect(tables.capacity[k]).toBe(m.path.length);
      m.path.forEach((p, i) => {
        const s = next + i;
        expect(tables.kind[s]).toBe(
          p.type === 'fixed' ? FIXED : p.type === 'conditional' ? CONDITIONAL : MOVING,
        );
        expect(tables.body[s]).toBe(bodies.indexOf(p.body));
        expect(tables.movingIndex[s]! >= 0).toBe(p.type === 'moving');
        if (p.type !== 'moving')
          expect(Array.from(tables.fixedLocal.subarray(3 * s, 3 * s + 3))).toEqual(p.location);
      });
      next += m.path.length;
    });
    expect(tables.nSlots).toBe(next);
    tables.movingPoint.forEach((s, j) => {
      expect(tables.movingIndex[s]).toBe(j);
    });
    expect(tables.movingFunctions.size).toBe(3 * tables.movingPoint.length);
  });

  it('holds the rest length of every pair of still points in one body, and NaN for the others', () => {
    let rigid = 0;
    model.muscles.forEach((m, k) => {
      const start = tables.first[k]!;
      m.path.forEach((b, j) => {
        for (let i = 0; i < j; i++) {
          const a = m.path[i]!;
          const rest = tables.restLength[tables.restFirst[start + j]! + j - 1 - i]!;
          if (a.type === 'moving' || b.type === 'moving' || a.body !== b.body) {
            expect(rest, `${a.name} ${b.name}`).toBeNaN();
            continue;
          }
          const [dx, dy, dz] = [0, 1, 2].map((c) => b.location[c]! - a.location[c]!) as [
            number,
            number,
            number,
          ];
          expect(rest, `${a.name} ${b.name}`).toBe(Math.sqrt(dx * dx + dy * dy + dz * dz));
          rigid++;
        }
      });
    });
    expect(rigid).toBeGreaterThan(100);
  });

  it('marks placeable exactly the points that can end a segment with a moving end or on two bodies', () => {
    let placeable = 0;
    model.muscles.forEach((m, k) => {
      const expected = new Set<number>();
      for (const [i, j] of possibleNeighbours(m.path)) {
        const [a, b] = [m.path[i]!, m.path[j]!];
        if (a.type === 'moving' || b.type === 'moving' || a.body !== b.body) expected.add(i).add(j);
      }
      m.path.forEach((p, i) => {
        expect(tables.placeable[tables.first[k]! + i], p.name).toBe(expected.has(i) ? 1 : 0);
      });
      placeable += expected.size;
    });
    // The lean pass leaves the others out of ground altogether.
    expect(placeable).toBeLessThan(tables.nSlots * 0.8);
  });

  it('refuses bodies and coordinates it was not told about', () => {
    expect(() => pathTables(model, bodies.slice(1), coordinates)).toThrow(/not in bodyOrder/);
    expect(() => pathTables(model, bodies, ['hip_flexion_r'])).toThrow(/not in coordinateOrder/);
  });
});
