// The recorder: samples in chunks, the oldest chunk dropped past the capacity, snapshots in fresh arrays.
import { describe, expect, it } from 'vitest';
import { CHUNK, Recorder } from '../../src/host/recorder.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();

describe('Recorder', () => {
  it('keeps the newest samples past its capacity, in whole chunks, and says how many went', async () => {
    const sim = await Simulation.create(model, { excitations: { sar_r: 1 } });
    const rec = new Recorder(sim, 2 * CHUNK);
    for (let k = 0; k < 2 * CHUNK + 3; k++) {
      rec.sample(sim);
      sim.step(1);
    }
    // Two full chunks and a third begun: the first chunk went.
    expect(rec.count).toBe(CHUNK + 3);
    expect(rec.dropped).toBe(CHUNK);
    const r = rec.snapshot();
    expect(r.count).toBe(CHUNK + 3);
    expect(r.dropped).toBe(CHUNK);
    expect(r.time[0]).toBeCloseTo(CHUNK * sim.dt, 12);
    expect(r.time[r.count - 1]).toBeCloseTo((2 * CHUNK + 2) * sim.dt, 12);
    // With the simulation: its state now, one step after the last sample.
    const now = rec.snapshot(sim);
    expect(now.count).toBe(CHUNK + 4);
    expect(now.time[now.count - 1]).toBe(sim.time);
    const nq = sim.coordinateNames.length;
    expect(Array.from(now.values.subarray((now.count - 1) * nq))).toEqual(Array.from(sim.coordinates()));
    // Fresh arrays: a snapshot does not change with the recorder.
    rec.clear();
    expect(rec.count).toBe(0);
    expect(r.count).toBe(CHUNK + 3);
    expect(rec.snapshot().count).toBe(0);
    sim.free();
  });

  it('refuses a capacity that is not a whole number >= 1', async () => {
    const sim = await Simulation.create(model);
    expect(() => new Recorder(sim, 0)).toThrow('Recorder: capacity 0 is not a whole number >= 1');
    sim.free();
  });
});
