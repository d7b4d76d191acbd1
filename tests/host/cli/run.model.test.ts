// `run --model PATH`: any model file simulated body for body, every model coordinate a column.
import { mkdirSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import type { RunResult } from '../../../src/host/cli/run.ts';
import { cli, cliJson } from '../../helpers/cli.ts';
import { customAxes, syntheticModel } from '../../helpers/syntheticModel.ts';

const GAIT2354 = fileURLToPath(
  new URL('../../fixtures/opensim/models/gait2354_simbody.json', import.meta.url),
);

/** m: the Millard tug of war's block at 2 s against OpenSim's last-0.5 s mean (measured 2.2e-10). */
const TUG_MILLARD_M = 1e-9;

describe('sim CLI: run --model', () => {
  it('runs gait2354 with its root held, every coordinate of the file by name', async () => {
    const out = await cliJson<RunResult>(
      'run',
      '--model',
      GAIT2354,
      '--pelvis',
      'fixed',
      '--activations',
      '{"soleus_r": 0.6}',
      '--duration',
      '0.2',
      '--sample-dt',
      '0.1',
    );
    expect(out.columns.slice(0, 4)).toEqual(['time', 'pelvis_tilt', 'pelvis_list', 'pelvis_rotation']);
    expect(out.columns).toHaveLength(24);
    expect(out.rows.map((r) => Number(r[0]!.toFixed(6)))).toEqual([0, 0.1, 0.2]);
    const ty = out.columns.indexOf('pelvis_ty');
    for (const row of out.rows) expect(row[ty]).toBe(0.95);
    expect(out.rows.at(-1)![out.columns.indexOf('ankle_angle_r')]!).toBeLessThan(-0.05);
  });

  it('lets a root the file leaves free fall, and refuses what it cannot run, in one line', async () => {
    const out = await cliJson<RunResult>(
      'run',
      '--model',
      GAIT2354,
      '--duration',
      '0.1',
      '--sample-dt',
      '0.1',
    );
    const ty = out.columns.indexOf('pelvis_ty');
    // Free fall: 0.95 - g t^2 / 2 at 0.1 s (0.049 m).
    expect(out.rows.at(-1)![ty]!).toBeCloseTo(0.95 - 0.5 * 9.80665 * 0.01, 2);
    for (const [args, message] of [
      [['--preset', 'seed'], /--preset is for the project's gait2392 ragdoll/],
      [['--feet', 'subtalar'], /--feet is for the project's gait2392 ragdoll/],
      [['--activations', '{"nope": 1}'], /--activations: unknown muscle 'nope'/],
    ] as const) {
      const r = await cli('run', '--model', GAIT2354, ...args);
      expect(r.code).toBe(2);
      expect(r.stderr).toMatch(message);
      expect(r.stderr.trim().split('\n')).toHaveLength(1);
    }
    const missing = await cli('run', '--model', '/nonexistent.osim');
    expect(missing.stderr).toMatch(/--model: cannot read '\/nonexistent.osim': ENOENT/);
  });

  it('stops a run that diverges with when and which body, in one line', async () => {
    // arm26 with a 1e6 N m elbow motor at full control: the arm turns past any body's motion within two steps.
    const arm26 = readFileSync(
      fileURLToPath(new URL('../../../e2e/fixtures/arm26/arm26.osim', import.meta.url)),
      'utf8',
    );
    const spinner = arm26.replace(
      '<ForceSet name="forceset">\n\t\t\t<objects>',
      '<ForceSet name="forceset">\n\t\t\t<objects>\n<CoordinateActuator name="elbow_motor"><coordinate>r_elbow_flex</coordinate><optimal_force>1000000</optimal_force></CoordinateActuator>',
    );
    expect(spinner).not.toBe(arm26);
    const file = join(mkdtempSync(join(tmpdir(), 'musclepose-')), 'spinner.osim');
    writeFileSync(file, spinner);
    const r = await cli(
      'run',
      '--model',
      file,
      '--activations',
      '{"elbow_motor": 1}',
      '--duration',
      '0.1',
      '--sample-dt',
      '0.1',
    );
    expect(r.code).toBe(1);
    expect(r.stderr).toMatch(
      /^error: the simulation diverged at t = 0\.004 s: body r_humerus turns at \d+ rad\/s/,
    );
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
  });

  it('--pelvis free puts a floating root on the ground; a root that does not float is refused', async () => {
    const out = await cliJson<RunResult>(
      'run',
      '--model',
      GAIT2354,
      '--pelvis',
      'free',
      '--duration',
      '0.6',
      '--sample-dt',
      '0.3',
    );
    const ty = out.columns.indexOf('pelvis_ty');
    // Free fall would put the pelvis 1.77 m down at 0.6 s (-0.82 m); on the ground (at -0.064 m, under the
    // feet at the start) the body collapses onto it instead.
    expect(out.rows.at(-1)![ty]!).toBeGreaterThan(-0.064);
    expect(out.rows.at(-1)![ty]!).toBeLessThan(0.9);
    const tug = fileURLToPath(new URL('../../fixtures/opensim/models/Tug_of_War.json', import.meta.url));
    const r = await cli('run', '--model', tug, '--pelvis', 'free');
    expect(r.code).toBe(2);
    expect(r.stderr).toMatch(/--pelvis free: .*Tug_of_War.json's root does not float/);
  });

  it("runs a model's Millard2012EquilibriumMuscles: the tug of war's block where OpenSim holds it", async () => {
    const out = await cliJson<RunResult>(
      'run',
      '--model',
      fileURLToPath(new URL('../../fixtures/opensim/models/Tug_of_War_Millard.json', import.meta.url)),
      '--activations',
      '{"RightMuscle": 0.6, "LeftMuscle": 0.1}',
      '--duration',
      '2',
      '--sample-dt',
      '0.5',
    );
    expect(out.columns).toEqual(['time', 'block_tz']);
    // OpenSim 4.6's mean over the last 0.5 s (forward_models.json tug_of_war_millard): -0.0385318 m.
    expect(Math.abs(out.rows.at(-1)![1]! - -0.03853178418398692)).toBeLessThan(TUG_MILLARD_M);
  });

  it("takes a CoordinateActuator's control by name within its bounds", async () => {
    const model = {
      ...syntheticModel({
        bodies: [{ name: 'block', mass: 2, massCenter: [0, 0, 0], inertia: [0.1, 0.1, 0.1, 0, 0, 0] }],
        joints: [
          {
            name: 'rail',
            type: 'CustomJoint',
            parent: 'ground',
            child: 'block',
            parentFrame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
            childFrame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
            spatialTransform: customAxes([
              null,
              null,
              null,
              null,
              { coordinate: 'y', function: { type: 'linear', coefficients: [1, 0] } },
            ]),
          },
        ],
        coordinates: [
          {
            name: 'y',
            joint: 'rail',
            motionType: 'translational',
            defaultValue: 0,
            range: [-1, 1],
            clamped: false,
            locked: false,
          },
        ],
      }),
      source: { file: 'lift.osim', modelName: 'lift' },
      actuators: [{ name: 'lift', coordinate: 'y', optimalForce: 19.6133, minControl: -1, maxControl: 2 }],
    };
    const file = join(mkdtempSync(join(tmpdir(), 'musclepose-')), 'lift.json');
    writeFileSync(file, JSON.stringify(model));
    // 19.6133 N holds the 2 kg block up (2 g): it stays; at control 2 it rises at g.
    const still = await cliJson<RunResult>(
      'run',
      '--model',
      file,
      '--activations',
      '{"lift": 1}',
      '--duration',
      '0.5',
      '--sample-dt',
      '0.5',
    );
    expect(Math.abs(still.rows.at(-1)![1]!)).toBeLessThan(1e-9);
    const up = await cliJson<RunResult>(
      'run',
      '--model',
      file,
      '--activations',
      '{"lift": 2}',
      '--duration',
      '0.5',
      '--sample-dt',
      '0.5',
    );
    expect(up.rows.at(-1)![1]!).toBeCloseTo(0.5 * 9.80665 * 0.25, 2);
    const bad = await cli('run', '--model', file, '--activations', '{"lift": 3}');
    expect(bad.code).toBe(2);
    expect(bad.stderr).toMatch(
      /--activations.lift must be a number in \[-1, 2\] \(the CoordinateActuator's control bounds\)/,
    );
  });

  it("takes body actuators' controls by name, within their bounds", async () => {
    const file = fileURLToPath(new URL('../../fixtures/opensim/forces/body_actuators.osim', import.meta.url));
    const run = (activations: string) =>
      cliJson<RunResult>(
        'run',
        '--model',
        file,
        '--activations',
        activations,
        '--duration',
        '0.1',
        '--sample-dt',
        '0.1',
      );
    const still = await run('{}');
    const pushed = await run('{"hip_torque": 1, "push_global": 0.5}');
    expect(pushed.columns).toEqual(['time', 'thigh_q', 'shank_q', 'sled_x']);
    // 8 N m about the hip and 10 N on the thigh turn it off the path it falls alone.
    expect(Math.abs(pushed.rows[1]![1]! - still.rows[1]![1]!)).toBeGreaterThan(0.01);
    const bad = await cli('run', '--model', file, '--activations', '{"push_global": 0.6}');
    expect(bad.code).toBe(2);
    expect(bad.stderr).toMatch(
      /--activations.push_global must be a number in \[-0.5, 0.5\] \(the PointActuator's control bounds\)/,
    );
  });

  it("reads an ElasticFoundationForce's mesh beside the model or in its Geometry folder, and names one missing", async () => {
    const contact = (f: string) =>
      fileURLToPath(new URL(`../../fixtures/opensim/contact/${f}`, import.meta.url));
    const dir = mkdtempSync(join(tmpdir(), 'musclepose-ef-'));
    const model = join(dir, 'BouncingBallModelEF.osim');
    writeFileSync(model, readFileSync(contact('BouncingBallModelEF.osim')));
    const args = ['run', '--model', model, '--duration', '0.02', '--sample-dt', '0.01'] as const;
    const missing = await cli(...args);
    expect(missing.code).toBe(2);
    expect(missing.stderr.trim()).toBe(
      `error: --model ${model}: ContactMesh 'sphere': its mesh file 'sphere.obj' is neither in ${dir} nor in its Geometry folder`,
    );
    mkdirSync(join(dir, 'Geometry'));
    writeFileSync(join(dir, 'Geometry', 'sphere.obj'), readFileSync(contact('sphere.obj')));
    const inGeometry = await cliJson<RunResult>(...args);
    writeFileSync(join(dir, 'sphere.obj'), readFileSync(contact('sphere.obj')));
    const beside = await cliJson<RunResult>(...args);
    expect(beside.rows).toEqual(inGeometry.rows);
    // --pelvis free: a model with contact forces of its own stands on them, no contact boxes added.
    expect((await cliJson<RunResult>(...args, '--pelvis', 'free')).rows).toEqual(beside.rows);
    // The ball starts half in its floor: the springs push it up.
    expect(beside.rows.at(-1)![beside.columns.indexOf('ball_ty')]!).toBeGreaterThan(1e-3);
  });
});
