// Browser benchmarks of the built app in headless Chromium (prints figures; asserts nothing):
//   navigation start -> first simulation frame on screen (median of several loads),
//   sustained frames per second with all 92 muscles drawn, and simulated time / wall time.
// Usage: npx tsx scripts/bench-app.ts [--seconds 10] [--loads 5] [--hash '#target=&pelvis=free&preset=seed']
//   [--model PATH.osim]   (a loaded model: the file is served beside the build and opened by `model=`, its root held
//                         unless the hash says pelvis=free; the figures are counted once the model runs and its
//                         bodies are drawn)
//   [--dist DIR]          (serve this build instead of building one: interleaved A/B runs of two builds)
//   [--port N]            (the preview server's port, 4174 unless given: two benchmarks at once need two)
// It builds the app into a folder of its own (never dist/, which the e2e suite rebuilds at the same time), starts
// `vite preview` on it and stops that process (by its own pid) when done.

import { type ChildProcess, spawn, spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, readdirSync, readFileSync } from 'node:fs';
import { cpus, loadavg } from 'node:os';
import { basename } from 'node:path';
import { chromium, type Page } from '@playwright/test';
import { chromiumLaunchOptions } from '../e2e/chromium.ts';

const args = process.argv.slice(2);
const flag = (name: string, fallback: number) => {
  const i = args.indexOf(`--${name}`);
  return i >= 0 ? Number(args[i + 1]) : fallback;
};
const PORT = flag('port', 4174);
if (!(Number.isInteger(PORT) && PORT > 0 && PORT < 65536))
  throw new Error(`--port must be a TCP port number, got ${args[args.indexOf('--port') + 1]}`);
/** A build given by --dist, or null: the benchmark builds its own. */
const DIST = args.includes('--dist') ? args[args.indexOf('--dist') + 1]! : null;
if (DIST !== null && !existsSync(`${DIST}/index.html`))
  throw new Error(`--dist must name a vite build folder (with index.html), got ${DIST}`);
/** The build served: the benchmark's own, or --dist's. */
const OUT_DIR = DIST ?? 'node_modules/.cache/bench-app/dist';
const BASE = `http://127.0.0.1:${PORT}/`;
const SECONDS = flag('seconds', 10);
const LOADS = flag('loads', 5);
/**
 * The scene: a moving body (the knee-flexion pattern's right hamstrings, sartorius and gracilis), or `--hash` (e.g.
 * '#target=&pelvis=free&preset=seed': standing under the pose controller).
 */
const MODEL = args.includes('--model') ? args[args.indexOf('--model') + 1]! : null;
if (MODEL !== null && !(MODEL.endsWith('.osim') && existsSync(MODEL)))
  throw new Error(`--model must name an existing .osim file, got ${MODEL}`);
/** Where the model is served, relative to the page. */
const MODEL_URL = MODEL === null ? null : `bench-model/${basename(MODEL)}`;
const BASE_HASH = args.includes('--hash')
  ? args[args.indexOf('--hash') + 1]!
  : MODEL !== null
    ? '#pelvis=fixed'
    : '#a=semimem_r:0.3,semiten_r:0.3,bifemlh_r:0.3,bifemsh_r:0.3,sar_r:0.5,grac_r:0.5&pelvis=fixed&preset=seed';
const HASH =
  MODEL_URL === null ? BASE_HASH : `${BASE_HASH}${BASE_HASH.length > 1 ? '&' : ''}model=${MODEL_URL}`;

const print = (line: string) => process.stdout.write(`${line}\n`);

/**
 * CPU time (ms) used so far by the Chromium this benchmark started (the processes descending from this one), from
 * /proc (Linux): the GPU process (SwiftShader, the display compositor), the renderers (the page and its worker),
 * all of them. Less sensitive to other load on the machine than frame rates are.
 */
