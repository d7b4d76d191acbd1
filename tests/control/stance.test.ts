// Standing with the pelvis free, muscles only: the pose controller's stance keeps the body on its feet, takes
// a squat, survives pushes at the pelvis, says when a lift cannot be had, and on subtalar feet (which can roll
// the body over one foot) stands on one leg.
import { describe, expect, it } from 'vitest';
import { solverIterationsFor } from '../../src/control/balance.ts';
import { PoseController } from '../../src/control/poseController.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const DEG = Math.PI / 180;

interface Trace {
  readonly start: Float64Array;
  /** Lowest COM height over the run as a fraction of the start's, largest horizontal COM distance from the start. */
  lowest: number;
  farthest: number;
  /** Horizontal COM distance from the start at the end. */
  final: number;
}

async function stand(
  preset: 'seed' | 'opensim',
  seconds: number,
  setup: (c: PoseController, sim: Simulation) => void,
  each?: (c: PoseController, sim: Simulation) => void,
  subtalar = false,
): Promise<Trace> {
  const sim = await Simulation.create(model, {
    preset,
    pelvis: 'free',
    subtalar,
    solverIterations: solverIterationsFor('stance', subtalar),
  });
  try {
    const c = new PoseController(model, sim, { balance: 'stance' });
    setup(c, sim);
    const com = new Float64Array(6);
    const start = Float64Array.from(sim.centreOfMass(com));
    const trace: Trace = { start, lowest: 1, farthest: 0, final: 0 };
    for (let i = 0; i < Math.round(seconds / sim.dt); i++) {
      c.step(1);
      each?.(c, sim);
      sim.centreOfMass(com);
      trace.lowest = Math.min(trace.lowest, com[1]! / start[1]!);
      trace.final = Math.hypot(com[0]! - start[0]!, com[2]! - start[2]!);
      trace.farthest = Math.max(trace.farthest, trace.final);
    }
    return trace;
  } finally {
    sim.free();
  }
}

