// Same model, options and excitation schedule: bit-identical state after N steps (the Node side of the
// Node/Chromium determinism requirement; the browser side is checked by a later issue).
import { describe, expect, it } from 'vitest';
import { Simulation, type SimulationOptions } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

async function runSchedule(options: SimulationOptions): Promise<{ hash: string; q: Float64Array }> {
  const model = loadRepoModel();
  const sim = await Simulation.create(model, options);
  // A schedule that switches excitations at fixed step counts.
  sim.setExcitations({ semimem_r: 0.6, semiten_r: 0.6, bifemlh_r: 0.6, rect_fem_l: 0.8, glut_max1_r: 1 });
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
      // The hash sees the state: the excitations moved the body.
      const c = await runSchedule({ pelvis, preset: 'opensim' });
      expect(c.hash).not.toBe(a.hash);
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
});
