// The worker's recording of the run: sampled every RECORDING_INTERVAL of simulated time from t = 0, sent on a
// `recording` request (with the state at the request last), restarted with the run, and the request checked.
import { describe, expect, it } from 'vitest';
import {
  postToPage,
  RECORDING_INTERVAL,
  type Recording,
  type RunSpec,
  transferablesOf,
} from '../../src/host/protocol.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { CONFIG, testHost } from '../helpers/host.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const config = CONFIG;
const run: RunSpec = { config, excitations: { semimem_r: 0.5, bifemsh_r: 0.5 }, stopAt: null };

function harness() {
  const { host, sent, of } = testHost();
  const recordings = () => of('recording');
  const errors = () => of('error');
  return { host, sent, recordings, errors };
}

describe('SimHost recording', () => {
  it('samples every RECORDING_INTERVAL from t = 0 and ends with the state when asked, as a run of its own steps', async () => {
    const h = harness();
    await h.host.receive({ type: 'init', model, run, paused: true, speed: 1 });
    await h.host.receive({ type: 'step', count: 253 });
    await h.host.receive({ type: 'recording', id: 7 });
    const [answer] = h.recordings();
    expect(answer!.id).toBe(7);
    const r = answer!.recording;
    const sim = await Simulation.create(model, { excitations: run.excitations });
    const every = Math.round(RECORDING_INTERVAL / sim.dt);
    expect(every).toBe(5);
    expect(r.interval).toBe(every * sim.dt);
    expect(r.config).toEqual(config);
    expect(r.dropped).toBe(0);
    // t = 0, every 5 steps up to 250, then step 253.
    expect(r.count).toBe(51 + 1);
    expect(r.coordinates).toEqual(sim.coordinateNames);
    expect(r.muscles).toEqual(sim.muscleNames);
    const nq = sim.coordinateNames.length;
    const nm = sim.muscleNames.length;
    const expectSample = (k: number) => {
      expect(r.time[k]).toBe(sim.time);
      expect(Array.from(r.values.subarray(k * nq, (k + 1) * nq))).toEqual(Array.from(sim.coordinates()));
      expect(Array.from(r.speeds.subarray(k * nq, (k + 1) * nq))).toEqual(Array.from(sim.coordinateSpeeds()));
      expect(Array.from(r.activations.subarray(k * nm, (k + 1) * nm))).toEqual(Array.from(sim.activations()));
      expect(Array.from(r.fiberLengths.subarray(k * nm, (k + 1) * nm))).toEqual(
        Array.from(sim.fiberLengths()),
      );
      expect(Array.from(r.forces.subarray(k * nm, (k + 1) * nm))).toEqual(Array.from(sim.forces()));
    };
    expectSample(0);
    for (let k = 1; k <= 50; k++) {
      sim.step(every);
      expectSample(k);
    }
    sim.step(3);
    expectSample(51);
    sim.free();
  });

  it('starts again at t = 0 with a restart; asking twice at the same state adds nothing', async () => {
    const h = harness();
    await h.host.receive({ type: 'init', model, run, paused: true, speed: 1 });
    await h.host.receive({ type: 'step', count: 100 });
    await h.host.receive({ type: 'restart', run: { ...run, stopAt: 0 } });
    await h.host.receive({ type: 'step', count: 10 });
    await h.host.receive({ type: 'recording', id: 1 });
    await h.host.receive({ type: 'recording', id: 2 });
    const [a, b] = h.recordings();
    expect(Array.from(a!.recording.time).map((t) => Number(t.toFixed(9)))).toEqual([0, 0.01, 0.02]);
    expect(Array.from(b!.recording.time)).toEqual(Array.from(a!.recording.time));
  });

  it('travels as transferables', async () => {
    const h = harness();
    await h.host.receive({ type: 'init', model, run, paused: true, speed: 1 });
    await h.host.receive({ type: 'recording', id: 0 });
    const message = h.recordings()[0]!;
    expect(transferablesOf(message)).toHaveLength(6);
    let received: unknown;
    postToPage({ postMessage: (m, transfer) => (received = structuredClone(m, { transfer })) }, message);
    expect(message.recording.values.length).toBe(0);
    const back = (received as { recording: Recording }).recording;
    expect(back.count).toBe(1);
    expect(back.values.length).toBe(back.coordinates.length);
  });

  it('refuses a bad request with the field named, and one before init', async () => {
    const h = harness();
    await h.host.receive({ type: 'recording', id: 0 });
    await h.host.receive({ type: 'init', model, run, paused: true, speed: 1 });
    await h.host.receive({ type: 'recording', id: -1 });
    await h.host.receive({ type: 'recording', id: 1.5 });
    await h.host.receive({ type: 'recording' });
    await h.host.receive({ type: 'recording', id: 1, extra: true });
    expect(h.errors().map((e) => e.message)).toEqual([
      'recording: the simulation is not built yet (send init first)',
      `recording.id: -1 is not a request id (a whole number in 0..${Number.MAX_SAFE_INTEGER})`,
      `recording.id: 1.5 is not a request id (a whole number in 0..${Number.MAX_SAFE_INTEGER})`,
      'recording.id: missing',
      'recording.extra: unknown field (expected id)',
    ]);
    expect(h.errors().every((e) => !e.fatal)).toBe(true);
    expect(h.recordings()).toHaveLength(0);
  });
});
