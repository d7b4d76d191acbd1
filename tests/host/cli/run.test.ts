// The `run` and `bench` commands of `npm run -s sim --`.
import { describe, expect, it } from 'vitest';
import type { RunResult } from '../../../src/host/cli/run.ts';
import { cli, cliJson } from '../../helpers/cli.ts';

describe('sim CLI: run', () => {
  it('prints every ragdoll coordinate by OpenSim name, sampled every sample-dt', async () => {
    const out = await cliJson<RunResult>(
      'run',
      '--activations',
      '{"semimem_r": 0.5, "semiten_r": 0.5, "bifemlh_r": 0.5, "bifemsh_r": 0.5}',
      '--duration',
      '0.4',
      '--preset',
      'opensim',
      '--pelvis',
      'fixed',
      '--sample-dt',
      '0.1',
    );
    expect(out.columns[0]).toBe('time');
    for (const c of [
      'pelvis_ty',
      'hip_flexion_r',
      'knee_angle_r',
      'ankle_angle_l',
      'lumbar_extension',
      'elbow_flex_l',
    ]) {
      expect(out.columns).toContain(c);
    }
    expect(out.rows.map((row) => Number(row[0]!.toFixed(6)))).toEqual([0, 0.1, 0.2, 0.3, 0.4]);
    for (const row of out.rows) expect(row).toHaveLength(out.columns.length);
    expect(out.steps).toBe(200);
    expect(out.real_time_factor).toBeCloseTo(0.4 / out.wall_s, 6);
    // The hamstrings flex the right knee (negative), the left stays near straight.
    const knee = out.columns.indexOf('knee_angle_r');
    const kneeL = out.columns.indexOf('knee_angle_l');
    expect(out.rows.at(-1)![knee]!).toBeLessThan(-0.5);
    expect(Math.abs(out.rows.at(-1)![kneeL]!)).toBeLessThan(0.1);
  });

  it.each([
    [['--activations', '{"no_such_muscle": 1}'], "error: --activations: unknown muscle 'no_such_muscle'\n"],
    [['--activations', '{"sar_r": 2}'], 'error: --activations.sar_r must be a number in [0, 1]\n'],
    [['--pelvis', 'floating'], "error: --pelvis must be one of fixed|free, got 'floating'\n"],
    [['--feet', 'flat'], "error: --feet must be one of hinge|subtalar, got 'flat'\n"],
    [
      ['--sample-dt', '0.003'],
      'error: --sample-dt must be a whole multiple of the physics step 0.002 s, got 0.003\n',
    ],
    [['--activations', '{"sar_r": -0.1}'], 'error: --activations.sar_r must be a number in [0, 1]\n'],
    [
      ['--duration', '1e9'],
      'error: --duration 1e9 s at --sample-dt 0.01 s would be 1e11 rows; the limit is 500000 rows (about 310 MB of JSON)\n',
    ],
    [
      ['--duration', '1e300', '--sample-dt', '0.1'],
      'error: --duration 1e300 s at --sample-dt 0.1 s would be 1e301 rows; the limit is 500000 rows (about 310 MB of JSON)\n',
    ],
    [
      ['--duration', '5000', '--sample-dt', '1'],
      'error: --duration 5000 s at the 0.002 s physics step would be 2500000 steps; the limit is 1800000 steps (1 h simulated)\n',
    ],
    [['--duration', '0.0009'], 'error: --duration 0.0009 s is shorter than one physics step (0.002 s)\n'],
    ...['0', '-1', 'NaN', 'Infinity', '1e999', '0x10', '', ' ', '2s'].map((v): [string[], string] => [
      ['--duration', v],
      `error: --duration must be a finite positive number, got '${v}'\n`,
    ]),
    ...['0', '-0.01', 'NaN', '-Infinity'].map((v): [string[], string] => [
      ['--sample-dt', v],
      `error: --sample-dt must be a finite positive number, got '${v}'\n`,
    ]),
  ])('exits 2 with a one-line reason on bad input %j', async (args, message) => {
    const r = await cli('run', '--duration', '0.01', ...args);
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr).toBe(message);
  });

  it('runs on subtalar feet under --feet subtalar: the subtalar coordinates are columns, and the .sto holds them', async () => {
    const args = ['run', '--activations', '{"per_long_r": 1}', '--duration', '0.2', '--sample-dt', '0.1'];
    const out = await cliJson<RunResult>(...args, '--feet', 'subtalar');
    const hinge = await cliJson<RunResult>(...args);
    expect(hinge.columns).not.toContain('subtalar_angle_r');
    const right = out.columns.indexOf('subtalar_angle_r');
    expect(right).toBeGreaterThan(0);
    const last = out.rows.at(-1)![right]!;
    // Peroneus longus everts the hanging foot (subtalar angle negative, OpenSim's sign) to its -20 deg limit.
    expect(last).toBeLessThan(-0.34);
    const sto = (await cli(...args, '--feet', 'subtalar', '--format', 'sto')).stdout.trim().split('\n');
    const labels = sto[sto.indexOf('endheader') + 1]!.split('\t');
    const value = labels.indexOf('/jointset/subtalar_r/subtalar_angle_r/value');
    expect(Number(sto.at(-1)!.split('\t')[value])).toBe(last);
  });

  it('says on stderr when it rounds the duration to whole steps, stdout staying clean JSON', async () => {
    const r = await cli('run', '--duration', '0.003', '--sample-dt', '0.002');
    expect(r.code).toBe(0);
    expect(r.stderr).toBe(
      'warning: --duration 0.003 s is not a whole number of 0.002 s physics steps: ran 2 steps (0.004 s)\n',
    );
    const out = JSON.parse(r.stdout) as RunResult;
    expect(out.steps).toBe(2);
    expect(out.rows).toHaveLength(3);
  });
});

