// Robustness: random excitations for all 92 muscles (all at 1 and all at 0 among them, and each held for
// 2 s), switched at random times, in both modes. Every step: nothing NaN or infinite, no body faster than
// 50 m/s, no joint apart by 5 mm or more, every joint coordinate within its limits + 5 deg.
// The suite runs 16 cases a mode (the 4 held examples first); ROBUSTNESS_RUNS=100 (and ROBUSTNESS_SEED) runs
// the same property deeper and prints the worst of each quantity over all runs. Last measured on main (0
// failures in 1200 runs a mode: 300 each for the default seed, 7, 11 and 2024): fixed 0.31 mm, 1.03 deg,
// 3.9 m/s; free 3.09 mm, 3.82 deg (lumbar_extension), 9.8 m/s. On subtalar feet (Rapier's 2 x 16 there) the
// default seed and 7 held 300 runs each (4.00 mm at ankle_r, 4.90 deg at hip_flexion_l, 8.3 m/s), while 11 and
// 2024 each found a fall that takes hip_flexion_l past its limit by more than 5 deg (6.0 deg), as at 3 x 16 (6.1,
// 7.0 deg; its separations 2.55 and 1.61 mm where 2 x 16 gave 4.00 and 2.30).
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { loadRepoModel } from '../helpers/model.ts';
import { emptyWorst, mergeWorst, runSchedule, scheduleArbitrary } from './support/robustnessRun.ts';

const MAX_SPEED = 50;
const MAX_SEPARATION = 0.005;
const LIMIT_SLACK = (5 * Math.PI) / 180;
// 16 a mode: about 2 s each on this machine (100 runs take about 10 s).
const DEFAULT_RUNS = 16;
const RUNS = Number(process.env.ROBUSTNESS_RUNS ?? DEFAULT_RUNS);
const SEED = process.env.ROBUSTNESS_SEED === undefined ? undefined : Number(process.env.ROBUSTNESS_SEED);
const DEG = 180 / Math.PI;
/** Steps of the held examples: 2 s, long enough to sit at the joint limits under full co-contraction. */
const HELD_STEPS = 1000;

describe('robustness', () => {
  const model = loadRepoModel();

  for (const { pelvis, subtalar, mode } of [
    { pelvis: 'fixed', subtalar: false, mode: 'fixed' },
    { pelvis: 'free', subtalar: false, mode: 'free' },
    { pelvis: 'free', subtalar: true, mode: 'free, subtalar feet' },
  ] as const) {
    it(`stays finite, slow, jointed and within limits under random excitations (${mode})`, async () => {
      const overall = emptyWorst();
      const n = model.muscles.length;
      const all = (u: number) => new Array<number>(n).fill(u);
      // Besides the random schedules: every muscle at 1 held for 2 s (each preset), at 0 for 2 s, and 1 s of
      // full co-contraction released at once.
      const examples: [{ steps: number; u: number[] }[], 'seed' | 'opensim'][] = [
        [[{ steps: HELD_STEPS, u: all(1) }], 'seed'],
        [[{ steps: HELD_STEPS, u: all(1) }], 'opensim'],
        [[{ steps: HELD_STEPS, u: all(0) }], 'seed'],
        [
          [
            { steps: HELD_STEPS / 2, u: all(1) },
            { steps: HELD_STEPS / 2, u: all(0) },
          ],
          'opensim',
        ],
      ];
      await fc.assert(
        fc.asyncProperty(
          scheduleArbitrary(model.muscles.length),
          fc.constantFrom('seed', 'opensim' as const),
          async (segments, preset) => {
            const w = await runSchedule(
              model,
              { pelvis, subtalar, preset: preset as 'seed' | 'opensim' },
              segments,
            );
            mergeWorst(overall, w);
            expect(w.finite).toBe(true);
            expect(w.speed, `${w.speedBody} at step ${w.steps.speed}`).toBeLessThan(MAX_SPEED);
            expect(w.separation, `${w.separationJoint} at step ${w.steps.separation}`).toBeLessThan(
              MAX_SEPARATION,
            );
            expect(w.limitExcess, `${w.limitCoordinate} at step ${w.steps.limit}`).toBeLessThan(LIMIT_SLACK);
          },
        ),
        { numRuns: RUNS, seed: SEED ?? (pelvis === 'fixed' ? 2392 : 92), endOnFailure: true, examples },
      );
      if (RUNS > DEFAULT_RUNS) {
        process.stdout.write(
          `robustness ${mode}: ${RUNS} runs, worst separation ${(overall.separation * 1000).toFixed(2)} mm ` +
            `(${overall.separationJoint}), worst limit excess ${(overall.limitExcess * DEG).toFixed(2)} deg ` +
            `(${overall.limitCoordinate}), fastest body ${overall.speed.toFixed(2)} m/s (${overall.speedBody})\n`,
        );
      }
    }, 1_200_000);
  }
});
