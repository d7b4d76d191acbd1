// `run --model PATH`: any model file simulated body for body, every model coordinate a column.
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import type { RunResult } from '../../../src/host/cli/run.ts';
import { cli, cliJson } from '../../helpers/cli.ts';

const GAIT2354 = fileURLToPath(
  new URL('../../fixtures/opensim/models/gait2354_simbody.json', import.meta.url),
);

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
      [['--pelvis', 'free'], /--pelvis free: a model run with --model has no ground contact yet/],
      [['--preset', 'seed'], /--preset is for the project's gait2392 ragdoll/],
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
});
