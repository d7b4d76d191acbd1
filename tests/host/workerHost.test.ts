import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import type { ReachResult } from '../../src/host/cli/reach.ts';
import { knownOf, MAX_STEP_COUNT, SPEED_RANGE, TARGET_RANGE_SLACK } from '../../src/host/messageCheck.ts';
import {
  allocateFrame,
  B_COM,
  B_COP,
  B_SHARES,
  BALANCES,
  BODY_STRIDE,
  type FromWorker,
  fitsLayout,
  M_ACTIVATION,
  M_EXCITATION,
  M_FORCE,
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
import { cliJson } from '../helpers/cli.ts';
import { CONFIG, testHost } from '../helpers/host.ts';
import { loadRepoMillardModel, loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const millard = loadRepoMillardModel();
const config = CONFIG;

/** A host with a hand-driven wall clock and every message it posted. */
function harness() {
  const { host, sent, clock } = testHost();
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
    expect(transferablesOf(message)).toHaveLength(5);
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

  it('runs the muscle model the run asks for: each its own forces, the Millard one from init.millardModel', async () => {
    const forces = async (muscleModel: 'thelen' | 'millard' | 'degroote') => {
      const h = harness();
      const run: RunSpec = {
        config: { ...config, muscleModel },
        excitations: { vas_int_r: 0.5 },
        stopAt: null,
      };
      await h.host.receive({ type: 'init', model, millardModel: millard, run, paused: true, speed: 1 });
      await h.host.receive({ type: 'release', frame: h.frames()[0]!.frame });
      await h.host.receive({ type: 'step', count: 50 });
      expect(h.sent.some((m) => m.type === 'error')).toBe(false);
      expect(h.layout().config.muscleModel).toBe(muscleModel);
      const m = h.layout().muscles.indexOf('vas_int_r');
      return {
        force: h.frames().at(-1)!.frame.muscles[MUSCLE_STRIDE * m + M_FORCE]!,
        hash: h.host.stateHash(),
      };
    };
    const t = await forces('thelen');
    const m = await forces('millard');
    const d = await forces('degroote');
    expect(new Set([t.force, m.force, d.force]).size).toBe(3);
    expect(new Set([t.hash, m.hash, d.hash]).size).toBe(3);
    expect(await forces('millard')).toEqual(m);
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

  it('a restart with a stop step replays to it, even from paused', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: { sar_r: 1 }, stopAt: 20 }, true));
    await h.host.receive({ type: 'restart', run: { config, excitations: { sar_r: 1 }, stopAt: 20 } });
    for (const f of h.frames()) await h.host.receive({ type: 'release', frame: f.frame });
    h.host.tick();
    h.clock.now = 0.05;
    h.host.tick();
    expect(h.frames().at(-1)!.step).toBe(20);
    expect(h.frames().at(-1)!.paused).toBe(true);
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

  it('reports a failed build once, as a fatal error, and stops', async () => {
    const sent: FromWorker[] = [];
    const host = new SimHost({
      post: (m) => sent.push(m),
      now: () => 0,
      createSimulation: () => Promise.reject(new Error('out of WASM memory')),
    });
    await host.receive(init({ config, excitations: {}, stopAt: null }));
    expect(sent).toEqual([
      expect.objectContaining({ type: 'error', fatal: true, message: 'out of WASM memory' }),
    ]);
    await host.receive({ type: 'step', count: 1 });
    await host.receive({ type: 'bogus' });
    host.tick();
    expect(sent).toHaveLength(1);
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

  it('controls a standing body with the pelvis free, and through a restart keeps the run it is given', async () => {
    const h = harness();
    await h.host.receive(
      init({ config: { ...config, pelvis: 'free' }, excitations: {}, stopAt: null, targets: {} }, true),
    );
    expect(h.host.poseControlled).toBe(true);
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

/**
 * A standing frame after 100 steps (0.2 s) against the CLI's `reach` of these targets and flags, pelvis free, at
 * the same step: every coordinate of the layout the same double.
 */
async function expectStandingReach(
  h: ReturnType<typeof harness>,
  frame: { coordinates: Float64Array },
  targets: Readonly<Record<string, number>>,
  flags: readonly string[],
): Promise<void> {
  const args = ['--target', JSON.stringify(targets), '--pelvis', 'free', ...flags];
  const cli = await cliJson<ReachResult>('reach', ...args, '--duration', '0.2', '--sample-dt', '0.2');
  const last = cli.rows.at(-1)!;
  expect(h.layout().coordinates.map((c, i) => [c, frame.coordinates[i]])).toEqual(
    h.layout().coordinates.map((c) => [c, last[cli.columns.indexOf(c)]]),
  );
}

describe('SimHost balance', () => {
  it('stands the body under the balance its run names: the CLI reach --balance doubles at the same step, either balance', async () => {
    for (const balance of BALANCES) {
      const h = harness();
      const standing = { ...config, pelvis: 'free' as const, balance };
      await h.host.receive(init({ config: standing, excitations: {}, stopAt: null, targets: {} }, true));
      await h.host.receive({ type: 'release', frame: h.frames()[0]!.frame });
      await h.host.receive({ type: 'step', count: 100 });
      const frame = h.frames().at(-1)!.frame;
      await expectStandingReach(h, frame, {}, ['--balance', balance]);
      expect(h.sent.some((m) => m.type === 'error')).toBe(false);
    }
  });
});

describe('SimHost feet', () => {
  it('builds the ragdoll on the feet the run asks for: subtalar feet add the talus bodies and subtalar coordinates, a restart on hinge feet takes them away', async () => {
    const h = harness();
    const subtalar = { ...config, pelvis: 'free' as const, feet: 'subtalar' as const };
    const oneLeg = { hip_flexion_r: 0.7854, knee_angle_r: -1.0472 };
    await h.host.receive(init({ config: subtalar, excitations: {}, stopAt: null, targets: oneLeg }, true));
    expect(h.layout().config.feet).toBe('subtalar');
    expect(h.layout().bodies.map((b) => b.name)).toEqual(expect.arrayContaining(['talus_r', 'talus_l']));
    expect(h.layout().coordinates).toEqual(expect.arrayContaining(['subtalar_angle_r', 'subtalar_angle_l']));
    await h.host.receive({ type: 'release', frame: h.frames()[0]!.frame });
    await h.host.receive({ type: 'step', count: 100 });
    const frame = h.frames().at(-1)!.frame;
    expect(frame.coordinates.length).toBe(h.layout().coordinates.length);
    expect(frame.bodies.length).toBe(BODY_STRIDE * h.layout().bodies.length);
    // The same doubles as the CLI's `reach --feet subtalar` at that step, every coordinate.
    await expectStandingReach(h, frame, oneLeg, ['--feet', 'subtalar']);
    await h.host.receive({
      type: 'restart',
      run: { config: { ...subtalar, feet: 'hinge' }, excitations: {}, stopAt: null, targets: {} },
    });
    expect(h.layout().config.feet).toBe('hinge');
    expect(h.layout().bodies.map((b) => b.name)).not.toContain('talus_r');
    expect(h.layout().coordinates).not.toContain('subtalar_angle_r');
    expect(h.sent.some((m) => m.type === 'error')).toBe(false);
    // A talus is pushed on subtalar feet only: the page's push refused on these, a run's too.
    const before = h.host.stateHash();
    await h.host.receive({ type: 'push', body: 'talus_r', force: [0, 0, 100], duration: 0.1 });
    const talusPush = { step: 0, body: 'talus_r', force: [0, 0, 100], duration: 0.1 };
    const hinge = { ...subtalar, feet: 'hinge' as const };
    await h.host.receive({
      type: 'restart',
      run: { config: hinge, excitations: {}, stopAt: null, targets: {}, pushes: [talusPush] },
    });
    expect(h.sent.filter((m) => m.type === 'error').map((m) => m.message)).toEqual([
      'push.body: talus_r is not a body of the ragdoll on hinge feet',
      'restart.run.pushes: talus_r is a body of subtalar feet only, and these feet are hinge',
    ]);
    expect(h.host.stateHash()).toBe(before);
    await h.host.receive({
      type: 'restart',
      run: { config: subtalar, excitations: {}, stopAt: null, targets: {}, pushes: [talusPush] },
    });
    await h.host.receive({ type: 'push', body: 'talus_l', force: [0, 0, 100], duration: 0.1 });
    expect(h.sent.filter((m) => m.type === 'error')).toHaveLength(2);
    expect(h.sent.at(-1)).toEqual({
      type: 'pushed',
      push: { step: 0, body: 'talus_l', force: [0, 0, 100], duration: 0.1 },
    });
  });

  it('builds subtalar feet under the quasi-static stance with the substeps it needs (balance.ts solverIterationsFor): the same doubles as `reach --balance stance --feet subtalar`', async () => {
    const h = harness();
    const stance = {
      ...config,
      pelvis: 'free' as const,
      feet: 'subtalar' as const,
      balance: 'stance' as const,
    };
    const oneLeg = { hip_flexion_r: 0.7854, knee_angle_r: -1.0472 };
    await h.host.receive(init({ config: stance, excitations: {}, stopAt: null, targets: oneLeg }, true));
    await h.host.receive({ type: 'release', frame: h.frames()[0]!.frame });
    await h.host.receive({ type: 'step', count: 100 });
    await expectStandingReach(h, h.frames().at(-1)!.frame, oneLeg, [
      '--feet',
      'subtalar',
      '--balance',
      'stance',
    ]);
    expect(h.sent.some((m) => m.type === 'error')).toBe(false);
  });
});

describe('SimHost pushes', () => {
  const free = { config: { ...config, pelvis: 'free' as const }, excitations: {}, stopAt: null, targets: {} };

  it('applies a push from the page at the current step, says so, and a link holding it replays it bit for bit', async () => {
    const live = harness();
    await live.host.receive(init(free, true));
    await live.host.receive({ type: 'step', count: 100 });
    await live.host.receive({ type: 'push', body: 'pelvis', force: [150, 0, 0], duration: 0.1 });
    const pushed = live.sent.find((m) => m.type === 'pushed');
    expect(pushed).toEqual({
      type: 'pushed',
      push: { step: 100, body: 'pelvis', force: [150, 0, 0], duration: 0.1 },
    });
    await live.host.receive({ type: 'step', count: 200 });
    const replay = harness();
    await replay.host.receive(
      init({ ...free, pushes: [{ step: 100, body: 'pelvis', force: [150, 0, 0], duration: 0.1 }] }, true),
    );
    await replay.host.receive({ type: 'step', count: 300 });
    expect(replay.host.stateHash()).toBe(live.host.stateHash());
    const still = harness();
    await still.host.receive(init(free, true));
    await still.host.receive({ type: 'step', count: 300 });
    expect(still.host.stateHash()).not.toBe(live.host.stateHash());
    // The frames carry the COM and the standing controller's centre of pressure and soles.
    const b = live.frames().at(-1)!.frame.balance;
    expect(b[B_COM + 1]).toBeGreaterThan(0.8);
    expect(Number.isFinite(b[B_COP]!)).toBe(true);
    expect(b[B_SHARES]! + b[B_SHARES + 1]!).toBeCloseTo(1, 6);
  });

  it('refuses a push of the fixed pelvis or of no body, and runs on unchanged', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: {}, stopAt: null }, true));
    const before = h.host.stateHash();
    await h.host.receive({ type: 'push', body: 'pelvis', force: [150, 0, 0], duration: 0.1 });
    await h.host.receive({ type: 'push', body: 'hand', force: [150, 0, 0], duration: 0.1 });
    await h.host.receive({ type: 'push', body: 'torso', force: [150, 0, Number.NaN], duration: 0.1 });
    const refused = h.sent.filter((m) => m.type === 'error').map((m) => m.message);
    expect(refused).toEqual([
      'push.body: the pelvis is fixed: only a free pelvis can be pushed',
      expect.stringContaining('push.body: "hand" is not a body of the ragdoll'),
      expect.stringContaining('push.force: must be [fx, fy, fz] in newtons'),
    ]);
    expect(h.host.stateHash()).toBe(before);
  });
});

type Rejected = Extract<FromWorker, { type: 'error'; fatal: false }>;
const isRejection = (m: FromWorker): m is Rejected => m.type === 'error' && !m.fatal;
const isFatal = (m: FromWorker) => m.type === 'error' && m.fatal;

describe('SimHost at its boundary', () => {
  const knee = "knee_angle_r's range -2.0944..0.1745 rad (-120..10 deg)";
  const good = { config, excitations: {}, stopAt: null };
  it.each<[string, unknown, string]>([
    ['not an object', null, 'message: a page message must be an object with a string type, got null'],
    ['an array', [1, 2], 'message: a page message must be an object with a string type, got an array'],
    [
      'an unknown type',
      { type: 'bogus' },
      'message.type: unknown message type "bogus" (expected one of init, setExcitations, setTargets, poseControl, restart, pause, step, speed, release, push, recording, motion, playback, closeMotion, openModel, closeModel, setControls)',
    ],
    [
      'an unknown target',
      { type: 'setTargets', targets: { knee_angl: 1 } },
      'setTargets.targets.knee_angl: "knee_angl" is not a muscle-driven coordinate (expected one of hip_flexion_r, hip_adduction_r, hip_rotation_r, knee_angle_r, ankle_angle_r, hip_flexion_l, hip_adduction_l, hip_rotation_l, knee_angle_l, ankle_angle_l, lumbar_extension, lumbar_bending, lumbar_rotation)',
    ],
    [
      'a target out of range',
      { type: 'setTargets', targets: { knee_angle_r: -5 } },
      `setTargets.targets.knee_angle_r: -5 rad is outside ${knee}`,
    ],
    [
      'a target that is not finite',
      { type: 'setTargets', targets: { knee_angle_r: Number.NaN } },
      'setTargets.targets.knee_angle_r: NaN is not a finite angle in radians',
    ],
    [
      'targets that are not a map',
      { type: 'setTargets', targets: 'knee' },
      'setTargets.targets: must be an object mapping coordinate names to angles in radians, got "knee"',
    ],
    [
      'an unknown muscle',
      { type: 'setExcitations', excitations: { no_such_muscle: 1 } },
      'setExcitations.excitations.no_such_muscle: no muscle of the model is called "no_such_muscle"',
    ],
    [
      'an excitation above 1',
      { type: 'setExcitations', excitations: { sar_r: 1.5 } },
      'setExcitations.excitations.sar_r: 1.5 is not an excitation in 0..1',
    ],
    [
      'an excitation that is a string',
      { type: 'setExcitations', excitations: { sar_r: '0.5' } },
      'setExcitations.excitations.sar_r: "0.5" is not an excitation in 0..1',
    ],
    [
      'a muscle name that is not an identifier',
      { type: 'setExcitations', excitations: { 'a.b': 0.5 } },
      'setExcitations.excitations["a.b"]: no muscle of the model is called "a.b"',
    ],
    [
      'a step count that is not whole',
      { type: 'step', count: 2.5 },
      'step.count: 2.5 is not a whole number of steps in 0..10000',
    ],
    [
      'a step count too large',
      { type: 'step', count: 1e9 },
      'step.count: 1000000000 is not a whole number of steps in 0..10000',
    ],
    ['a missing field', { type: 'step' }, 'step.count: missing'],
    ['an unknown field', { type: 'step', count: 1, cuont: 1 }, 'step.cuont: unknown field (expected count)'],
    [
      'a speed that is not finite',
      { type: 'speed', speed: Number.POSITIVE_INFINITY },
      'speed.speed: Infinity is not a speed factor in 0.01..4',
    ],
    ['a speed of 0', { type: 'speed', speed: 0 }, 'speed.speed: 0 is not a speed factor in 0.01..4'],
    [
      'a pause that is not a boolean',
      { type: 'pause', paused: 'yes' },
      'pause.paused: must be true or false, got "yes"',
    ],
    [
      'pose control that is not a boolean',
      { type: 'poseControl', enabled: 1 },
      'poseControl.enabled: must be true or false, got 1',
    ],
    [
      'an unknown pelvis',
      { type: 'restart', run: { ...good, config: { ...config, pelvis: 'floating' } } },
      'restart.run.config.pelvis: "floating" is not one of fixed|free',
    ],
    [
      'an unknown preset',
      { type: 'restart', run: { ...good, config: { ...config, preset: 'gait2354' } } },
      'restart.run.config.preset: "gait2354" is not one of seed|opensim',
    ],
    [
      'an unknown muscle model',
      { type: 'restart', run: { ...good, config: { ...config, muscleModel: 'hill' } } },
      'restart.run.config.muscleModel: "hill" is not one of thelen|millard|degroote',
    ],
    [
      'the Millard muscle model when init brought no Millard model',
      { type: 'restart', run: { ...good, config: { ...config, muscleModel: 'millard' } } },
      'restart.run.config.muscleModel: "millard" needs the Millard model, which init did not bring',
    ],
    [
      'unknown feet',
      { type: 'restart', run: { ...good, config: { ...config, feet: 'flat' } } },
      'restart.run.config.feet: "flat" is not one of hinge|subtalar',
    ],
    [
      'an unknown balance',
      { type: 'restart', run: { ...good, config: { ...config, pelvis: 'free', balance: 'pid' } } },
      'restart.run.config.balance: "pid" is not one of stance|qp',
    ],
    [
      'a stride beyond MAX_STRIDE',
      { type: 'restart', run: { ...good, config: { ...config, pelvis: 'free', stride: 0.7 } } },
      'restart.run.config.stride: 0.7 is not a stride in -0.5..0.5 m',
    ],
    [
      'a stride that is not a number',
      { type: 'restart', run: { ...good, config: { ...config, pelvis: 'free', stride: '0.3' } } },
      'restart.run.config.stride: "0.3" is not a stride in -0.5..0.5 m',
    ],
    [
      'a config without feet',
      {
        type: 'restart',
        run: {
          ...good,
          config: { pelvis: 'fixed', preset: 'seed', activationDynamics: true, muscleModel: 'thelen' },
        },
      },
      'restart.run.config.feet: missing',
    ],
    [
      'a config without a muscle model',
      {
        type: 'restart',
        run: {
          ...good,
          config: { pelvis: 'fixed', preset: 'seed', activationDynamics: true, feet: 'hinge' },
        },
      },
      'restart.run.config.muscleModel: missing',
    ],
    [
      'an init whose Millard model has other muscles',
      {
        type: 'init',
        model,
        millardModel: { ...millard, muscles: millard.muscles.slice(1) },
        run: good,
        paused: false,
        speed: 1,
      },
      'init.millardModel: gait2392_millard2012muscle.osim: 91 muscles, the model has 92',
    ],
    [
      'an init whose Millard model is the Thelen one',
      { type: 'init', model, millardModel: model, run: good, paused: false, speed: 1 },
      `init.millardModel: gait2392_thelen2003muscle.osim: muscles[0] (${model.muscles[0]!.name}): is a Thelen2003Muscle, expected Millard2012EquilibriumMuscle`,
    ],
    [
      'a negative stop step',
      { type: 'restart', run: { ...good, stopAt: -1 } },
      'restart.run.stopAt: -1 is not a whole number of steps in 0..9007199254740991',
    ],
    [
      'a run target out of range',
      { type: 'restart', run: { ...good, targets: { knee_angle_r: 1 } } },
      `restart.run.targets.knee_angle_r: 1 rad is outside ${knee}`,
    ],
    [
      'a run with an unknown muscle',
      { type: 'restart', run: { ...good, excitations: { sar: 0.5 } } },
      'restart.run.excitations.sar: no muscle of the model is called "sar"',
    ],
    [
      'an init with a speed out of range',
      { type: 'init', model, run: good, paused: false, speed: 10 },
      'init.speed: 10 is not a speed factor in 0.01..4',
    ],
    [
      'an init without a model',
      { type: 'init', model: null, run: good, paused: false, speed: 1 },
      'init.model: invalid model: (root): Invalid type: Expected Object but received null',
    ],
    [
      'a release of something else',
      { type: 'release', frame: { bodies: [], points: [], muscles: [], coordinates: [], balance: [] } },
      'release.frame.bodies: must be a Float32Array on an ArrayBuffer, got an array',
    ],
    [
      'a release with a wrong array',
      {
        type: 'release',
        frame: {
          bodies: new Float32Array(1),
          points: new Float32Array(1),
          muscles: new Float32Array(1),
          coordinates: new Float32Array(1),
          balance: new Float32Array(1),
        },
      },
      'release.frame.coordinates: must be a Float64Array on an ArrayBuffer, got a Float32Array',
    ],
  ])(
    'refuses %s with an error naming the message and the field, and runs on unchanged',
    async (_, bad, text) => {
      const h = harness();
      await h.host.receive(
        init({ config, excitations: { semimem_r: 0.6 }, stopAt: null, targets: {} }, true),
      );
      await h.host.receive({ type: 'release', frame: h.frames()[0]!.frame });
      await h.host.receive({ type: 'step', count: 5 });
      const hash = h.host.stateHash();
      const count = h.sent.length;
      await h.host.receive(bad);
      expect(h.sent.slice(count)).toEqual([
        expect.objectContaining({ type: 'error', fatal: false, message: text }),
      ]);
      expect(h.host.stateHash()).toBe(hash);
      expect(h.host.poseControlled).toBe(true);
      // Still answering: the next good message steps on.
      await h.host.receive({ type: 'release', frame: h.frames().at(-1)!.frame });
      await h.host.receive({ type: 'step', count: 1 });
      expect(h.frames().at(-1)!.step).toBe(6);
      expect(h.sent.some(isFatal)).toBe(false);
    },
  );

  it('names the message type and the field apart, for the page to use', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: {}, stopAt: null }, true));
    await h.host.receive({ type: 'setTargets', targets: { knee_angle_r: -5 } });
    await h.host.receive(42);
    expect(h.sent.filter(isRejection).map((r) => [r.request, r.field])).toEqual([
      ['setTargets', 'targets.knee_angle_r'],
      [null, ''],
    ]);
  });

  it('refuses what needs a simulation before init, then takes init', async () => {
    const h = harness();
    await h.host.receive({ type: 'setTargets', targets: {} });
    await h.host.receive({ type: 'step', count: 1 });
    await h.host.receive({ type: 'restart', run: { config, excitations: {}, stopAt: null } });
    expect(h.sent.map((m) => m.type === 'error' && m.message)).toEqual([
      'setTargets: the simulation is not built yet (send init first)',
      'step: the simulation is not built yet (send init first)',
      'restart: the simulation is not built yet (send init first)',
    ]);
    await h.host.receive(init({ config, excitations: {}, stopAt: null }));
    expect(h.sent.at(-2)!.type).toBe('ready');
  });

  it('takes a target just past its range end (the page slider quantises to 1e-4 rad)', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: {}, stopAt: null, targets: {} }, true));
    const hi = (10 * Math.PI) / 180;
    await h.host.receive({ type: 'setTargets', targets: { knee_angle_r: hi + 5e-5 } });
    expect(h.sent.some((m) => m.type === 'error')).toBe(false);
  });

  it('answers a message that could not be read (messageerror) and runs on', async () => {
    const h = harness();
    await h.host.receive(init({ config, excitations: {}, stopAt: null }, true));
    h.host.unreadable();
    expect(h.sent.at(-1)).toEqual({
      type: 'error',
      fatal: false,
      message: 'message: a page message could not be read (it did not survive structured cloning)',
      request: null,
      field: '',
    });
    await h.host.receive({ type: 'release', frame: h.frames()[0]!.frame });
    await h.host.receive({ type: 'step', count: 2 });
    expect(h.frames().at(-1)!.step).toBe(2);
  });
});