function chromiumCpu(): { gpu: number; renderer: number; all: number } {
  const out = { gpu: 0, renderer: 0, all: 0 };
  const parent = new Map<number, number>();
  const commands = new Map<number, string>();
  for (const d of readdirSync('/proc')) {
    if (!/^\d+$/.test(d)) continue;
    try {
      const stat = readFileSync(`/proc/${d}/stat`, 'utf8');
      // The parent pid is the second field after the parenthesised command name.
      parent.set(Number(d), Number(stat.slice(stat.lastIndexOf(')') + 2).split(' ')[1]));
      commands.set(Number(d), readFileSync(`/proc/${d}/cmdline`, 'utf8'));
    } catch {
      // gone meanwhile
    }
  }
  const ours = (pid: number): boolean => {
    for (let p = parent.get(pid); p !== undefined && p > 1; p = parent.get(p))
      if (p === process.pid) return true;
    return false;
  };
  for (const [pid, cmd] of commands) {
    if (!cmd.includes('chromium') || !ours(pid)) continue;
    let ns = 0;
    try {
      for (const t of readdirSync(`/proc/${pid}/task`))
        ns += Number(readFileSync(`/proc/${pid}/task/${t}/schedstat`, 'utf8').split(' ')[0]);
    } catch {
      continue;
    }
    const ms = ns / 1e6;
    out.all += ms;
    if (cmd.includes('--type=gpu-process')) out.gpu += ms;
    if (cmd.includes('--type=renderer')) out.renderer += ms;
  }
  return out;
}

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
  if (DIST === null) {
    const build = spawnSync('npx', ['vite', 'build', '--outDir', OUT_DIR, '--emptyOutDir'], {
      stdio: 'ignore',
    });
    if (build.status !== 0) throw new Error(`vite build failed (status ${build.status})`);
  }
  if (MODEL !== null) {
    mkdirSync(`${OUT_DIR}/bench-model`, { recursive: true });
    copyFileSync(MODEL, `${OUT_DIR}/${MODEL_URL}`);
  }
  const server: ChildProcess = spawn(
    'npx',
    [
      'vite',
      'preview',
      '--outDir',
      OUT_DIR,
      '--port',
      String(PORT),
      '--strictPort',
      '--host',
      '127.0.0.1',
      '--bypass-lock',
    ],
    { stdio: 'ignore', detached: true },
  );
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

    // Let the JIT and the simulation settle, then count frames and simulated time together. A frame counts when
    // the app drew a new simulation frame (the fps readout's data-frames), not every animation-frame callback.
    // The bone meshes come after the first frame: counted only once they are drawn (or have failed).
    await page.locator('body[data-bones="loaded"], body[data-bones="failed"]').waitFor({ state: 'attached' });
    if (MODEL !== null) {
      await page
        .locator(`body[data-model="${basename(MODEL)}"]`)
        .waitFor({ state: 'attached', timeout: 60_000 });
      // Its bodies (meshes or inertia ellipsoids) are drawn in place of the capsules a moment later.
      await page.locator('body[data-model-meshes]').waitFor({ state: 'attached', timeout: 60_000 });
      print(`model: ${basename(MODEL)} (hash ${HASH})`);
    }
    await page.waitForTimeout(2000);
    const canvas = (await page.evaluate(`(() => {
      const c = document.querySelector('[data-testid="scene"]');
      return { width: c.width, height: c.height, cssWidth: c.clientWidth, cssHeight: c.clientHeight,
        devicePixelRatio: window.devicePixelRatio, view: c.dataset.view, triangles: c.dataset.boneTriangles,
        bones: document.body.dataset.bones, segments: c.dataset.muscleSegments };
    })()`)) as {
      width: number;
      height: number;
      cssWidth: number;
      cssHeight: number;
      devicePixelRatio: number;
      view: string;
      triangles: string;
      bones: string;
      segments: string;
    };
    print(
      `bodies drawn as: ${canvas.view} (bones ${canvas.bones}, ${canvas.triangles} bone triangles); ` +
        `${canvas.segments} muscle segments`,
    );
    print(
      `canvas: ${canvas.width} x ${canvas.height} drawing-buffer px for ${canvas.cssWidth} x ${canvas.cssHeight} CSS px ` +
        `(pixel ratio ${(canvas.width / canvas.cssWidth).toFixed(2)}, devicePixelRatio ${canvas.devicePixelRatio})`,
    );
    const cpu0 = chromiumCpu();
    // A string, not a function: tsx's helpers (__name) do not exist in the page.
    const result = (await page.evaluate(`(async () => {
      const simTime = () => Number(document.querySelector('[data-testid="sim-time"]').getAttribute('data-value'));
      const shown = () => Number(document.querySelector('[data-testid="fps"]').dataset.frames);
      let callbacks = 0;
      let running = true;
      const count = () => { callbacks++; if (running) requestAnimationFrame(count); };
      requestAnimationFrame(count);
      const t0 = performance.now();
      const s0 = simTime();
      const f0 = shown();
      await new Promise((r) => setTimeout(r, ${SECONDS * 1000}));
      running = false;
      const wall = (performance.now() - t0) / 1000;
      return { fps: (shown() - f0) / wall, callbacks: callbacks / wall, ratio: (simTime() - s0) / wall, wall };
    })()`)) as { fps: number; callbacks: number; ratio: number; wall: number };
    const cpu = chromiumCpu();
    print(
      `sustained: ${result.fps.toFixed(1)} fps (frames drawn with a new simulation frame) over ` +
        `${result.wall.toFixed(1)} s, all muscles drawn; ${result.callbacks.toFixed(1)} animation-frame callbacks/s`,
    );
    print(`simulated / wall time: ${result.ratio.toFixed(3)}`);
    const perSecond = (k: keyof typeof cpu) => ((cpu[k] - cpu0[k]) / result.wall).toFixed(0);
    print(
      `chromium CPU ms per wall s: GPU process ${perSecond('gpu')}, renderer (page, worker) ${perSecond('renderer')}, ` +
        `all ${perSecond('all')}`,
    );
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
