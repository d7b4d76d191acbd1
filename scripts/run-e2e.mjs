// Runs the Playwright suite (e2e/). No specs found is a failure, never a silent pass.
import { spawnSync } from 'node:child_process';
import { readdirSync } from 'node:fs';

const specs = readdirSync(new URL('../e2e', import.meta.url)).filter((f) => f.endsWith('.spec.ts'));
if (specs.length === 0) {
  console.error('e2e: no Playwright specs in e2e/');
  process.exit(1);
}
const run = spawnSync('npx', ['playwright', 'test', ...process.argv.slice(2)], { stdio: 'inherit' });
process.exit(run.status ?? 1);
