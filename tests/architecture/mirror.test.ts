// tests/ mirrors src/: a test of src/x/y.ts lives at tests/x/y.test.ts (or tests/x/y.<aspect>.test.ts for one
// aspect of it); suites that cut across files live in a named folder of their own.
import { existsSync, readdirSync, statSync } from 'node:fs';
import { join, relative } from 'node:path';
import { describe, expect, it } from 'vitest';

const ROOT = join(import.meta.dirname, '..', '..');
/** Cross-cutting suites: agreement with OpenSim's fixtures, whole-simulation behaviour, rules over the source. */
const SUITES = ['opensim', 'system', 'architecture'];

function testFiles(dir: string): string[] {
  return readdirSync(dir)
    .sort()
    .flatMap((name) => {
      const path = join(dir, name);
      if (statSync(path).isDirectory()) return testFiles(path);
      return name.endsWith('.test.ts') ? [relative(join(ROOT, 'tests'), path).replace(/\\/g, '/')] : [];
    });
}

describe('tests/ mirrors src/', () => {
  const files = testFiles(join(ROOT, 'tests'));

  it('every test file tests a file of src/ at the mirrored path, or sits in a cross-cutting suite', () => {
    expect(files.length).toBeGreaterThan(50);
    const orphans = files.filter((f) => {
      if (SUITES.includes(f.split('/')[0]!)) return false;
      const stem = f.slice(0, -'.test.ts'.length);
      const dot = stem.lastIndexOf('.');
      const candidates = [stem, dot > stem.lastIndexOf('/') ? stem.slice(0, dot) : stem];
      return !candidates.some((c) => existsSync(join(ROOT, 'src', `${c}.ts`)));
    });
    expect(orphans).toEqual([]);
  });

  it('the cross-cutting suites exist and hold tests', () => {
    for (const s of SUITES) expect(files.some((f) => f.startsWith(`${s}/`))).toBe(true);
  });
});
