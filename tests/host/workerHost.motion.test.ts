// The worker's playback mode: a motion opened by message plays against the wall clock, the simulation held.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { MAX_NAME_LENGTH } from '../../src/host/messageCheck.ts';
import {
  type FromWorker,
  M_ACTIVATION,
  M_FORCE,
  MAX_MOTION_CHARS,
  MUSCLE_STRIDE,
  type RunSpec,
  type ToWorker,
} from '../../src/host/protocol.ts';
import { MAX_CATCH_UP } from '../../src/host/workerHost.ts';
import { mapMotion, valueAt } from '../../src/model/motion/mapping.ts';
import { readMotion } from '../../src/model/motion/read.ts';
import { buildRagdollSpec } from '../../src/model/ragdoll/spec.ts';
import { CONFIG, testHost } from '../helpers/host.ts';
import { loadRepoMillardModel, loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const millard = loadRepoMillardModel();
const WALK_FILE = fileURLToPath(new URL('../../public/motion/subject01_walk1_ik.mot', import.meta.url));
const WALK = readFileSync(WALK_FILE, 'utf8');
const walk = readMotion(WALK, { fileName: 'subject01_walk1_ik.mot' });
const config = CONFIG;
const run: RunSpec = { config, excitations: { vas_int_r: 0.5 }, stopAt: null };
const DEG = Math.PI / 180;

type Frame = Extract<FromWorker, { type: 'frame' }>;

/** A host with a hand-driven wall clock whose frames the test gives back (settle) after reading them. */
async function opened(paused = false) {
  const { host, sent, clock } = testHost();
  let given = 0;
  const frames = () => sent.filter((m): m is Frame => m.type === 'frame');
  /** Gives every frame sent so far back to the host. */
  const settle = async () => {
    const all = frames();
    for (; given < all.length; given++) await host.receive({ type: 'release', frame: all[given]!.frame });
  };
  const send = async (m: ToWorker | Record<string, unknown>) => {
    await host.receive(m);
    await settle();
  };
  const tick = async (to: number) => {
    clock.now = to;
    host.tick();
    await settle();
  };
  await send({ type: 'init', model, millardModel: millard, run, paused, speed: 1 });
  const last = () => {
    const all = frames();
    return all[all.length - 1]!;
  };
  const coordinate = (f: Frame, name: string) => {
    const layout = sent.find((m): m is Extract<FromWorker, { type: 'ready' }> => m.type === 'ready')!.layout;
    return f.frame.coordinates[layout.coordinates.indexOf(name)]!;
  };
  const refusals = () => sent.filter((m) => m.type === 'error');
  return { host, sent, clock, frames, last, send, tick, coordinate, refusals };
}

const file = (name: string, t: number) => valueAt(walk, walk.labels.indexOf(name), t) * DEG;

describe('SimHost playback', () => {
  it('opens a motion, says what it plays, and shows it at its start with the simulation held', async () => {
    const h = await opened();
    await h.tick(0);
    await h.tick(0.05);
    const held = h.last().step;
    expect(held).toBe(25);
    await h.send({ type: 'motion', text: WALK, name: 'subject01_walk1_ik.mot' });
    const info = h.sent.find(
      (m): m is Extract<FromWorker, { type: 'motion' }> => m.type === 'motion',
    )!.motion;
    expect(info).toMatchObject({
      name: 'subject01_walk1_ik.mot',
      start: 0.5,
      end: 4,
      rows: 211,
      inDegrees: true,
      degreesFrom: 'default',
      lacking: ['subtalar_angle_r', 'mtp_angle_r', 'subtalar_angle_l', 'mtp_angle_l'],
      missing: [],
      unused: 141,
      activations: 'excitations',
      warnings: [],
    });
    expect(info.played).toHaveLength(19);
    expect(info.unusedSample[0]).toBe('R.ASIS_tx');
    const f = h.last();
    expect(f.playback).toEqual({ time: 0.5, playing: true });
    expect(h.coordinate(f, 'knee_angle_r')).toBeCloseTo(-19.885529110456648 * DEG, 14);
    expect(h.coordinate(f, 'pelvis_ty')).toBeCloseTo(1.0331766958724271, 14);
    // The muscles show the excitations at equilibrium at the pose (vas_int_r at 0.5, the rest at 0).
    const vas = model.muscles.findIndex((m) => m.name === 'vas_int_r');
    expect(f.frame.muscles[MUSCLE_STRIDE * vas + M_ACTIVATION]).toBe(0.5);
    expect(f.frame.muscles[MUSCLE_STRIDE * vas + M_FORCE]).toBeGreaterThan(100);
    // Wall time moves the motion on, not the simulation.
    await h.tick(0.15);
    expect(h.last().playback!.time).toBeCloseTo(0.6, 12);
    expect(h.last().step).toBe(held);
    expect(h.coordinate(h.last(), 'hip_flexion_l')).toBeCloseTo(file('hip_flexion_l', 0.6), 12);
  });

  it('plays at its speed, pauses, seeks, loops or stops at the end', async () => {
    const h = await opened();
    await h.send({ type: 'motion', text: WALK, name: 'walk.mot' });
    // A second of wall time moves it on by the catch-up limit (0.1 s), then half speed.
    await h.tick(1);
    expect(h.last().playback!.time).toBeCloseTo(0.5 + MAX_CATCH_UP, 12);
    await h.send({ type: 'playback', speed: 0.5 });
    await h.tick(1.1);
    await h.tick(1.2);
    expect(h.last().playback!.time).toBeCloseTo(0.7, 12);
    await h.send({ type: 'playback', playing: false });
    await h.tick(1.3);
    await h.tick(1.4);
    expect(h.last().playback).toEqual({ time: expect.closeTo(0.7, 12), playing: false });
    await h.send({ type: 'playback', time: 2.25 });
    expect(h.last().playback!.time).toBe(2.25);
    expect(h.coordinate(h.last(), 'knee_angle_l')).toBeCloseTo(file('knee_angle_l', 2.25), 12);
    // Seeking past the end shows the last row.
    await h.send({ type: 'playback', time: 99 });
    expect(h.last().playback!.time).toBe(4);
    // Looping (the default) wraps around the end.
    await h.send({ type: 'playback', time: 3.95, speed: 1, playing: true });
    await h.tick(1.5);
    expect(h.last().playback!.time).toBeCloseTo(0.55, 9);
    // Not looping: it stops on the last row, and play starts it again from the first.
    await h.send({ type: 'playback', time: 3.95, loop: false });
    await h.tick(1.6);
    await h.tick(1.7);
    expect(h.last().playback).toEqual({ time: 4, playing: false });
    await h.send({ type: 'playback', playing: true });
    expect(h.last().playback).toEqual({ time: 0.5, playing: true });
    // A long stall moves it on by the catch-up limit at most.
    await h.tick(100);
    expect(h.last().playback!.time).toBeCloseTo(0.5 + MAX_CATCH_UP, 9);
  });

  it('refuses a file it cannot read, naming the line and column, and runs the simulation on', async () => {
    const h = await opened();
    await h.tick(0);
    await h.tick(0.02);
    const bad = WALK.replace('19.25296658866297500000', '19.2x');
    await h.send({ type: 'motion', text: bad, name: 'walk.mot' });
    expect(h.refusals()).toEqual([
      {
        type: 'error',
        fatal: false,
        request: 'motion',
        field: 'text',
        message: 'motion.text: walk.mot: line 13, column 8: "19.2x" is not a number (hip_flexion_r)',
      },
    ]);
    await h.tick(0.04);
    expect(h.last().step).toBe(20);
    expect(h.last().playback).toBeNull();
    expect(h.sent.some((m) => m.type === 'motion')).toBe(false);
    // Text that is no motion at all, and a motion with no coordinate of the body, are refused the same way.
    await h.send({ type: 'motion', text: '<html>not found</html>', name: 'x.mot' });
    await h.send({ type: 'motion', text: 'x\nendheader\ntime\tmarker\n0\t1\n', name: 'y.sto' });
    expect(h.refusals().map((r) => (r as { message: string }).message)).toEqual([
      expect.stringContaining('line 13, column 8'),
      'motion.text: x.mot: no "endheader" line: not an OpenSim motion or storage file (.mot, .sto)',
      expect.stringContaining('motion.text: y.sto: no column is a coordinate of the body'),
    ]);
    await h.tick(0.06);
    expect(h.last().step).toBe(30);
  });

  it('closes the motion: the simulation runs on from where it was held, the playing time not owed', async () => {
    const h = await opened();
    await h.tick(0);
    await h.tick(0.02);
    await h.send({ type: 'motion', text: WALK, name: 'walk.mot' });
    await h.tick(0.5);
    await h.tick(0.9);
    expect(h.last().step).toBe(10);
    await h.send({ type: 'closeMotion' });
    expect(h.last().playback).toBeNull();
    expect(h.coordinate(h.last(), 'pelvis_ty')).not.toBeCloseTo(file('pelvis_ty', 0.5), 3);
    await h.tick(1);
    await h.tick(1.02);
    expect(h.last().step).toBe(20);
    await h.send({ type: 'playback', playing: true });
    expect((h.refusals()[0] as { message: string }).message).toBe(
      'playback: no motion is open (send motion first)',
    );
  });

  it("takes the excitations set while playing, and a new run's muscle model, on the same motion time", async () => {
    const h = await opened();
    await h.send({ type: 'motion', text: WALK, name: 'walk.mot' });
    await h.send({ type: 'playback', playing: false, time: 1.5 });
    const sar = model.muscles.findIndex((m) => m.name === 'sar_r');
    const force = () => h.last().frame.muscles[MUSCLE_STRIDE * sar + M_FORCE]!;
    const before = force();
    await h.send({ type: 'setExcitations', excitations: { sar_r: 1 } });
    expect(h.last().frame.muscles[MUSCLE_STRIDE * sar + M_ACTIVATION]).toBe(1);
    expect(force()).toBeGreaterThan(before + 50);
    const thelen = force();
    await h.send({
      type: 'restart',
      run: { config: { ...config, muscleModel: 'millard' }, excitations: { sar_r: 1 }, stopAt: null },
    });
    expect(h.last().playback).toEqual({ time: 1.5, playing: false });
    expect(force()).not.toBe(thelen);
    expect(Math.abs(force() - thelen) / thelen).toBeLessThan(0.5);
  });

  it('plays on through a restart on subtalar feet, the subtalar angles then played, and says so', async () => {
    const h = await opened();
    await h.send({ type: 'motion', text: WALK, name: 'walk.mot' });
    await h.send({ type: 'playback', playing: false, time: 1.5 });
    await h.send({
      type: 'restart',
      run: { config: { ...config, feet: 'subtalar' }, excitations: {}, stopAt: null },
    });
    const infos = h.sent.filter((m): m is Extract<FromWorker, { type: 'motion' }> => m.type === 'motion');
    expect(infos).toHaveLength(2);
    expect(infos[1]!.motion.lacking).toEqual(['mtp_angle_r', 'mtp_angle_l']);
    expect(infos[1]!.motion.played).toHaveLength(21);
    expect(h.last().playback).toEqual({ time: 1.5, playing: false });
    const layout = h.sent
      .filter((m): m is Extract<FromWorker, { type: 'ready' }> => m.type === 'ready')
      .at(-1)!.layout;
    expect(h.last().frame.coordinates.length).toBe(layout.coordinates.length);
    const subtalar = h.last().frame.coordinates[layout.coordinates.indexOf('subtalar_angle_r')]!;
    expect(subtalar).toBeCloseTo(file('subtalar_angle_r', 1.5), 12);
    expect(h.refusals()).toEqual([]);
  });

  it('plays a states file with activations: the muscles take them', async () => {
    const h = await opened();
    const text = [
      'states',
      'version=1',
      'inDegrees=no',
      'endheader',
      'time\t/jointset/knee_r/knee_angle_r/value\t/forceset/sar_r/activation',
      '0\t-0.5\t0.2',
      '1\t-1.0\t0.8',
    ].join('\n');
    await h.send({ type: 'motion', text, name: 'run.sto' });
    const info = h.sent.find(
      (m): m is Extract<FromWorker, { type: 'motion' }> => m.type === 'motion',
    )!.motion;
    expect(info.activations).toBe('file');
    expect(info.missing).toContain('hip_flexion_r');
    await h.send({ type: 'playback', time: 0.5 });
    const sar = model.muscles.findIndex((m) => m.name === 'sar_r');
    expect(h.last().frame.muscles[MUSCLE_STRIDE * sar + M_ACTIVATION]).toBeCloseTo(0.5, 6);
    expect(h.coordinate(h.last(), 'knee_angle_r')).toBeCloseTo(-0.75, 14);
    // The frame's muscles are the player's, posed as mapMotion maps the file.
    expect(mapMotion(readMotion(text), model, buildRagdollSpec(model)).played).toEqual(['knee_angle_r']);
  });

  it.each<[string, Record<string, unknown>, string]>([
    ['text not a string', { type: 'motion', text: 3, name: 'a.mot' }, 'motion.text: must be a motion file'],
    [
      'text too long',
      { type: 'motion', text: 'x'.repeat(MAX_MOTION_CHARS + 1), name: 'a.mot' },
      `of at most ${MAX_MOTION_CHARS} characters`,
    ],
    ['name missing', { type: 'motion', text: '' }, 'motion.name: missing'],
    [
      'name too long',
      { type: 'motion', text: '', name: 'n'.repeat(MAX_NAME_LENGTH + 1) },
      `motion.name: must be a file name of at most ${MAX_NAME_LENGTH} characters`,
    ],
    [
      'time NaN',
      { type: 'playback', time: Number.NaN },
      'playback.time: NaN is not a finite time in seconds',
    ],
    [
      'speed out of range',
      { type: 'playback', speed: 9 },
      'playback.speed: 9 is not a speed factor in 0.01..4',
    ],
    [
      'playing not boolean',
      { type: 'playback', playing: 1 },
      'playback.playing: must be true or false, got 1',
    ],
    [
      'unknown field',
      { type: 'playback', rate: 2 },
      'playback.rate: unknown field (expected playing, time, speed, loop)',
    ],
    ['closeMotion with a field', { type: 'closeMotion', now: true }, 'closeMotion.now: unknown field'],
  ])('refuses a bad message: %s', async (_, message, reason) => {
    const h = await opened();
    await h.send({ type: 'motion', text: WALK, name: 'walk.mot' });
    const before = h.last().playback;
    await h.send(message);
    expect(h.refusals()).toHaveLength(1);
    expect((h.refusals()[0] as { message: string }).message).toContain(reason);
    expect(h.last().playback).toEqual(before);
  });
});
