// `npm run -s sim -- reach`: the pose controller from the command line.
import { writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import type { ReachResult } from '../../../src/host/cli/reach.ts';
import { poseCoordinates } from '../../../src/model/ragdoll/poseCoordinates.ts';
import { buildRagdollSpec } from '../../../src/model/ragdoll/spec.ts';
import { splitStance } from '../../../src/model/ragdoll/standing.ts';
import { cli, cliJson } from '../../helpers/cli.ts';
import { loadRepoModel } from '../../helpers/model.ts';

describe('sim CLI: reach', () => {
  it("prints run's JSON plus the held targets and the final excitations", async () => {
    const file = join(tmpdir(), `reach-target-${process.pid}.json`);
    writeFileSync(file, JSON.stringify({ knee_angle_r: -1.05 }));
    const out = await cliJson<ReachResult>(
      'reach',
      '--target',
      file,
      '--duration',
      '1.5',
      '--preset',
      'seed',
      '--pelvis',
      'fixed',
      '--sample-dt',
      '0.5',
    );
    expect(out.rows.map((row) => Number(row[0]!.toFixed(6)))).toEqual([0, 0.5, 1, 1.5]);
    expect(out.steps).toBe(750);
    expect(Object.keys(out.targets)).toHaveLength(13);
    expect(out.targets.knee_angle_r).toBe(-1.05);
    expect(out.targets.hip_flexion_r).toBeCloseTo(0, 6);
    expect(Object.keys(out.final_excitations)).toHaveLength(92);
    // On the fixed pelvis the standing controller says nothing.
    expect(out.notices).toEqual([]);
    // The hamstrings hold the flexed knee.
    expect(out.final_excitations.bifemsh_r!).toBeGreaterThan(0.05);
    const knee = out.columns.indexOf('knee_angle_r');
    expect(Math.abs(out.rows.at(-1)![knee]! - -1.05)).toBeLessThan((3 * Math.PI) / 180);
  });

  it("prints the standing controller's notices with their times: one leg on hinge feet waits and says why", async () => {
    const out = await cliJson<ReachResult>(
      'reach',
      '--target',
      '{"hip_flexion_r": 0.7854, "knee_angle_r": -1.0472}',
      '--duration',
      '3.5',
      '--pelvis',
      'free',
      '--balance',
      'stance',
      '--sample-dt',
      '3.5',
    );
    expect(out.notices).toHaveLength(1);
    // Said after the shift's 3 s timeout.
    expect(out.notices[0]!.t).toBeGreaterThan(3);
    expect(out.notices[0]!.message).toMatch(
      /^cannot bring the centre of mass over the left foot to lift the other \(8\.4 cm away after 3 s\): .*\(subtalar joints held\)/,
    );
  });

  it('stands on its feet with the pelvis free, a push at the pelvis survived, the COM in three columns', async () => {
    const out = await cliJson<ReachResult>(
      'reach',
      '--target',
      '{}',
      '--pelvis',
      'free',
      '--duration',
      '2',
      '--sample-dt',
      '0.1',
      '--push',
      '[{"t": 0.5, "duration": 0.1, "body": "pelvis", "force": [150, 0, 0]}]',
    );
    expect(out.columns.slice(-3)).toEqual(['com_x', 'com_y', 'com_z']);
    const y = out.columns.indexOf('com_y');
    const x = out.columns.indexOf('com_x');
    const first = out.rows[0]!;
    for (const row of out.rows) expect(row[y]!).toBeGreaterThan(0.98 * first[y]!);
    // The 15 N s push moved the COM forward, and the body brought it back.
    const peak = Math.max(...out.rows.map((r) => r[x]! - first[x]!));
    expect(peak).toBeGreaterThan(0.005);
    expect(Math.abs(out.rows.at(-1)![x]! - first[x]!)).toBeLessThan(0.01);
  });

  it('balances with the whole-body QP under --balance qp: it stands, by other excitations than the stance', async () => {
    const args = ['reach', '--target', '{}', '--pelvis', 'free', '--duration', '1', '--sample-dt', '0.5'];
    const qp = await cliJson<ReachResult>(...args, '--balance', 'qp');
    const stance = await cliJson<ReachResult>(...args, '--balance', 'stance');
    const y = qp.columns.indexOf('com_y');
    for (const row of qp.rows) expect(row[y]!).toBeGreaterThan(0.98 * qp.rows[0]![y]!);
    const differ = Object.keys(qp.final_excitations).filter(
      (m) => Math.abs(qp.final_excitations[m]! - stance.final_excitations[m]!) > 1e-3,
    );
    expect(differ.length).toBeGreaterThan(10);
  });

  it('stands on subtalar feet under --feet subtalar: the subtalar coordinates are columns and targets, and roll', async () => {
    const oneLeg = '{"hip_flexion_r": 0.7854, "knee_angle_r": -1.0472}';
    const args = ['reach', '--target', oneLeg, '--pelvis', 'free', '--duration', '1', '--sample-dt', '0.5'];
    const subtalar = await cliJson<ReachResult>(...args, '--feet', 'subtalar');
    const hinge = await cliJson<ReachResult>(...args, '--feet', 'hinge');
    for (const name of ['subtalar_angle_r', 'subtalar_angle_l']) {
      expect(subtalar.columns).toContain(name);
      expect(hinge.columns).not.toContain(name);
      expect(Object.keys(subtalar.targets)).toContain(name);
    }
    // The shift onto the left foot has begun on the subtalar joints (measured at 1 s: the left one -0.69 deg, the
    // COM 9.1 cm to the left, z being to the right).
    const left = subtalar.columns.indexOf('subtalar_angle_l');
    expect(subtalar.rows.at(-1)![left]! - subtalar.rows[0]![left]!).toBeLessThan(-0.01);
    const z = subtalar.columns.indexOf('com_z');
    expect(subtalar.rows.at(-1)![z]! - subtalar.rows[0]![z]!).toBeLessThan(-0.01);
    const y = subtalar.columns.indexOf('com_y');
    for (const row of subtalar.rows) expect(row[y]!).toBeGreaterThan(0.95 * subtalar.rows[0]![y]!);
    // Without --feet the feet are the hinge ones, the same doubles.
    expect(await cliJson<ReachResult>(...args)).toMatchObject({ columns: hinge.columns, rows: hinge.rows });
  });

  it('starts with the right foot --stride metres ahead: the split stance of standing.ts', async () => {
    const stride = await cliJson<ReachResult>(
      'reach',
      '--target',
      '{}',
      '--pelvis',
      'free',
      '--stride',
      '0.3',
      '--duration',
      '0.01',
      '--sample-dt',
      '0.01',
    );
    const model = loadRepoModel();
    const split = splitStance(model, buildRagdollSpec(model), 0.3);
    for (const name of ['hip_flexion_r', 'hip_flexion_l', 'knee_angle_r', 'ankle_angle_r', 'ankle_angle_l']) {
      // Rapier holds the bodies' poses in single precision (measured: 2e-8 rad off).
      expect(stride.rows[0]![stride.columns.indexOf(name)]).toBeCloseTo(split[name]!, 7);
    }
  });

  it.each([
    [
      ['--target', '{}', '--pelvis', 'free', '--stride', '0.7'],
      "error: --stride must be a number of metres in -0.5..0.5, got '0.7'\n",
    ],
    [
      ['--target', '{}', '--pelvis', 'free', '--stride', 'long'],
      "error: --stride must be a number of metres in -0.5..0.5, got 'long'\n",
    ],
    [
      ['--target', '{}', '--stride', '0.3'],
      'error: --stride: the pelvis is fixed (a stride is where the feet stand, with --pelvis free)\n',
    ],
    [
      ['--target', '{}', '--pelvis', 'free', '--feet', 'flat'],
      "error: --feet must be one of hinge|subtalar, got 'flat'\n",
    ],
    [
      ['--target', '{}', '--pelvis', 'free', '--balance', 'lean'],
      "error: --balance must be one of stance|qp, got 'lean'\n",
    ],
    [
      ['--target', '{}', '--balance', 'qp'],
      'error: --balance: the pelvis is fixed (balance applies with --pelvis free)\n',
    ],
    [
      ['--target', '{"elbow_flex_r": 1}'],
      "error: --target: 'elbow_flex_r' is not a muscle-driven coordinate",
    ],
    [
      ['--target', '{"knee_angle_r": "bent"}'],
      'error: --target.knee_angle_r must be a finite number (radians)\n',
    ],
    [
      ['--target', '[1]'],
      'error: --target must be a JSON object mapping coordinate names to angles in radians\n',
    ],
    [[], 'error: missing required flag --target\n'],
    [
      ['--target', '{}', '--pelvis', 'floating'],
      "error: --pelvis must be one of fixed|free, got 'floating'\n",
    ],
    [
      ['--target', '{}', '--push', '[{"t": 0, "duration": 0.1, "body": "pelvis", "force": [1, 0, 0]}]'],
      'error: --push: the pelvis is fixed (push it with --pelvis free)\n',
    ],
    [
      [
        '--target',
        '{}',
        '--pelvis',
        'free',
        '--push',
        '[{"t": 0, "duration": 0.1, "body": "hand", "force": [1, 0, 0]}]',
      ],
      "error: --push: unknown body 'hand' (expected one of pelvis,",
    ],
    [
      ['--target', '{}', '--push', '[{"t": 0, "duration": 0, "body": "torso", "force": [1, 0, 0]}]'],
      'error: --push[0].duration must be a positive number of seconds up to 10, got 0\n',
    ],
    [
      ['--target', '{}', '--push', '[{"t": 5, "duration": 0.1, "body": "torso", "force": [1, 0, 0]}]'],
      'error: --push[0].t must be a time in seconds within the run (0..0.01), got 5\n',
    ],
    [
      ['--target', '{}', '--push', '[{"t": 0, "duration": 0.1, "body": "torso", "force": [1, 0]}]'],
      'error: --push[0].force must be [fx, fy, fz] in newtons, each finite and at most 100000 in size\n',
    ],
    [
      ['--target', '{}', '--push', '{"t": 0}'],
      'error: --push must be a JSON array of {"t", "duration", "body", "force": [fx, fy, fz]}\n',
    ],
    [
      ['--target', '{"knee_angle_r": -1}', '--duration', '7200', '--sample-dt', '10'],
      'error: --duration 7200 s at the 0.002 s physics step would be 3600000 steps; the limit is 1800000 steps (1 h simulated)\n',
    ],
    [
      ['--target', '{"knee_angle_r": -1}', '--duration', '1e9'],
      'error: --duration 1e9 s at --sample-dt 0.01 s would be 1e11 rows; the limit is 500000 rows (about 310 MB of JSON)\n',
    ],
    [
      ['--target', '{"knee_angle_r": -1}', '--duration', '-3'],
      "error: --duration must be a finite positive number, got '-3'\n",
    ],
    [
      ['--target', '{"knee_angle_r": -1}', '--sample-dt', 'NaN'],
      "error: --sample-dt must be a finite positive number, got 'NaN'\n",
    ],
  ])('exits 2 with a one-line reason on bad input %j', async (args, message) => {
    const r = await cli('reach', '--duration', '0.01', ...args);
    expect(r.code).toBe(2);
    expect(r.stderr.startsWith(message)).toBe(true);
    expect(r.stderr.split('\n')).toHaveLength(2);
    expect(r.stdout).toBe('');
  });

  it('says on stderr which targets it clamped to their range (rad and deg), stdout staying clean JSON', async () => {
    const r = await cli(
      'reach',
      '--target',
      '{"knee_angle_r": -5, "hip_flexion_r": 3, "ankle_angle_r": 0.1}',
      '--duration',
      '0.02',
    );
    expect(r.code).toBe(0);
    expect(r.stderr).toBe(
      [
        'warning: --target.knee_angle_r -5 rad (-286.5 deg) is outside its range -2.0944..0.1745 rad (-120..10 deg); held at -2.0944 rad (-120 deg)',
        'warning: --target.hip_flexion_r 3 rad (171.9 deg) is outside its range -2.0944..2.0944 rad (-120..120 deg); held at 2.0944 rad (120 deg)',
        '',
      ].join('\n'),
    );
    const out = JSON.parse(r.stdout) as ReachResult;
    // Held at the very ends of the ranges the page's sliders have.
    const ranges = new Map(poseCoordinates(loadRepoModel()).map((c) => [c.name, c.range]));
    expect(out.targets.knee_angle_r).toBe(ranges.get('knee_angle_r')![0]);
    expect(out.targets.hip_flexion_r).toBe(ranges.get('hip_flexion_r')![1]);
    expect(out.targets.ankle_angle_r).toBe(0.1);
  });
});
