// The model, the simulation and the controller compute with src/model/math/libm.ts only: ECMAScript lets
// Math.sin/exp/hypot/... and `**` differ in the last bit between engines (Node vs Chromium), which would break
// bit-identical replays. This test reads the source text and names every file and line that uses them.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const ROOT = join(import.meta.dirname, '..', '..');
const DIRS = ['src/model', 'src/sim', 'src/control'];
/** The fdlibm ports themselves (they use only exact operations; their own tests check the bits). */
const EXEMPT = /^src\/model\/math\/libm(\.ts|\/)/;

/** Math functions that ECMAScript leaves implementation-approximated (sqrt, abs, floor, min, ... are exact). */
const APPROXIMATED =
  /\bMath\.(sin|cos|tan|asin|acos|atan2?|sinh|cosh|tanh|asinh|acosh|atanh|exp|expm1|log|log1p|log2|log10|pow|cbrt|hypot)\b/;
/** Exponentiation (x ** y is Math.pow). */
const POWER = /\*\*/;

function sourceFiles(dir: string): string[] {
  const out: string[] = [];
  for (const name of readdirSync(join(ROOT, dir)).sort()) {
    const rel = `${dir}/${name}`;
    if (statSync(join(ROOT, rel)).isDirectory()) out.push(...sourceFiles(rel));
    else if (/\.(ts|mts|js|mjs)$/.test(name) && !EXEMPT.test(rel)) out.push(rel);
  }
  return out;
}

/** Comments blanked (block comments keep their line breaks, so line numbers stay right). */
function stripComments(text: string): string {
  return text.replace(/\/\*[\s\S]*?\*\//g, (c) => c.replace(/[^\n]/g, ' ')).replace(/\/\/.*$/gm, '');
}

/** `file:line: code` for every line that uses an approximated function or `**`. */
function offendingLines(rel: string, text: string): string[] {
  const lines = stripComments(text).split('\n');
  const out: string[] = [];
  lines.forEach((line, i) => {
    if (APPROXIMATED.test(line) || POWER.test(line)) out.push(`${rel}:${i + 1}: ${line.trim()}`);
  });
  return out;
}

describe('deterministic math', () => {
  it('finds the patterns it forbids, and not in comments', () => {
    expect(offendingLines('a.ts', 'const y = Math.exp(x);')).toHaveLength(1);
    expect(offendingLines('a.ts', 'const y = Math.hypot(a, b);')).toHaveLength(1);
    expect(offendingLines('a.ts', 'const y = x ** 2;')).toHaveLength(1);
    expect(offendingLines('a.ts', 'const y = Math.sqrt(Math.abs(x)) + Math.PI;')).toHaveLength(0);
    expect(offendingLines('a.ts', '/** Math.sin(x) ** 2 */\nconst y = 1; // Math.cos')).toHaveLength(0);
    expect(offendingLines('a.ts', '/*\n*/\nMath.log(x)')).toEqual(['a.ts:3: Math.log(x)']);
  });

  it('src/model, src/sim and src/control use libm, not Math.sin/cos/exp/log/atan/asin/acos/hypot/pow or **', () => {
    const files = DIRS.flatMap(sourceFiles);
    expect(files.length).toBeGreaterThan(20);
    const found = files.flatMap((rel) => offendingLines(rel, readFileSync(join(ROOT, rel), 'utf8')));
    expect(found, `use src/model/math/libm.ts instead:\n${found.join('\n')}`).toEqual([]);
  });
});