describe('SimHost under junk (property)', () => {
  const muscles = new Set(model.muscles.map((m) => m.name));
  const ranges = knownOf(model).coordinates;
  const kneeRange = ranges.get('knee_angle_r')!;
  /** A fixed schedule of good messages touching every message type and pose control on and off. */
  const schedule: ToWorker[] = [
    init({ config, excitations: { semimem_r: 0.4 }, stopAt: null }, true),
    { type: 'setExcitations', excitations: { semimem_r: 0.8, tib_ant_r: 0.3 } },
    { type: 'step', count: 12 },
    { type: 'speed', speed: 2 },
    { type: 'setTargets', targets: { knee_angle_r: -0.8 } },
    { type: 'step', count: 12 },
    { type: 'pause', paused: false },
    { type: 'pause', paused: true },
    { type: 'poseControl', enabled: false },
    { type: 'setExcitations', excitations: { sar_r: 0.5 } },
    { type: 'step', count: 8 },
  ];

  const notBoolean = fc.anything().filter((x) => typeof x !== 'boolean');
  const notRecord = fc.oneof(
    fc.double(),
    fc.string(),
    fc.boolean(),
    fc.constant(null),
    fc.array(fc.anything()),
  );
  // Values just past each limit as well as random ones (fc.double favours the extremes).
  const badExcitation = fc.oneof(
    fc.constantFrom(-1e-9, -0.5, 1 + 1e-9, 1.5, Number.NaN),
    fc.double().filter((x) => !(x >= 0 && x <= 1)),
    fc.string(),
    fc.constant(null),
    fc.boolean(),
  );
  const badAngle = fc.oneof(
    fc.constantFrom(
      kneeRange[0] - 2 * TARGET_RANGE_SLACK,
      kneeRange[1] + 2 * TARGET_RANGE_SLACK,
      -5,
      Number.NaN,
    ),
    fc
      .double()
      .filter(
        (x) =>
          !Number.isFinite(x) ||
          x < kneeRange[0] - TARGET_RANGE_SLACK ||
          x > kneeRange[1] + TARGET_RANGE_SLACK,
      ),
    fc.string(),
    fc.constant(null),
  );
  const badExcitations = fc.oneof(
    notRecord,
    fc.string().map((name) => (muscles.has(name) ? { [`${name}_x`]: 0.5 } : { [name]: 0.5 })),
    badExcitation.map((u) => ({ sar_r: u })),
  );
  const badTargets = fc.oneof(
    notRecord,
    fc.string().map((name) => (ranges.has(name) ? { [`${name}_x`]: 0 } : { [name]: 0 })),
    badAngle.map((q) => ({ knee_angle_r: q })),
  );
  const badCount = fc.oneof(
    fc.constantFrom(-1, 0.5, MAX_STEP_COUNT + 1, 1e9, Number.NaN),
    fc.double().filter((x) => !(Number.isInteger(x) && x >= 0 && x <= MAX_STEP_COUNT)),
    fc.string(),
    fc.constant(null),
  );
  const badSpeed = fc.oneof(
    fc.constantFrom(0, SPEED_RANGE[0] / 2, SPEED_RANGE[1] * 1.01, -1, Number.NaN),
    fc.double().filter((x) => !(x >= SPEED_RANGE[0] && x <= SPEED_RANGE[1])),
    fc.string(),
    fc.constant(undefined),
  );
  const badRun = fc.oneof(
    fc.string().map((p) => ({ ...goodRun(), config: { ...config, pelvis: `${p}!` } })),
    notBoolean.map((a) => ({ ...goodRun(), config: { ...config, activationDynamics: a } })),
    badCount.map((s) => ({ ...goodRun(), stopAt: s === null ? -1 : s })),
    badExcitations.map((e) => ({ ...goodRun(), excitations: e })),
    badTargets.map((t) => ({ ...goodRun(), targets: t })),
    notRecord,
  );
  function goodRun(): RunSpec {
    return { config, excitations: {}, stopAt: null, targets: {} };
  }
  /** Good messages of every type, each with one field made bad. */
  const badField = fc.oneof(
    badExcitations.map((excitations) => ({ type: 'setExcitations', excitations })),
    badTargets.map((targets) => ({ type: 'setTargets', targets })),
    notBoolean.map((enabled) => ({ type: 'poseControl', enabled })),
    badRun.map((run) => ({ type: 'restart', run })),
    badRun.map((run) => ({ type: 'init', model, run, paused: true, speed: 1 })),
    notRecord.map((m) => ({ type: 'init', model: m, run: goodRun(), paused: true, speed: 1 })),
    badSpeed.map((speed) => ({ type: 'init', model, run: goodRun(), paused: true, speed })),
    notBoolean.map((paused) => ({ type: 'pause', paused })),
    badCount.map((count) => ({ type: 'step', count })),
    badSpeed.map((speed) => ({ type: 'speed', speed })),
    fc.anything().map((frame) => ({ type: 'release', frame })),
  );
  /** A good message with a key it does not have, or without one it needs. */
  const badShape = fc.oneof(
    fc.tuple(fc.constantFrom(...schedule), fc.string(), fc.anything()).map(([m, key, value]) => {
      const o: Record<string, unknown> = { ...m };
      const k = Object.hasOwn(o, key) ? `${key}_x` : key;
      Object.defineProperty(o, k, { value, enumerable: true, writable: true, configurable: true });
      return o;
    }),
    fc.tuple(fc.constantFrom(...schedule), fc.nat()).map(([m, i]) => {
      const o: Record<string, unknown> = { ...m };
      delete o[Object.keys(o)[i % Object.keys(o).length]!];
      return o;
    }),
  );
  const types = new Set(schedule.map((m) => m.type).concat(['restart', 'release']));
  const junk = fc.oneof(
    fc
      .anything()
      .filter((x) => !(typeof x === 'object' && x !== null && types.has((x as { type?: never }).type!))),
    badField,
    badShape,
  );

  /** Runs the schedule with junk before the good messages at the given positions; releases every frame. */
  async function play(insertions: readonly (readonly [number, unknown])[]) {
    const h = harness();
    const answers: number[] = [];
    for (let i = 0; i < schedule.length; i++) {
      for (const [at, bad] of insertions) {
        if (at % schedule.length !== i) continue;
        const before = h.sent.length;
        await h.host.receive(bad);
        answers.push(h.sent.length - before);
        expect(isRejection(h.sent.at(-1)!), JSON.stringify(h.sent.at(-1))).toBe(true);
      }
      await h.host.receive(schedule[i]!);
      for (const f of h.frames().splice(0)) await h.host.receive({ type: 'release', frame: f.frame });
    }
    const frames = h.sent
      .filter((m): m is Extract<FromWorker, { type: 'frame' }> => m.type === 'frame')
      .map((f) => [f.step, f.paused, Array.from(f.frame.coordinates)]);
    return { hash: h.host.stateHash(), frames, answers, fatal: h.sent.some(isFatal), h };
  }

  it('answers every junk message with one refusal and ends in the state the good messages alone give', async () => {
    const clean = await play([]);
    expect(clean.fatal).toBe(false);
    expect(clean.frames.at(-1)![0]).toBe(32);
    await fc.assert(
      fc.asyncProperty(
        fc.array(fc.tuple(fc.nat(), junk), { minLength: 1, maxLength: 10 }),
        async (insertions) => {
          const dirty = await play(insertions);
          expect(dirty.answers).toEqual(insertions.map(() => 1));
          expect(dirty.fatal).toBe(false);
          expect(dirty.frames).toEqual(clean.frames);
          expect(dirty.hash).toBe(clean.hash);
        },
      ),
      { numRuns: 25, seed: 20240611 },
    );
  });
});
