// Code and tests say why, not which issue asked: issue numbers age, the reason does not.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join, relative } from 'node:path';
import { describe, expect, it } from 'vitest';

const ROOT = join(import.meta.dirname, '..', '..');
const DIRS = ['src', 'tests', 'e2e', 'scripts'];

function files(dir: string): string[] {
  return readdirSync(dir)
    .sort()
    .flatMap((name) => {
      const path = join(dir, name);
      if (name === 'fixtures' || name === 'node_modules') return [];
      if (statSync(path).isDirectory()) return files(path);
      return /\.(ts|mjs|py)$/.test(name) ? [path] : [];
    });
}

describe('no issue numbers in code', () => {
  it('src, tests, e2e and scripts cite no issue by number', () => {
    const pattern = /\bissues? ?#?\d+|\(#\d+\)/i;
    const found = DIRS.flatMap((d) => files(join(ROOT, d))).flatMap((f) =>
      readFileSync(f, 'utf8')
        .split('\n')
        .flatMap((line, k) => (pattern.test(line) ? [`${relative(ROOT, f)}:${k + 1}: ${line.trim()}`] : [])),
    );
    expect(found).toEqual([]);
  });
});
