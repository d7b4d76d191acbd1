// Runs the Playwright suite when e2e/ holds specs; until then says so and succeeds.
import { spawnSync } from 'node:child_process';
import { readdirSync } from 'node:fs';

const specs = readdirSync(new URL('../e2e/', import.meta.url)).filter((f) => f.endsWith('.spec.ts'));
if (specs.length === 0) {
  console.warn('e2e: no Playwright specs in e2e/ yet, skipping');
  process.exit(0);
}
const run = spawnSync('npx', ['playwright', 'test', ...process.argv.slice(2)], { stdio: 'inherit' });
process.exit(run.status ?? 1);