describe('sim CLI: --muscle-model', () => {
  const args = ['--activations', '{"sar_r": 0.5, "grac_r": 0.5}', '--duration', '0.3', '--sample-dt', '0.3'];
  it('run: each muscle model moves the body its own way, the same way every time', async () => {
    const knee = async (model: string) => {
      const out = await cliJson<RunResult>('run', ...args, '--muscle-model', model);
      return out.rows.at(-1)![out.columns.indexOf('knee_angle_r')]!;
    };
    const thelen = await knee('thelen');
    const base = await cliJson<RunResult>('run', ...args);
    expect(base.rows.at(-1)![base.columns.indexOf('knee_angle_r')]).toBe(thelen);
    const millard = await knee('millard');
    const degroote = await knee('degroote');
    expect(new Set([thelen, millard, degroote]).size).toBe(3);
    expect(await knee('millard')).toBe(millard);
    expect(await knee('degroote')).toBe(degroote);
  });

  it.each(['run', 'reach', 'bench'])('%s refuses an unknown muscle model in one line', async (command) => {
    const r = await cli(
      command,
      ...(command === 'reach' ? ['--target', '{}'] : []),
      '--muscle-model',
      'hill',
    );
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr).toBe("error: --muscle-model must be one of thelen|millard|degroote, got 'hill'\n");
  });

  it('bench names the muscle model it ran', async () => {
    const r = await cli('bench', '--seconds', '0.1', '--warmup', '0.1', '--muscle-model', 'degroote');
    expect(r.code).toBe(0);
    expect(r.stdout).toContain('92 degroote muscles at 0.3');
  });
});

