import { expect } from 'vitest';
import { runCli } from '../../src/host/cli/cli.ts';

/** Runs the CLI in-process as `npm run -s sim -- ...args` would, collecting both streams. */
export async function cli(...args: string[]): Promise<{ code: number; stdout: string; stderr: string }> {
  let stdout = '';
  let stderr = '';
  const code = await runCli(args, {
    out: (t) => {
      stdout += t;
    },
    err: (t) => {
      stderr += t;
    },
  });
  return { code, stdout, stderr };
}

/** Runs the CLI in-process, expects success with nothing on stderr, and parses its JSON output. */
export async function cliJson<T>(...args: string[]): Promise<T> {
  const r = await cli(...args);
  expect(r.stderr).toBe('');
  expect(r.code).toBe(0);
  return JSON.parse(r.stdout) as T;
}
