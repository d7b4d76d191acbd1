import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { runCli } from '../../src/host/cli/cli.ts';
import type { FromWorker, ToWorker } from '../../src/host/protocol.ts';
import { CONFIG, testHost } from '../helpers/host.ts';
import { loadRepoModel } from '../helpers/model.ts';

const ARM26_PATH = fileURLToPath(new URL('../../e2e/fixtures/arm26/arm26.osim', import.meta.url));
const ARM26 = readFileSync(ARM26_PATH, 'utf8');
/** arm26 with a CoordinateActuator on the elbow (20 N m per unit control, controls in -1..1). */
const MOTOR = ARM26.replace(
  '<ForceSet name="forceset">\n\t\t\t<objects>',
  '<ForceSet name="forceset">\n\t\t\t<objects>\n<CoordinateActuator name="elbow_motor"><coordinate>r_elbow_flex</coordinate><optimal_force>20</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>',
);

/** The CLI's `run --model` of a file, one row at t = 0 and one at the end. */
async function cliRun(
  path: string,
  activations: Readonly<Record<string, number>>,
  duration: number,
  flags: readonly string[] = [],
): Promise<{ columns: string[]; rows: number[][] }> {
  const out: string[] = [];
  const err: string[] = [];
  const args = [...flags, '--activations', JSON.stringify(activations), '--duration', String(duration)];
  const code = await runCli(['run', '--model', path, ...args, '--sample-dt', String(duration)], {
    out: (t) => out.push(t),
    err: (t) => err.push(t),
  });
  expect(err.join('')).toBe('');
  expect(code).toBe(0);
  return JSON.parse(out.join('')) as { columns: string[]; rows: number[][] };
}
const model = loadRepoModel();
const config = CONFIG;

function harness() {
  const { host, sent, clock, of } = testHost();
  /** Every frame posted goes back to the host, as the page gives its buffers back once drawn. */
  let released = 0;
  const giveBack = async () => {
    const frames = of('frame');
    const fresh = frames.slice(released);
    released = frames.length;
    for (const f of fresh) await host.receive({ type: 'release', frame: f.frame });
  };
  const send = async (m: ToWorker) => {
    await host.receive(m);
    await giveBack();
  };
  /** Ticks the host `ticks` times, 20 ms of wall time apart (10 steps due a tick), giving frames back. */
  const run = async (ticks: number) => {
    for (let k = 0; k < ticks; k++) {
      clock.now += 0.02;
      host.tick();
      await giveBack();
    }
  };
  return { host, sent, of, send, clock, run };
}

/** The ragdoll's init (gait2392, no excitation), running unless `paused`, with its run's stop step. */
const init = ({
  paused = false,
  stopAt = null,
}: {
  paused?: boolean;
  stopAt?: number | null;
} = {}): Extract<ToWorker, { type: 'init' }> => ({
  type: 'init',
  model,
  run: { config, excitations: {}, stopAt },
  paused,
  speed: 1,
});

const open = (text: string, name = 'arm26.osim'): Extract<ToWorker, { type: 'openModel' }> => ({
  type: 'openModel',
  text,
  name,
  pelvis: 'fixed',
  excitations: { BIClong: 1 },
  controls: {},
  stopAt: null,
});

