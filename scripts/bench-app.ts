// Browser benchmarks of the built app in headless Chromium (prints figures; asserts nothing):
//   navigation start -> first simulation frame on screen (median of several loads),
//   sustained frames per second with all 92 muscles drawn, and simulated time / wall time.
// Usage: npm run build && npx tsx scripts/bench-app.ts [--seconds 10] [--loads 5]
// It starts `vite preview` itself and stops that process (by its own pid) when done.

import { type ChildProcess, spawn } from 'node:child_process';
import { cpus, loadavg } from 'node:os';
import { chromium, type Page } from '@playwright/test';
import { chromiumLaunchOptions } from '../e2e/chromium.ts';

const PORT = 4174;
const BASE = `http://127.0.0.1:${PORT}/`;
const args = process.argv.slice(2);
const flag = (name: string, fallback: number) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? Number(args[i + 1]) : fallback;
};
const SECONDS = flag('seconds', 10);
const LOADS = flag('loads', 5);
/** A moving body: the knee-flexion preset's right hamstrings, sartorius and gracilis. */
const HASH =
  '#a=semimem_r:0.3,semiten_r:0.3,bifemlh_r:0.3,bifemsh_r:0.3,sar_r:0.5,grac_r:0.5&pelvis=fixed&preset=seed';

const print = (line: string) => process.stdout.write(`${line}\n`);

async function waitForServer(url: string, ms: number): Promise<void> {
  const end = Date.now() + ms;
  while (Date.now() < end) {
    try {
      if ((await fetch(url)).ok) return;
    } catch {
      // not up yet
    }
    await new Promise((r) => setTimeout(r, 200));
  }
  throw new Error(`no server at ${url}`);
}

/** The app's performance marks (ms since navigation start) of one load. */
const MARKS = ['fetched', 'model', 'code', 'app', 'ready', 'first-frame'] as const;

async function firstFrame(page: Page): Promise<Record<(typeof MARKS)[number], number>> {
  // A different page first: a hash-only change would not navigate.
  await page.goto('about:blank');
  await page.goto(`${BASE}${HASH}`);
  await page.locator('body[data-first-frame="true"]').waitFor({ state: 'attached', timeout: 30_000 });
  return page.evaluate(
    (marks) =>
      Object.fromEntries(
        marks.map((m) => [m, performance.getEntriesByName(`musclepose:${m}`)[0]?.startTime ?? Number.NaN]),
      ),
    [...MARKS],
  ) as Promise<Record<(typeof MARKS)[number], number>>;
}

async function main(): Promise<void> {
  const server: ChildProcess = spawn('npx', ['vite', 'preview', '--port', String(PORT), '--bypass-lock'], {
    stdio: 'ignore',
    detached: true,
  });
  try {
    await waitForServer(BASE, 30_000);
    const browser = await chromium.launch(chromiumLaunchOptions);
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    print(
      `machine: ${cpus().length} cores, load average ${loadavg()
        .map((v) => v.toFixed(2))
        .join(' ')}`,
    );
    const loads: Record<(typeof MARKS)[number], number>[] = [];
    for (let i = 0; i < LOADS; i++) loads.push(await firstFrame(page));
    loads.sort((a, b) => a['first-frame'] - b['first-frame']);
    const median = loads[loads.length >> 1]!;
    print(
      `navigation -> first frame: median ${median['first-frame'].toFixed(0)} ms ` +
        `(${loads.map((l) => l['first-frame'].toFixed(0)).join(', ')})`,
    );
    print(`  median load's marks (ms): ${MARKS.map((m) => `${m} ${median[m].toFixed(0)}`).join(', ')}`);

    // Let the JIT and the simulation settle, then count animation frames and simulated time together.
    await page.waitForTimeout(2000);
    // A string, not a function: tsx's helpers (__name) do not exist in the page.
    const result = (await page.evaluate(`(async () => {
      const simTime = () => Number(document.querySelector('[data-testid="sim-time"]').getAttribute('data-value'));
      let frames = 0;
      let running = true;
      const count = () => { frames++; if (running) requestAnimationFrame(count); };
      requestAnimationFrame(count);
      const t0 = performance.now();
      const s0 = simTime();
      await new Promise((r) => setTimeout(r, ${SECONDS * 1000}));
      running = false;
      const wall = (performance.now() - t0) / 1000;
      return { fps: frames / wall, ratio: (simTime() - s0) / wall, wall };
    })()`)) as { fps: number; ratio: number; wall: number };
    print(`sustained: ${result.fps.toFixed(1)} fps over ${result.wall.toFixed(1)} s, all muscles drawn`);
    print(`simulated / wall time: ${result.ratio.toFixed(3)}`);
    print(
      `machine after: load average ${loadavg()
        .map((v) => v.toFixed(2))
        .join(' ')}`,
    );
    await browser.close();
  } finally {
    if (server.pid !== undefined) process.kill(-server.pid, 'SIGTERM');
  }
}

main().catch((e: unknown) => {
  process.stderr.write(`bench-app: ${e instanceof Error ? e.message : String(e)}\n`);
  process.exitCode = 1;
});
