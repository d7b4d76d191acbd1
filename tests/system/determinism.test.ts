// Same model, options and excitation schedule: bit-identical state after N steps (the Node side of the
// Node/Chromium determinism requirement; the browser side is checked by a later issue).
import { describe, expect, it, vi } from 'vitest';
import { PoseController } from '../../src/control/poseController.ts';
import { Simulation, type SimulationOptions } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const FIRST = { semimem_r: 0.6, semiten_r: 0.6, bifemlh_r: 0.6, rect_fem_l: 0.8, glut_max1_r: 1 };

async function runSchedule(
  options: SimulationOptions,
  first: Record<string, number> = FIRST,
): Promise<{ hash: string; q: Float64Array }> {
  const model = loadRepoModel();
  const sim = await Simulation.create(model, options);
  // A schedule that switches excitations at fixed step counts.
  sim.setExcitations(first);
  sim.step(150);
  sim.setExcitations({ vas_int_r: 0.9, tib_ant_l: 1, soleus_r: 0.4, ercspn_r: 0.7 }, 0.05);
  sim.step(150);
  const out = { hash: sim.stateHash(), q: sim.coordinates() };
  sim.free();
  return out;
}

describe('determinism', () => {
  for (const pelvis of ['fixed', 'free'] as const) {
    it(`gives bit-identical states for the same schedule (${pelvis})`, async () => {
      const a = await runSchedule({ pelvis });
      const b = await runSchedule({ pelvis });
      expect(a.hash).toBe(b.hash);
      expect(Array.from(a.q)).toEqual(Array.from(b.q));
      // The hash sees the state: one excitation changed by 0.001 for the first 150 steps, another hash.
      const c = await runSchedule({ pelvis }, { ...FIRST, semimem_r: 0.601 });
      expect(c.hash).not.toBe(a.hash);
      expect(Array.from(c.q)).not.toEqual(Array.from(a.q));
    });
  }

  it('reset() starts the same run over, bit for bit', async () => {
    const model = loadRepoModel();
    const sim = await Simulation.create(model, { excitations: { sar_r: 0.5, grac_r: 0.5 } });
    sim.step(200);
    const first = sim.stateHash();
    sim.setExcitations({ tib_ant_r: 1 });
    sim.step(50);
    // reset() equilibrates the fibers at the excitations set now: put back the first run's.
    sim.setExcitations({ sar_r: 0.5, grac_r: 0.5 }, 0);
    sim.reset();
    expect(sim.time).toBe(0);
    sim.step(200);
    expect(sim.stateHash()).toBe(first);
    sim.free();
  });

  it('reads no clock unless given one; a given clock times the two halves of each step', async () => {
    const model = loadRepoModel();
    // Rapier's WASM reads performance.now for its own profiling counters (36 reads a step here; they do not feed
    // its state). Ours would add 5 a step: the count without a clock equals the count with a clock of our own.
    const now = vi.spyOn(performance, 'now');
    const date = vi.spyOn(Date, 'now');
    try {
      const plain = await Simulation.create(model, { excitations: { sar_r: 0.5 } });
      now.mockClear();
      plain.step(20);
      const rapierReads = now.mock.calls.length;
      expect(date).not.toHaveBeenCalled();
      expect(plain.timings).toEqual({ steps: 20, physicsSeconds: 0, rapierSeconds: 0, muscleSeconds: 0 });
      const hash = plain.stateHash();
      plain.free();
      // A clock that advances 1 ms a read: 5 reads a step, the muscles' half between the 2nd and 3rd, Rapier's
      // step between the 4th and 5th.
      let ms = 0;
      const timed = await Simulation.create(model, { excitations: { sar_r: 0.5 }, clock: () => ms++ });
      now.mockClear();
      timed.step(20);
      expect(now.mock.calls.length).toBe(rapierReads);
      expect(ms).toBe(100);
      expect(timed.timings.steps).toBe(20);
      expect(timed.timings.muscleSeconds).toBeCloseTo(0.02, 12);
      expect(timed.timings.physicsSeconds).toBeCloseTo(0.06, 12);
      expect(timed.timings.rapierSeconds).toBeCloseTo(0.02, 12);
      // Timing does not touch the state.
      expect(timed.stateHash()).toBe(hash);
      timed.free();
    } finally {
      now.mockRestore();
      date.mockRestore();
    }
  });

  it('a standing run with a push (pose controller, pelvis free) gives bit-identical states; the push shows in them', async () => {
    const model = loadRepoModel();
    const standing = async (force: readonly [number, number, number]) => {
      const sim = await Simulation.create(model, { pelvis: 'free', preset: 'opensim' });
      const c = new PoseController(model, sim);
      c.setTargets({ knee_angle_r: -0.3 });
      c.step(100);
      sim.push('pelvis', force, 0.1);
      c.step(200);
      const out = { hash: sim.stateHash(), q: sim.coordinates() };
      sim.free();
      return out;
    };
    const a = await standing([150, 0, 0]);
    const b = await standing([150, 0, 0]);
    expect(a.hash).toBe(b.hash);
    expect(Array.from(a.q)).toEqual(Array.from(b.q));
    const c = await standing([150, 0, 1e-3]);
    expect(c.hash).not.toBe(a.hash);
  });
});
