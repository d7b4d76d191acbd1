import { execFile } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { promisify } from 'node:util';
import { describe, expect, it } from 'vitest';
import { cli } from '../../helpers/cli.ts';

const root = fileURLToPath(new URL('../../..', import.meta.url));

describe('sim CLI', () => {
  it('as a process, prints geometry JSON on stdout only and exits 0', async () => {
    const { stdout, stderr } = await promisify(execFile)(
      'npx',
      ['tsx', 'src/host/cli/main.ts', 'geometry', '--poses', '[{"knee_angle_r": -1.0}]'],
      { cwd: root },
    );
    expect(stderr).toBe('');
    const out = JSON.parse(stdout) as { muscles: Record<string, { length: number }> }[];
    expect(out).toHaveLength(1);
    expect(Object.keys(out[0]!.muscles)).toHaveLength(92);
  });

  it('as a process, exits 2 with a one-line reason on bad input', async () => {
    const run = promisify(execFile)('npx', ['tsx', 'src/host/cli/main.ts', 'geometry'], { cwd: root });
    await expect(run).rejects.toMatchObject({
      code: 2,
      stdout: '',
      stderr: 'error: missing required flag --poses\n',
    });
  });

  it('reports pose geometry for every muscle, defaults for missing coordinates', async () => {
    const r = await cli('geometry', '--poses', '[{"knee_angle_r": -1.0}, {}]');
    expect(r.code).toBe(0);
    const [bent, rest] = JSON.parse(r.stdout) as { muscles: Record<string, { length: number }> }[];
    // The hamstring shortens when the knee flexes.
    expect(bent!.muscles.semimem_r!.length).toBeLessThan(rest!.muscles.semimem_r!.length - 0.02);
    expect(bent!.muscles.semimem_l!.length).toBe(rest!.muscles.semimem_l!.length);
  });

  it.each([
    [['geometry', '--poses', '[{"knee_angl": 1}]'], "unknown coordinate 'knee_angl'"],
    [['geometry', '--poses', '[{"knee_angle_r": "a"}]'], 'finite number'],
    [['geometry', '--poses', '{"knee_angle_r": 1}'], 'JSON array'],
    [['geometry', '--poses', '[{'], 'invalid JSON'],
    [['geometry', '--poses', '/no/such/file.json'], 'cannot read'],
    [['geometry', '--pose', '[]'], 'unknown flag --pose'],
    [['geometry', '--poses'], 'needs a value'],
    [['nonsense'], "unknown command 'nonsense'"],
    [
      ['geometry', '--poses', `[${'{},'.repeat(20_000)}{}]`],
      'error: --poses has 20001 poses; the limit is 20000 poses (about 320 MB of JSON)\n',
    ],
  ])('rejects bad input %j with a one-line reason', async (args, reason) => {
    const r = await cli(...args);
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
    expect(r.stderr).toContain(reason);
  });
});
