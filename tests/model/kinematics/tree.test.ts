import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { coordinateVector, couplingVector, kinematicTree } from '../../../src/model/kinematics/tree.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import type { AnyModel } from '../../../src/model/schema.ts';

// The synthetic model of scripts/reference/geometry_models.py: q_c1 = 1.5 * 2 * (0.4 q_pin^2 + 0.8 q_pin - 0.1),
// q_c2 = -0.6 q_c1 + 0.2.
const file = fileURLToPath(new URL('../../fixtures/opensim/geometry_synthetic.osim', import.meta.url));
const model = parseOsim(readFileSync(file, 'utf8'), file);

describe('kinematicTree couplers', () => {
  it('sets dependent coordinates from their couplers, a chained one after the one it follows', () => {
    const reversed: AnyModel = { ...model, constraints: [...model.constraints!].reverse() };
    for (const m of [model, reversed]) {
      const tree = kinematicTree(m);
      expect(tree.couplers.map((c) => c.name)).toEqual(['pin_to_c1', 'c1_to_c2']);
      const q = coordinateVector(tree, { q_pin: 0.5, q_c1: 9 });
      const c1 = tree.coordinateIndex.get('q_c1')!;
      const c2 = tree.coordinateIndex.get('q_c2')!;
      expect(q[c1]).toBeCloseTo(1.5 * 2 * (0.4 * 0.25 + 0.8 * 0.5 - 0.1), 15);
      expect(q[c2]).toBeCloseTo(-0.6 * q[c1]! + 0.2, 15);
      expect(Array.from(tree.dependent).filter(Boolean)).toHaveLength(2);
    }
  });

  it("gives the coupling vector: 1 at the coordinate, the chain rule's products at those coupled to it", () => {
    const tree = kinematicTree(model);
    const pin = tree.coordinateIndex.get('q_pin')!;
    const q = coordinateVector(tree, { q_pin: 0.5 });
    const k = couplingVector(tree, q, pin);
    const slope = 1.5 * 2 * (0.8 * 0.5 + 0.8);
    expect(k[pin]).toBe(1);
    expect(k[tree.coordinateIndex.get('q_c1')!]).toBeCloseTo(slope, 14);
    expect(k[tree.coordinateIndex.get('q_c2')!]).toBeCloseTo(-0.6 * slope, 14);
    expect(Array.from(k).filter((x) => x !== 0)).toHaveLength(3);
  });

  it('refuses couplers that form a loop', () => {
    const loop: AnyModel = {
      ...model,
      constraints: [
        ...model.constraints!,
        {
          name: 'back',
          independent: 'q_c2',
          dependent: 'q_pin',
          function: { type: 'linear', coefficients: [1, 0] },
          scaleFactor: 1,
        },
      ],
    };
    expect(() => kinematicTree(loop)).toThrow('couplers pin_to_c1, c1_to_c2, back form a loop');
  });
});