describe('sim CLI: bench', () => {
  it('--stand true times the standing controller with the pelvis free; another value is refused', async () => {
    const r = await cli('bench', '--seconds', '0.1', '--warmup', '0.1', '--stand', 'true');
    expect(r.code).toBe(0);
    expect(r.stdout).toContain('standing (pelvis free, hinge feet) under the pose controller');
    // Standing, the controller's ticks get their own figure in the split.
    expect(r.stdout).toMatch(
      /^us_per_step=[\d.]+ physics=[\d.]+ rapier=[\d.]+ muscles=[\d.]+ control=[\d.]+ muscle_share/m,
    );
    expect(r.stdout).toMatch(
      /^blocks_rtf=[\d.]+\/[\d.]+\/[\d.]+ \(10 blocks of 0\.01 s: min\/median\/max\)$/m,
    );
    expect(r.stdout.trim().split('\n').at(-1)).toMatch(/^rtf=[\d.]+$/);
    const bad = await cli('bench', '--stand', 'yes');
    expect(bad.code).toBe(2);
    expect(bad.stderr).toBe("error: --stand must be one of true|false, got 'yes'\n");
  });

  it('--feet subtalar stands it on subtalar feet; another value is refused', async () => {
    const args = ['bench', '--seconds', '0.1', '--warmup', '0.1', '--stand', 'true', '--feet'];
    const r = await cli(...args, 'subtalar');
    expect(r.code).toBe(0);
    expect(r.stdout).toContain('standing (pelvis free, subtalar feet) under the pose controller');
    const bad = await cli(...args, 'flat');
    expect(bad.code).toBe(2);
    expect(bad.stderr).toBe("error: --feet must be one of hinge|subtalar, got 'flat'\n");
  });

  it('--balance qp times the whole-body QP standing; without --stand true, or another value, it is refused', async () => {
    const args = ['bench', '--seconds', '0.1', '--warmup', '0.1', '--balance'];
    const r = await cli(...args, 'qp', '--stand', 'true');
    expect(r.code).toBe(0);
    expect(r.stdout).toContain('under the pose controller (the whole-body QP, a tick every');
    const fixed = await cli(...args, 'qp');
    expect(fixed.code).toBe(2);
    expect(fixed.stderr).toBe('error: --balance: applies standing (--stand true)\n');
    const bad = await cli(...args, 'pid', '--stand', 'true');
    expect(bad.code).toBe(2);
    expect(bad.stderr).toBe("error: --balance must be one of stance|qp, got 'pid'\n");
  });

  it('prints steps per second, the physics/muscle split, and rtf= last', async () => {
    const r = await cli('bench', '--seconds', '0.2', '--warmup', '0.1');
    expect(r.code).toBe(0);
    const lines = r.stdout.trim().split('\n');
    expect(lines.some((l) => /^steps_per_s=\d+$/.test(l))).toBe(true);
    expect(
      lines.some((l) =>
        /^us_per_step=[\d.]+ physics=[\d.]+ rapier=[\d.]+ muscles=[\d.]+ muscle_share=[\d.]+%$/.test(l),
      ),
    ).toBe(true);
    expect(lines.at(-1)).toMatch(/^rtf=[\d.]+$/);
  });

  it.each([
    [['--seconds', '0'], "error: --seconds must be a finite positive number, got '0'\n"],
    [['--seconds', 'Infinity'], "error: --seconds must be a finite positive number, got 'Infinity'\n"],
    [['--warmup', '0'], "error: --warmup must be a finite positive number, got '0'\n"],
    [['--warmup', '-5'], "error: --warmup must be a finite positive number, got '-5'\n"],
    [['--seconds', '0.0005'], 'error: --seconds 0.0005 s is shorter than one physics step (0.002 s)\n'],
    [
      ['--seconds', '3000', '--warmup', '1000'],
      'error: --warmup 1000 s + --seconds 3000 s at the 0.002 s physics step would be 2000000 steps; the limit is 1800000 steps (1 h simulated)\n',
    ],
    [
      ['--seconds', '1e12'],
      'error: --warmup 20 s + --seconds 1e12 s at the 0.002 s physics step would be 5e14 steps; the limit is 1800000 steps (1 h simulated)\n',
    ],
  ])('refuses %j before running, with a one-line reason', async (args, message) => {
    const r = await cli('bench', ...args);
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr).toBe(message);
  });
});
