import { describe, expect, it } from 'vitest';
import {
  allocateFrame,
  BODY_STRIDE,
  type FromWorker,
  fitsLayout,
  M_ACTIVATION,
  M_EXCITATION,
  M_POINT_COUNT,
  MUSCLE_STRIDE,
  postToPage,
  postToWorker,
  type RunSpec,
  type SimLayout,
  type ToWorker,
  transferablesOf,
} from '../../src/host/protocol.ts';
import { FRAME_POOL, MAX_CATCH_UP, SimHost } from '../../src/host/workerHost.ts';
import { Simulation } from '../../src/sim/simulation.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const config = { pelvis: 'fixed', preset: 'seed', activationDynamics: true } as const;

/** A host with a hand-driven wall clock and every message it posted. */
function harness() {
  const sent: FromWorker[] = [];
  const clock = { now: 0 };
  const host = new SimHost({
    post: (m) => sent.push(m),
    now: () => clock.now,
    createSimulation: (mdl, options) => Simulation.create(mdl, options),
  });
  const frames = () => sent.filter((m): m is Extract<FromWorker, { type: 'frame' }> => m.type === 'frame');
  const layout = () => {
    const ready = sent.filter((m): m is Extract<FromWorker, { type: 'ready' }> => m.type === 'ready');
    return ready[ready.length - 1]!.layout;
  };
  return { host, sent, clock, frames, layout };
}

const init = (run: RunSpec, paused = false): ToWorker => ({ type: 'init', model, run, paused, speed: 1 });

describe('frame buffers', () => {
  const layout: SimLayout = {
    dt: 0.002,
    config,
    bodies: [
      { name: 'a', shapes: [] },
      { name: 'b', shapes: [] },
    ],
    muscles: ['m1', 'm2', 'm3'],
    pointFirst: [0, 2, 5],
    pointCapacity: [2, 3, 4],
    coordinates: ['q1'],
    groundHeight: null,
  };

  it('are sized from the layout', () => {
    const f = allocateFrame(layout);
    expect(f.bodies.length).toBe(2 * BODY_STRIDE);
    expect(f.points.length).toBe(3 * 9);
    expect(f.muscles.length).toBe(3 * MUSCLE_STRIDE);
    expect(f.coordinates.length).toBe(1);
    expect(fitsLayout(f, layout)).toBe(true);
    expect(fitsLayout(f, { ...layout, muscles: ['m1'] })).toBe(false);
  });

  it('travel as transferables: the sender loses them, the receiver gets the values', () => {
    const f = allocateFrame(layout);
    f.points[4] = 1.5;
    f.coordinates[0] = Math.PI;
    const message: FromWorker = { type: 'frame', step: 3, time: 0.006, paused: false, frame: f };
    expect(transferablesOf(message)).toHaveLength(4);
    expect(transferablesOf({ type: 'pause', paused: true })).toEqual([]);
    let received: unknown;
    postToPage({ postMessage: (m, transfer) => (received = structuredClone(m, { transfer })) }, message);
    expect(f.points.length).toBe(0);
    const back = received as Extract<FromWorker, { type: 'frame' }>;
    expect(back.frame.points[4]).toBe(1.5);
    expect(back.frame.coordinates[0]).toBe(Math.PI);
    // And back to the worker for reuse.
    let returned: unknown;
    postToWorker(
      { postMessage: (m, transfer) => (returned = structuredClone(m, { transfer })) },
      { type: 'release', frame: back.frame },
    );
    expect(back.frame.bodies.length).toBe(0);
    expect((returned as Extract<ToWorker, { type: 'release' }>).frame.points[4]).toBe(1.5);
  });
});

