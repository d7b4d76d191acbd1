// Converts an OpenSim .osim model into the app's JSON model.
// Usage: npm run model:import -- <path-to.osim> [--out public/muscles.json]
import { readFileSync, writeFileSync } from 'node:fs';
import { parseOsim } from '../src/model/osim/parse.ts';

function main(argv: string[]): void {
  const args = [...argv];
  let out = 'public/muscles.json';
  const outAt = args.indexOf('--out');
  if (outAt >= 0) {
    const value = args[outAt + 1];
    if (!value) throw new Error('--out needs a file name');
    out = value;
    args.splice(outAt, 2);
  }
  const input = args[0];
  if (!input || args.length !== 1) {
    throw new Error('usage: npm run model:import -- <path-to.osim> [--out public/muscles.json]');
  }
  // parseOsim validates its result with parseModel, so the file written is one the app accepts.
  const model = parseOsim(readFileSync(input, 'utf8'), input);
  writeFileSync(out, `${pretty(model, '')}\n`);
  const points = model.muscles.flatMap((m) => m.path);
  const count = (t: string) => points.filter((p) => p.type === t).length;
  console.error(
    `${input} -> ${out}: ${model.bodies.length} bodies, ${model.joints.length} joints, ` +
      `${model.coordinates.length} coordinates, ${model.muscles.length} muscles, ${points.length} path points ` +
      `(${count('fixed')} fixed, ${count('conditional')} conditional, ${count('moving')} moving)`,
  );
}

/** JSON with one space per level, and arrays of numbers or strings kept on one line so the file stays readable. */
function pretty(value: unknown, indent: string): string {
  if (Array.isArray(value) && value.every((x) => typeof x !== 'object' || x === null))
    return JSON.stringify(value);
  if (typeof value !== 'object' || value === null) return JSON.stringify(value);
  const inner = `${indent} `;
  const entries = Array.isArray(value)
    ? value.map((x) => inner + pretty(x, inner))
    : Object.entries(value).map(([k, x]) => `${inner}${JSON.stringify(k)}: ${pretty(x, inner)}`);
  const [open, close] = Array.isArray(value) ? ['[', ']'] : ['{', '}'];
  return entries.length === 0 ? open + close : `${open}\n${entries.join(',\n')}\n${indent}${close}`;
}

try {
  main(process.argv.slice(2));
} catch (e) {
  console.error(e instanceof Error ? e.message : e);
  process.exit(1);
}
