// Robustness: random excitations for all 92 muscles (all at 1 and all at 0 among them), switched at random
// times, in both modes. Every step: nothing NaN or infinite, no body faster than 50 m/s, no joint apart by
// 5 mm or more, every joint coordinate within its limits + 5 deg.
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const MAX_SPEED = 50;
const MAX_SEPARATION = 0.005;
const LIMIT_SLACK = (5 * Math.PI) / 180;
// A modest number of runs keeps the suite quick; ROBUSTNESS_RUNS=100 (and ROBUSTNESS_SEED) for a deep check.
const RUNS = Number(process.env.ROBUSTNESS_RUNS ?? 4);
const SEED = process.env.ROBUSTNESS_SEED === undefined ? undefined : Number(process.env.ROBUSTNESS_SEED);

describe('robustness', () => {
  const model = loadRepoModel();
  const n = model.muscles.length;
  const excitationSet = fc.oneof(
    fc.constant(new Array<number>(n).fill(1)),
    fc.constant(new Array<number>(n).fill(0)),
    fc.array(fc.double({ min: 0, max: 1, noNaN: true }), { minLength: n, maxLength: n }),
    // A few muscles strongly on, the rest off: the lopsided cases.
    fc
      .uniqueArray(fc.integer({ min: 0, max: n - 1 }), { minLength: 1, maxLength: 12 })
      .map((on) => Array.from({ length: n }, (_, i) => (on.includes(i) ? 1 : 0))),
  );
  const schedule = fc.array(fc.record({ steps: fc.integer({ min: 20, max: 300 }), u: excitationSet }), {
    minLength: 1,
    maxLength: 3,
  });

  for (const pelvis of ['fixed', 'free'] as const) {
    it(`stays finite, slow, jointed and within limits under random excitations (${pelvis})`, async () => {
      await fc.assert(
        fc.asyncProperty(schedule, fc.constantFrom('seed', 'opensim' as const), async (segments, preset) => {
          const sim = await Simulation.create(model, { pelvis, preset: preset as 'seed' | 'opensim' });
          const limits = sim.spec.joints.flatMap((j) =>
            j.coordinates.map((c, k) => ({ index: sim.coordinateNames.indexOf(c), range: j.ranges[k]! })),
          );
          const q = new Float64Array(sim.coordinateNames.length);
          try {
            for (const seg of segments) {
              seg.u.forEach((u, m) => {
                sim.setExcitation(sim.muscleNames[m]!, u);
              });
              for (let s = 0; s < seg.steps; s++) {
                sim.step(1);
                sim.coordinates(q);
                for (const x of q) expect(Number.isFinite(x)).toBe(true);
                const v = sim.bodyVelocities();
                for (let b = 0; b < sim.bodyNames.length; b++) {
                  expect(Math.hypot(v[6 * b]!, v[6 * b + 1]!, v[6 * b + 2]!)).toBeLessThan(MAX_SPEED);
                }
                for (const d of sim.jointSeparations()) expect(d).toBeLessThan(MAX_SEPARATION);
                for (const { index, range } of limits) {
                  expect(q[index]!).toBeGreaterThan(range[0] - LIMIT_SLACK);
                  expect(q[index]!).toBeLessThan(range[1] + LIMIT_SLACK);
                }
                for (const f of sim.forces()) expect(Number.isFinite(f)).toBe(true);
              }
            }
          } finally {
            sim.free();
          }
        }),
        { numRuns: RUNS, seed: SEED ?? (pelvis === 'fixed' ? 2392 : 92), endOnFailure: true },
      );
    }, 240_000);
  }
});
