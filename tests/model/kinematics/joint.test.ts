// The joints' allocation-free writers give the same doubles as the object forms: jointRatesInto as jointRates
// and jointTransformInto as jointTransform, bit for bit, for every joint of gait2354 and subject_walk_scaled
// (pin, custom, walker knee, patellofemoral and free joints) at seeded coordinates, and without a heap object.
import { describe, expect, it } from 'vitest';
import {
  jointRates,
  jointRatesInto,
  jointTransform,
  jointTransformInto,
} from '../../../src/model/kinematics/joint.ts';
import { kinematicTree } from '../../../src/model/kinematics/tree.ts';
import { loadFixtureModel } from '../../helpers/model.ts';

/** A seeded generator (mulberry32), so the coordinates are the same every run. */
function random(seed: number): () => number {
  let a = seed;
  return () => {
    a = (a + 0x6d2b79f5) | 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const trees = ['gait2354_simbody', 'subject_walk_scaled'].map((name) =>
  kinematicTree(loadFixtureModel(name)),
);
const next = random(5);
const states = trees.map((tree) =>
  Array.from({ length: 20 }, () =>
    Float64Array.from(
      tree.joints.flatMap((j) => j.coordinates),
      () => 0,
    ),
  ).map((q) => q.map(() => 2 * (next() - 0.5))),
);

describe('joint writers', () => {
  it('jointRatesInto and jointTransformInto give jointRates and jointTransform bit for bit', () => {
    const out = new Float64Array(14);
    let compared = 0;
    trees.forEach((tree, t) => {
      for (const q of states[t]!) {
        for (const j of tree.joints) {
          const x = jointTransform(j, q);
          jointTransformInto(j, q, out, 2);
          for (let i = 0; i < 9; i++) expect(Object.is(out[2 + i], x.rotation[i])).toBe(true);
          expect([out[11], out[12], out[13]]).toEqual([x.translation.x, x.translation.y, x.translation.z]);
          for (const c of j.coordinates) {
            if (c < 0) continue;
            const r = jointRates(j, q, c);
            jointRatesInto(j, q, c, out, 1);
            const want = [r.angular.x, r.angular.y, r.angular.z, r.linear.x, r.linear.y, r.linear.z];
            for (let i = 0; i < 6; i++) expect(Object.is(out[1 + i], want[i])).toBe(true);
            compared++;
          }
        }
      }
    });
    expect(compared).toBeGreaterThan(500);
  });

  it('write without heap objects (heap growth per round: the boxed doubles of the calls they make)', () => {
    const out = new Float64Array(12);
    const round = () => {
      trees.forEach((tree, t) => {
        const q = states[t]![0]!;
        for (const j of tree.joints) {
          jointTransformInto(j, q, out, 0);
          for (const c of j.coordinates) if (c >= 0) jointRatesInto(j, q, c, out, 0);
        }
      });
    };
    for (let i = 0; i < 3000; i++) round(); // optimized before measuring
    // Heap growth over a burst of rounds in which no collection ran (one that shrank the heap is taken again).
    let bytes = Number.NaN;
    for (let attempt = 0; attempt < 20 && !(bytes >= 0); attempt++) {
      const h0 = process.memoryUsage().heapUsed;
      for (let i = 0; i < 100; i++) round();
      bytes = (process.memoryUsage().heapUsed - h0) / 100;
    }
    expect(bytes).toBeGreaterThanOrEqual(0);
    // 108 calls a round. jointRates and jointTransform (a Mat3 and Vec3s per axis) grew the heap by about
    // 22 kB a round, the writers by about 16.5 kB: what is left is the doubles boxed by the calls V8 does not
    // inline (the joints' ScalarFunctions, libm's cos and sin and their kernels).
    expect(bytes).toBeLessThan(19.5 * 1024);
  });
});