describe('SimHost', () => {
  it('answers init with the layout and a frame at t = 0', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: { semimem_r: 0.5 }, stopAt: null }));
    expect(h.sent[0]!.type).toBe('ready');
    const layout = h.layout();
    expect(layout.muscles).toEqual(model.muscles.map((m) => m.name));
    expect(layout.coordinates).toContain('knee_angle_r');
    expect(layout.bodies.map((b) => b.name)).toContain('tibia_r');
    expect(layout.bodies.every((b) => b.shapes.length > 0)).toBe(true);
    expect(layout.groundHeight).toBeNull();
    const [f] = h.frames();
    expect(f!.step).toBe(0);
    expect(f!.time).toBe(0);
    const m = layout.muscles.indexOf('semimem_r');
    expect(f!.frame.muscles[MUSCLE_STRIDE * m + M_EXCITATION]).toBe(0.5);
    expect(f!.frame.muscles[MUSCLE_STRIDE * m + M_ACTIVATION]).toBe(0.5);
    for (let i = 0; i < layout.muscles.length; i++) {
      const n = f!.frame.muscles[MUSCLE_STRIDE * i + M_POINT_COUNT]!;
      expect(n).toBeGreaterThanOrEqual(2);
      expect(n).toBeLessThanOrEqual(layout.pointCapacity[i]!);
    }
  });

  it('steps against the wall clock up to the catch-up limit', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: {}, stopAt: null }));
    const dt = h.layout().dt;
    h.host.tick();
    h.clock.now = 10 * dt;
    h.host.tick();
    expect(h.frames().at(-1)!.step).toBe(10);
    h.clock.now = 10;
    h.host.tick();
    expect(h.frames().at(-1)!.step).toBe(10 + Math.floor(MAX_CATCH_UP / dt + 1e-9));
  });

  it('sends nothing while the page holds every buffer set (back-pressure), then resumes', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: {}, stopAt: null }));
    const dt = h.layout().dt;
    h.host.tick();
    for (let k = 1; k <= 5; k++) {
      h.clock.now = 10 * dt * k;
      h.host.tick();
    }
    expect(h.frames()).toHaveLength(FRAME_POOL);
    const held = h.frames()[0]!;
    await h.host.receive({ type: 'release', frame: held.frame });
    expect(h.frames()).toHaveLength(FRAME_POOL + 1);
    // The new frame is the latest state, not a stale one.
    expect(h.frames().at(-1)!.step).toBe(50);
  });

  it('runs exactly stopAt steps, then pauses', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: { sar_r: 1 }, stopAt: 37 }));
    let held = h.frames()[0]!;
    h.host.tick();
    for (let k = 1; k < 20; k++) {
      h.clock.now = 0.01 * k;
      await h.host.receive({ type: 'release', frame: held.frame });
      h.host.tick();
      held = h.frames().at(-1)!;
    }
    const last = h.frames().at(-1)!;
    expect(last.step).toBe(37);
    expect(last.paused).toBe(true);
    expect(h.host.running).toBe(false);
  });

  it('gives the same coordinates as a Simulation stepped directly (determinism)', async () => {
    const excitations = { semimem_r: 1, bifemsh_r: 0.7 };
    const h = harness();
    await h.host.receive(init({ config, excitations, stopAt: null }, true));
    await h.host.receive({ type: 'release', frame: h.frames()[0]!.frame });
    await h.host.receive({ type: 'step', count: 60 });
    const f = h.frames().at(-1)!;
    expect(f.step).toBe(60);
    const direct = await Simulation.create(model, { ...config, excitations });
    direct.step(60);
    expect(Array.from(f.frame.coordinates)).toEqual(Array.from(direct.coordinates()));
    direct.free();
  });

  it('applies new excitations at the next step and restarts from t = 0', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: {}, stopAt: null }, true));
    const muscles = h.layout().muscles;
    const m = muscles.indexOf('tib_ant_r');
    const rest = h.frames()[0]!.frame.muscles[MUSCLE_STRIDE * m + M_ACTIVATION]!;
    await h.host.receive({ type: 'release', frame: h.frames()[0]!.frame });
    await h.host.receive({ type: 'setExcitations', excitations: { tib_ant_r: 0.9 } });
    const before = h.frames().at(-1)!;
    expect(before.step).toBe(0);
    expect(before.frame.muscles[MUSCLE_STRIDE * m + M_EXCITATION]).toBeCloseTo(0.9, 6);
    // Not yet stepped: activation is still at rest (the model's minimum activation).
    expect(before.frame.muscles[MUSCLE_STRIDE * m + M_ACTIVATION]).toBe(rest);
    await h.host.receive({ type: 'release', frame: before.frame });
    await h.host.receive({ type: 'step', count: 5 });
    expect(h.frames().at(-1)!.frame.muscles[MUSCLE_STRIDE * m + M_ACTIVATION]).toBeGreaterThan(rest);
    await h.host.receive({
      type: 'restart',
      run: { config: { ...config, pelvis: 'free' }, excitations: {}, stopAt: null },
    });
    expect(h.layout().groundHeight).toEqual(expect.any(Number));
    expect(h.frames().at(-1)!.step).toBe(0);
  });

  it('reports a failure once, as an error message, and stops', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: {}, stopAt: null }));
    await h.host.receive({ type: 'setExcitations', excitations: { no_such_muscle: 1 } });
    const errors = h.sent.filter((m) => m.type === 'error');
    expect(errors).toHaveLength(1);
    expect((errors[0] as Extract<FromWorker, { type: 'error' }>).message).toContain('no_such_muscle');
    const count = h.sent.length;
    await h.host.receive({ type: 'step', count: 1 });
    h.clock.now = 1;
    h.host.tick();
    expect(h.sent.length).toBe(count);
  });

  it('rejects a message it does not know (the never check)', async () => {
    const h = harness();
    await h.host.receive({ type: 'bogus' } as unknown as ToWorker);
    expect(h.sent).toEqual([
      expect.objectContaining({ type: 'error', message: expect.stringContaining('bogus') }),
    ]);
  });

  it('drives the excitations by the pose controller towards the targets, and lets go when it is off', async () => {
    const h = harness();
    // Knee 60 deg (one of the page's pose presets): 1.5 s at the 2 ms step.
    await h.host.receive(init({ config, excitations: {}, stopAt: null, targets: {} }, true));
    expect(h.host.poseControlled).toBe(true);
    await h.host.receive({ type: 'setTargets', targets: { knee_angle_r: -1.0472 } });
    const knee = h.layout().coordinates.indexOf('knee_angle_r');
    const steps = Math.round(1.5 / h.layout().dt);
    await h.host.receive({ type: 'release', frame: h.frames()[0]!.frame });
    await h.host.receive({ type: 'step', count: steps });
    const reached = h.frames().at(-1)!;
    expect(reached.step).toBe(steps);
    expect(Math.abs(reached.frame.coordinates[knee]! * (180 / Math.PI) + 60)).toBeLessThan(3);
    // The controller's excitations travel in the frame: some knee flexor is on, most muscles near their minimum.
    const muscles = h.layout().muscles;
    const excitation = (name: string) =>
      reached.frame.muscles[MUSCLE_STRIDE * muscles.indexOf(name) + M_EXCITATION]!;
    expect(
      Math.max(...['semimem_r', 'semiten_r', 'bifemlh_r', 'bifemsh_r', 'med_gas_r'].map(excitation)),
    ).toBeGreaterThan(0.02);
    await h.host.receive({ type: 'release', frame: reached.frame });
    await h.host.receive({ type: 'poseControl', enabled: false });
    expect(h.host.poseControlled).toBe(false);
    await h.host.receive({ type: 'setExcitations', excitations: { tib_ant_r: 0.4 } });
    await h.host.receive({ type: 'step', count: 10 });
    const after = h.frames().at(-1)!;
    expect(after.frame.muscles[MUSCLE_STRIDE * muscles.indexOf('tib_ant_r') + M_EXCITATION]).toBeCloseTo(
      0.4,
      6,
    );
    expect(after.frame.muscles[MUSCLE_STRIDE * muscles.indexOf('semimem_r') + M_EXCITATION]).toBe(0);
  });

  it('keeps pose control off with the free pelvis, and through a restart keeps the run it is given', async () => {
    const h = harness();
    await h.host.receive(
      init({ config: { ...config, pelvis: 'free' }, excitations: {}, stopAt: null, targets: {} }, true),
    );
    expect(h.host.poseControlled).toBe(false);
    await h.host.receive({
      type: 'restart',
      run: { config, excitations: {}, stopAt: null, targets: { hip_flexion_r: 0.5 } },
    });
    expect(h.host.poseControlled).toBe(true);
    await h.host.receive({ type: 'restart', run: { config, excitations: {}, stopAt: null } });
    expect(h.host.poseControlled).toBe(false);
    expect(h.sent.some((m) => m.type === 'error')).toBe(false);
  });
});