describe('PoseController standing (pelvis free)', () => {
  it('stands 10 s in place from the standing start: the COM within 1.5 cm, hardly lower', async () => {
    const t = await stand('seed', 10, () => {});
    // Measured: 0.76 cm farthest, 0.3% lower.
    expect(t.farthest).toBeLessThan(0.015);
    expect(t.lowest).toBeGreaterThan(0.99);
  });

  it('squats (hips 45 deg, knees -60 deg) in the opensim preset: the targets within 2 deg over the last second', async () => {
    const targets = {
      hip_flexion_r: 45 * DEG,
      hip_flexion_l: 45 * DEG,
      knee_angle_r: -60 * DEG,
      knee_angle_l: -60 * DEG,
    };
    let worst = 0;
    const t = await stand(
      'opensim',
      4,
      (c) => c.setTargets(targets),
      (_, sim) => {
        if (sim.time < 3) return;
        for (const [name, want] of Object.entries(targets))
          worst = Math.max(worst, Math.abs(sim.coordinate(name) - want));
      },
    );
    expect(worst).toBeLessThan(2 * DEG);
    // A squat lowers the COM (by about 9 cm: measured) but it stays over the feet.
    expect(t.lowest).toBeGreaterThan(0.8);
    expect(t.final).toBeLessThan(0.03);
  });

  for (const [name, force] of [
    ['backward', [-150, 0, 0]],
    ['to the left', [0, 0, -150]],
  ] as const) {
    it(`survives a 150 N x 0.1 s push ${name} at the pelvis, the COM back within 2 cm 3 s later`, async () => {
      const t = await stand(
        'seed',
        3.5,
        () => {},
        (_, sim) => {
          if (sim.steps === 250) sim.push('pelvis', force, 0.1);
        },
      );
      expect(t.lowest).toBeGreaterThan(0.95);
      // The push moved the COM (measured 1.8-2.4 cm) and the controller brought it back.
      expect(t.farthest).toBeGreaterThan(0.008);
      expect(t.final).toBeLessThan(0.02);
    });
  }

  it('says when targets on both feet cannot be reached (both hips adducted), and not while a squat settles', async () => {
    // Both legs drawn in by 12 deg: with the soles where they stand, the loop through the pelvis cannot close.
    const inward = { hip_adduction_r: 12 * DEG, hip_adduction_l: 12 * DEG };
    const seen: (string | null)[] = [];
    const t = await stand(
      'seed',
      5,
      (c) => c.setTargets(inward),
      (c) => {
        if (seen.at(-1) !== c.stance!.problem) seen.push(c.stance!.problem);
      },
    );
    // Measured: 11.9 deg off after 4 s, standing (the COM 0.3% lower at most).
    expect(seen.at(-1)).toMatch(
      /^standing on both feet, hip_adduction_r, hip_adduction_l cannot reach their targets \(11\.\d deg off after 4 s\): .* needs a step/,
    );
    expect(t.lowest).toBeGreaterThan(0.99);
    const squat = {
      hip_flexion_r: 45 * DEG,
      hip_flexion_l: 45 * DEG,
      knee_angle_r: -60 * DEG,
      knee_angle_l: -60 * DEG,
    };
    let said: string | null = null;
    await stand(
      'seed',
      5,
      (c) => c.setTargets(squat),
      (c) => {
        said ??= c.stance!.problem;
      },
    );
    expect(said).toBeNull();
  });

  it('plans a lift: the right leg waits while the COM goes over the left foot, and says so when it cannot', async () => {
    let waited = true;
    let problem: string | null = null;
    await stand(
      'seed',
      3.2,
      (c) => c.setTargets({ hip_flexion_r: 45 * DEG, knee_angle_r: -60 * DEG }),
      (c, sim) => {
        expect(c.stance!.support).toBe('left');
        if (!c.stance!.overSupport && sim.coordinate('hip_flexion_r') > 10 * DEG) waited = false;
        problem = c.stance!.problem;
      },
    );
    expect(waited).toBe(true);
    expect(problem).toMatch(/cannot bring the centre of mass over the left foot/);
  });

  for (const preset of ['seed', 'opensim'] as const) {
    it(`stands on the left leg on subtalar feet (${preset}): right hip 45 deg, knee -60 deg, 10 s, no fall`, async () => {
      const targets = { hip_flexion_r: 45 * DEG, knee_angle_r: -60 * DEG };
      let lifted = Number.NaN;
      let worst = 0;
      let problem: string | null = 'not run';
      const t = await stand(
        preset,
        10,
        (c) => c.setTargets(targets),
        (c, sim) => {
          if (Number.isNaN(lifted) && c.stance!.overSupport) lifted = sim.time;
          if (sim.time > 9) {
            for (const [name, want] of Object.entries(targets))
              worst = Math.max(worst, Math.abs(sim.coordinate(name) - want));
          }
          problem = c.stance!.problem;
        },
        true,
      );
      // Measured: the lift at 3.94 s (seed) and 3.53 s (opensim), the targets within 0.49 and 0.34 deg.
      expect(lifted).toBeGreaterThan(3);
      expect(lifted).toBeLessThan(5);
      expect(t.lowest).toBeGreaterThan(0.8);
      expect(worst).toBeLessThan(1 * DEG);
      expect(problem).toBeNull();
    });
  }

  it('stands on the left leg on subtalar feet with the targets set after 1 s of quiet standing (seed)', async () => {
    const targets = { hip_flexion_r: 45 * DEG, knee_angle_r: -60 * DEG };
    let lifted = Number.NaN;
    let worst = 0;
    let problem: string | null = 'not run';
    const t = await stand(
      'seed',
      8,
      () => {},
      (c, sim) => {
        if (sim.steps === 500) c.setTargets(targets);
        if (Number.isNaN(lifted) && c.stance!.support === 'left' && c.stance!.overSupport) lifted = sim.time;
        if (sim.time > 7) {
          for (const [name, want] of Object.entries(targets))
            worst = Math.max(worst, Math.abs(sim.coordinate(name) - want));
        }
        problem = c.stance!.problem;
      },
      true,
    );
    // Measured: the lift at 4.51 s (3.51 s after the targets), the targets within 0.72 deg over the last second.
    expect(lifted).toBeGreaterThan(4);
    expect(lifted).toBeLessThan(5.5);
    expect(t.lowest).toBeGreaterThan(0.8);
    expect(worst).toBeLessThan(1 * DEG);
    expect(problem).toBeNull();
  });
});