describe('the worker with a loaded model', () => {
  it('opens arm26 beside the ragdoll, runs it, refuses a broken file and keeps it, and closes back', async () => {
    const h = harness();
    await h.send(init());
    await h.send(open(ARM26));
    const info = h.of('model').at(-1)!.model!;
    expect(info.name).toBe('arm26.osim');
    expect(info.pelvis).toBeNull();
    const layout = h.of('ready').at(-1)!.layout;
    expect(layout.coordinates).toEqual(['r_shoulder_elev', 'r_elbow_flex']);
    expect(h.host.openModelName).toBe('arm26.osim');

    await h.send({ type: 'setExcitations', excitations: { BIClong: 1, BICshort: 1 } });
    await h.host.receive({ type: 'step', count: 200 });
    const after = h.sent.filter((m) => m.type === 'frame').at(-1)!;
    expect(after).toMatchObject({ step: 200 });
    // The biceps flex the elbow (r_elbow_flex, rad) from its default 0.
    expect((after as Extract<FromWorker, { type: 'frame' }>).frame.coordinates[1]!).toBeGreaterThan(0.3);

    // A muscle the model lacks, a ragdoll-only message: refused, the model runs on.
    await h.send({ type: 'setExcitations', excitations: { soleus_r: 1 } });
    expect(h.of('error').at(-1)).toMatchObject({ fatal: false, request: 'setExcitations' });
    await h.send({ type: 'poseControl', enabled: true });
    expect(h.of('error').at(-1)!.message).toBe(
      'poseControl: not available while a loaded model runs (close the model first)',
    );

    await h.send(open('<OpenSimDocument', 'broken.osim'));
    const refusal = h.of('error').at(-1)!;
    expect(refusal).toMatchObject({ fatal: false, request: 'openModel', field: 'text' });
    expect(refusal.message).toMatch(/^openModel\.text: broken\.osim: /);
    expect(h.host.openModelName).toBe('arm26.osim');
    await h.send({ type: 'step', count: 1 });
    expect(h.sent.filter((m) => m.type === 'frame').at(-1)).toMatchObject({ step: 201 });

    await h.send({ type: 'closeModel' });
    expect(h.of('model').at(-1)!.model).toBeNull();
    expect(h.of('ready').at(-1)!.layout.muscles).toHaveLength(92);
    await h.send({ type: 'setExcitations', excitations: { soleus_r: 1 } });
    expect(h.sent.at(-1)!.type).not.toBe('error');
    expect(h.host.openModelName).toBeNull();
  });

  it('pauses a model whose simulation diverges, says when and which body, and keeps it open to close', async () => {
    const h = harness();
    await h.send(init());
    // An elbow motor of 1e6 N m at full control spins the arm (the humerus by its reaction) past any body's motion.
    const spinner = MOTOR.replace(
      '<optimal_force>20</optimal_force>',
      '<optimal_force>1000000</optimal_force>',
    );
    await h.send({ ...open(spinner, 'spinner.osim'), controls: { elbow_motor: 1 } });
    expect(h.host.openModelName).toBe('spinner.osim');
    await h.run(3);
    const diverged = h.of('diverged');
    expect(diverged).toHaveLength(1);
    expect(diverged[0]!.message).toMatch(
      /^the simulation diverged at t = 0\.004 s: body r_humerus turns at \d+ rad\/s \(beyond 1000/,
    );
    const frame = h.of('frame').at(-1)!;
    expect(frame).toMatchObject({ paused: true, step: 2 });
    expect(h.of('error').filter((e) => e.fatal)).toHaveLength(0);
    // A step asked of it again says so again; the page can still close it and the ragdoll runs on.
    await h.send({ type: 'step', count: 1 });
    expect(h.of('diverged')).toHaveLength(2);
    await h.send({ type: 'closeModel' });
    expect(h.of('model').at(-1)!.model).toBeNull();
    await h.send({ type: 'step', count: 5 });
    expect(h.of('frame').at(-1)).toMatchObject({ step: 5 });
  });

  it("drives a model's CoordinateActuator by its control, kept over a restart; gait2392 has none", async () => {
    const h = harness();
    await h.send(init({ paused: true }));
    await h.send({ type: 'setControls', controls: { elbow_motor: 1 } });
    expect(h.of('error').at(-1)!.message).toBe(
      'setControls.controls.elbow_motor: no actuator runs (only a loaded model has them)',
    );
    const motor =
      '<ForceSet name="forceset">\n\t\t\t<objects>\n<CoordinateActuator name="elbow_motor"><coordinate>r_elbow_flex</coordinate><optimal_force>20</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>';
    const text = ARM26.replace('<ForceSet name="forceset">\n\t\t\t<objects>', motor);
    expect(text).not.toBe(ARM26);
    await h.send({
      type: 'openModel',
      text,
      name: 'arm26 motor.osim',
      pelvis: 'fixed',
      excitations: {},
      controls: {},
      stopAt: null,
    });
    expect(h.of('model').at(-1)!.model!.actuators).toEqual([
      { name: 'elbow_motor', coordinate: 'r_elbow_flex', optimalForce: 20, minControl: -1, maxControl: 1 },
    ]);
    const elbow = () => h.sent.filter((m) => m.type === 'frame').at(-1)!.frame.coordinates[1]!;
    await h.send({ type: 'step', count: 100 });
    const passive = elbow();
    await h.send({ type: 'setControls', controls: { elbow_motor: -1 } });
    await h.send({ type: 'step', count: 100 });
    const extended = elbow();
    await h.send({ type: 'setControls', controls: { elbow_motor: 1 } });
    await h.send({ type: 'step', count: 200 });
    // 20 N m of flexion turns the elbow further than the muscles' passive forces alone did.
    expect(elbow()).toBeGreaterThan(passive + 0.2);
    expect(extended).toBeLessThan(passive);
    await h.send({ type: 'setControls', controls: { nope: 1 } });
    expect(h.of('error').at(-1)!.message).toBe(
      'setControls.controls.nope: no actuator of the model is called "nope"',
    );
    // Restarted, the control stays on.
    await h.send({
      type: 'restart',
      run: { config: { ...config, pelvis: 'free' }, excitations: {}, stopAt: null },
    });
    expect(h.sent.filter((m) => m.type === 'frame').at(-1)).toMatchObject({ step: 0 });
    await h.send({ type: 'step', count: 400 });
    expect(elbow()).toBeGreaterThan(passive + 0.2);
  });

  it("stops at a link's step count from t = 0, as the ragdoll does, with the CLI's doubles there", async () => {
    const h = harness();
    const excitations = { BIClong: 0.7, TRIlong: 0.3 };
    const steps = 137;
    // The ragdoll's run stopped at its own stop step before the model came: the model still runs to its own.
    await h.send(init({ stopAt: 0 }));
    await h.send({ ...open(ARM26), excitations, stopAt: steps });
    const frame = () => h.of('frame').at(-1)!;
    expect(frame()).toMatchObject({ step: 0, paused: false });
    // 10 steps a tick: 14 ticks would run 140, the stop step holds it at 137.
    await h.run(20);
    expect(frame()).toMatchObject({ step: steps, paused: true });
    const dt = h.of('ready').at(-1)!.layout.dt;
    const cli = await cliRun(ARM26_PATH, excitations, steps * dt);
    const last = cli.rows.at(-1)!;
    expect(last[0]).toBe(frame().time);
    expect(cli.columns.slice(1)).toEqual(h.of('ready').at(-1)!.layout.coordinates);
    // The same doubles, every coordinate.
    expect([...frame().frame.coordinates]).toEqual(last.slice(1));

    // Run on: past the stop step, it no longer stops.
    await h.send({ type: 'pause', paused: false });
    await h.run(3);
    expect(frame().step).toBeGreaterThan(steps);
    expect(frame().paused).toBe(false);
    // A restart with the stop step replays to it from t = 0, to the same doubles.
    await h.send({ type: 'restart', run: { config, excitations, stopAt: steps } });
    expect(frame()).toMatchObject({ step: 0, paused: false });
    await h.run(20);
    expect(frame()).toMatchObject({ step: steps, paused: true });
    expect([...frame().frame.coordinates]).toEqual(last.slice(1));
    // A stop step at 0: opened paused at t = 0.
    await h.send({ ...open(ARM26), stopAt: 0 });
    await h.run(3);
    expect(frame()).toMatchObject({ step: 0, paused: true });
    // A stop step that is not a whole number of steps: refused, what ran runs on.
    await h.send({ ...open(ARM26), stopAt: 1.5 });
    expect(h.of('error').at(-1)).toMatchObject({
      fatal: false,
      request: 'openModel',
      field: 'stopAt',
      message: 'openModel.stopAt: 1.5 is not a whole number of steps in 0..9007199254740991',
    });
    expect(h.host.openModelName).toBe('arm26.osim');
  });

  it("opens a model with a link's actuator controls from t = 0: the CLI's doubles at the stop step", async () => {
    const h = harness();
    await h.send(init());
    const steps = 90;
    await h.send({
      ...open(MOTOR, 'motor.osim'),
      excitations: { TRIlong: 0.5 },
      controls: { elbow_motor: 0.75 },
      stopAt: steps,
    });
    await h.run(12);
    const frame = h.of('frame').at(-1)!;
    expect(frame).toMatchObject({ step: steps, paused: true });
    const dir = mkdtempSync(join(tmpdir(), 'musclepose-motor-'));
    try {
      const path = join(dir, 'motor.osim');
      writeFileSync(path, MOTOR);
      const dt = h.of('ready').at(-1)!.layout.dt;
      const last = (await cliRun(path, { TRIlong: 0.5, elbow_motor: 0.75 }, steps * dt)).rows.at(-1)!;
      expect([...frame.frame.coordinates]).toEqual(last.slice(1));
      // The motor (15 N m) won over the triceps' half excitation: the elbow flexed.
      expect(last[2]!).toBeGreaterThan(0.1);
    } finally {
      rmSync(dir, { recursive: true });
    }
    // Names the model lacks, each said as what it was given as: a muscle's excitation, an actuator's control.
    await h.send({ ...open(MOTOR, 'motor.osim'), excitations: { nope: 1 }, controls: { hip_motor: 0.5 } });
    expect(h.of('model').at(-1)!.model!.warnings).toEqual([
      'excitations of muscles the model lacks were dropped: nope',
      'controls of actuators the model lacks were dropped: hip_motor',
    ]);
    // A control that is not a number: refused, what ran runs on.
    await h.send({ ...open(MOTOR), controls: { elbow_motor: Number.NaN } });
    expect(h.of('error').at(-1)!.message).toBe('openModel.controls.elbow_motor: NaN is not a finite control');
    expect(h.host.openModelName).toBe('motor.osim');
  });

  it('opens a model with the ContactMesh file the page sent, as the CLI runs it, and refuses it without', async () => {
    const contact = (f: string) =>
      fileURLToPath(new URL(`../fixtures/opensim/contact/${f}`, import.meta.url));
    const path = contact('BouncingBallModelEF.osim');
    // Root free: on its own floor (its ElasticFoundationForce), no contact boxes.
    const ball = {
      ...open(readFileSync(path, 'utf8'), 'BouncingBallModelEF.osim'),
      pelvis: 'free' as const,
      excitations: {},
    };
    const h = harness();
    await h.send(init());
    await h.send(open(ARM26));
    // No mesh sent: refused naming the ContactMesh and its file, arm26 runs on.
    await h.send(ball);
    expect(h.of('error').at(-1)).toMatchObject({
      fatal: false,
      request: 'openModel',
      field: 'contactMeshes',
    });
    expect(h.of('error').at(-1)!.message).toBe(
      "openModel.contactMeshes: BouncingBallModelEF.osim: ContactMesh 'sphere': its mesh file 'sphere.obj' was not among the files given with the model (drop or pick it with the .osim)",
    );
    expect(h.host.openModelName).toBe('arm26.osim');
    // Not bytes: refused as a bad field before anything is read.
    await h.send({ ...ball, contactMeshes: { 'sphere.obj': 'v 0 0 0' as unknown as Uint8Array } });
    expect(h.of('error').at(-1)!.message).toBe(
      'openModel.contactMeshes["sphere.obj"]: must be a file\'s bytes (a Uint8Array), got "v 0 0 0"',
    );
    // A mesh that is no contact mesh (open): refused with the file's reason.
    const open1 = new TextEncoder().encode('v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n');
    await h.send({ ...ball, contactMeshes: { 'sphere.obj': open1 } });
    expect(h.of('error').at(-1)!.message).toMatch(
      /ContactMesh 'sphere': sphere\.obj: the edge from vertex \d to \d has one face only/,
    );
    expect(h.host.openModelName).toBe('arm26.osim');
    // Sent by its base name: opened, and 25 steps are the CLI's doubles; a restart keeps the mesh.
    await h.send({
      ...ball,
      contactMeshes: { 'sphere.obj': new Uint8Array(readFileSync(contact('sphere.obj'))) },
    });
    expect(h.host.openModelName).toBe('BouncingBallModelEF.osim');
    await h.host.receive({ type: 'step', count: 25 });
    const frame = () =>
      h.sent.filter((m) => m.type === 'frame').at(-1) as Extract<FromWorker, { type: 'frame' }>;
    const dt = h.of('ready').at(-1)!.layout.dt;
    const last = (await cliRun(path, {}, 25 * dt, ['--pelvis', 'free'])).rows.at(-1)!;
    // The springs push the half-sunk ball up.
    expect(last[5]).toBeGreaterThan(1e-3);
    expect([...frame().frame.coordinates]).toEqual(last.slice(1));
    await h.send({
      type: 'restart',
      run: { config: { ...config, pelvis: 'free' }, excitations: {}, stopAt: null },
    });
    await h.host.receive({ type: 'step', count: 25 });
    expect([...frame().frame.coordinates]).toEqual(last.slice(1));
  });
});
