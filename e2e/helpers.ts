// Shared steps of the e2e specs: open a pose URL, read the readouts, run to a step, count canvas pixels.
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { basename } from 'node:path';
import { expect, type Locator, type Page } from '@playwright/test';
import { parseOsim } from '../src/model/osim/parse.ts';
import { EXCITATION_PATTERNS } from '../src/ui/patterns.ts';
import { DEFAULT_STATE, encodeHash } from '../src/ui/urlState.ts';
import { loadRepoModel } from '../tests/helpers/model.ts';

export const MUSCLES = loadRepoModel().muscles.map((m) => m.name);

/** The app's own URL for a panel preset, pelvis fixed, seed constants, optionally stopping at a step. */
export function presetHash(id: string, steps: number | null = null): string {
  const p = EXCITATION_PATTERNS.find((x) => x.id === id);
  if (!p) throw new Error(`no preset ${id}`);
  return encodeHash({ ...DEFAULT_STATE, excitations: p.excitations, steps }, MUSCLES);
}

/** Opens a URL and waits until the first simulation frame is on screen. */
export async function open(page: Page, hash: string): Promise<void> {
  await page.goto(`/${hash}`);
  await expect(page.locator('body[data-first-frame="true"]')).toBeAttached();
}

/**
 * A readout's value (its data-value), waiting for the readout to have one: a loaded model's readouts are built
 * when its layout arrives, which may come after the first frame.
 */
export async function value(page: Page, selector: string): Promise<number> {
  const cell = page.locator(selector);
  await expect(cell, `${selector} has no data-value`).toHaveAttribute('data-value', /./);
  return Number(await cell.getAttribute('data-value'));
}

export const coordinate = (page: Page, name: string) => value(page, `[data-coordinate="${name}"]`);
export const simTime = (page: Page) => value(page, '[data-testid="sim-time"]');
export const simStep = (page: Page) => value(page, '[data-testid="sim-step"]');

/** The app's physics step (s), from the time readout. */
export async function physicsStep(page: Page): Promise<number> {
  const v = await page.getByTestId('sim-time').getAttribute('data-dt');
  if (v === null) throw new Error('the time readout has no data-dt');
  return Number(v);
}

/**
 * Filters the panel to one muscle and drags its slider from the left end past the right one, as a user would
 * (through the middle): its excitation goes to 1. Returns the muscle's panel row.
 */
export async function dragSliderToFull(page: Page, muscle: string): Promise<Locator> {
  await page.locator('.lil-controller.lil-string input').fill(muscle);
  const row = page.locator(`[data-muscle="${muscle}"]`);
  await expect(row).toBeVisible();
  // The panel's list may hold the row below its fold.
  await row.scrollIntoViewIfNeeded();
  const box = (await row.locator('.lil-slider').boundingBox())!;
  const y = box.y + box.height / 2;
  await page.mouse.move(box.x + 2, y);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2, y, { steps: 5 });
  await page.mouse.move(box.x + box.width + 20, y, { steps: 5 });
  await page.mouse.up();
  return row;
}

/**
 * Watches coordinates (deg) on every animation frame until the simulated time reaches `seconds`; returns each
 * coordinate's extremes over the run and its value then.
 */
export async function track(
  page: Page,
  names: readonly string[],
  seconds: number,
  timeoutMs = 45_000,
): Promise<Record<string, { min: number; max: number; last: number }>> {
  return page.evaluate(
    ([names, seconds, timeoutMs]) =>
      new Promise((resolve, reject) => {
        const out: Record<string, { min: number; max: number; last: number }> = {};
        for (const n of names)
          out[n] = { min: Number.POSITIVE_INFINITY, max: Number.NEGATIVE_INFINITY, last: Number.NaN };
        const start = performance.now();
        const sample = () => {
          const t = Number(document.querySelector('[data-testid="sim-time"]')?.getAttribute('data-value'));
          // Values of frames past the end do not count: "within 2 s" means up to t = 2 s.
          if (t <= seconds + 1e-9) {
            for (const n of names) {
              const v = Number(
                document.querySelector(`[data-coordinate="${n}"]`)?.getAttribute('data-value'),
              );
              if (Number.isFinite(v)) {
                const o = out[n]!;
                o.min = Math.min(o.min, v);
                o.max = Math.max(o.max, v);
                o.last = v;
              }
            }
          }
          if (t >= seconds - 1e-9) resolve(out);
          else if (performance.now() - start > timeoutMs)
            reject(new Error(`t = ${t} s of ${seconds} s after ${timeoutMs} ms`));
          else requestAnimationFrame(sample);
        };
        sample();
      }),
    [names, seconds, timeoutMs] as const,
  );
}

/** Pixels of the 3D canvas, sorted into the two muscle colours of seed eq. 10 and everything else. */
export interface PixelCounts {
  readonly width: number;
  readonly height: number;
  /** Red-dominated pixels (C_MI and near it). */
  readonly red: number;
  /** Green-dominated pixels (toward C_MA). */
  readonly green: number;
  /** Distinct colours (quantised to 4 bits a channel). */
  readonly colours: number;
  /** Pixels that differ from the background colour. */
  readonly drawn: number;
  /** The green pixel with the most green pixels around it (canvas px): a spot on a visible green line. */
  readonly greenAt: { readonly x: number; readonly y: number } | null;
}

declare global {
  interface Window {
    /** A PNG (base64) decoded by the page into its RGBA pixels (installPngPixels). */
    pngPixels?: (b64: string) => Promise<{ width: number; height: number; data: Uint8ClampedArray }>;
  }
}

/**
 * Gives the page `window.pngPixels`, so a test can read a screenshot's pixels in the page (next to the DOM it
 * compares them with) with the browser's own PNG decoder; once per page.
 */
export async function installPngPixels(page: Page): Promise<void> {
  await page.evaluate(() => {
    window.pngPixels ??= async (b64) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width;
      c.height = img.height;
      const ctx = c.getContext('2d')!;
      ctx.drawImage(img, 0, 0);
      return { width: c.width, height: c.height, data: ctx.getImageData(0, 0, c.width, c.height).data };
    };
  });
}

export async function canvasPixels(page: Page): Promise<PixelCounts> {
  const canvas = page.getByTestId('scene');
  const png = (await canvas.screenshot()).toString('base64');
  await installPngPixels(page);
  return page.evaluate(async (b64) => {
    const c = await window.pngPixels!(b64);
    const d = c.data;
    const bg = [d[0]!, d[1]!, d[2]!];
    let red = 0;
    let drawn = 0;
    const greens: number[] = [];
    const isGreen = new Uint8Array(c.width * c.height);
    const colours = new Set<number>();
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i]!;
      const g = d[i + 1]!;
      const b = d[i + 2]!;
      colours.add(((r >> 4) << 8) | ((g >> 4) << 4) | (b >> 4));
      if (Math.abs(r - bg[0]!) + Math.abs(g - bg[1]!) + Math.abs(b - bg[2]!) > 12) drawn++;
      if (r > 150 && g < 90 && b < 90) red++;
      if (g > 120 && r < 110 && b < 90 && g > r + 40) {
        greens.push(i / 4);
        isGreen[i / 4] = 1;
      }
    }
    let greenAt: { x: number; y: number } | null = null;
    let most = -1;
    for (const p of greens) {
      const x = p % c.width;
      const y = Math.floor(p / c.width);
      let n = 0;
      for (let dy = -3; dy <= 3; dy++) {
        for (let dx = -3; dx <= 3; dx++) {
          const xx = x + dx;
          const yy = y + dy;
          if (xx >= 0 && yy >= 0 && xx < c.width && yy < c.height) n += isGreen[yy * c.width + xx]!;
        }
      }
      if (n > most) {
        most = n;
        greenAt = { x: x + 0.5, y: y + 0.5 };
      }
    }
    return {
      width: c.width,
      height: c.height,
      red,
      green: greens.length,
      colours: colours.size,
      drawn,
      greenAt,
    };
  }, png);
}

/**
 * Every coordinate readout on the page equals the CLI's last row exactly: the same double (the page shows
 * rad * (180 / pi), computed the same way here).
 */
export async function expectReadoutsEqual(
  page: Page,
  cli: { columns: string[]; rows: number[][] },
): Promise<void> {
  const last = cli.rows[cli.rows.length - 1]!;
  const names = await page
    .locator('[data-coordinate]')
    .evaluateAll((els) => els.map((e) => e.getAttribute('data-coordinate')!));
  expect(names.length).toBeGreaterThanOrEqual(10);
  for (const name of names) {
    const column = cli.columns.indexOf(name);
    expect(column, name).toBeGreaterThan(0);
    expect(await coordinate(page, name), name).toBe(last[column]! * (180 / Math.PI));
  }
}

/** A link's `target=` value for these targets (name:rad pairs, as the page writes them but unsorted). */
export function targetLink(targets: Readonly<Record<string, number>>): string {
  return Object.entries(targets)
    .map(([name, q]) => `${name}:${q}`)
    .join(',');
}

/**
 * `reach --pelvis free` with these targets and flags over the `steps` physics steps of the page's run, sampled
 * once at the end: what the page's readouts show when a link with `steps=` has paused.
 */
export async function standingReach(
  page: Page,
  targets: Readonly<Record<string, number>>,
  steps: number,
  flags: readonly string[],
): Promise<{ columns: string[]; rows: number[][] }> {
  const duration = String(steps * (await physicsStep(page)));
  const args = ['reach', '--target', JSON.stringify(targets), '--pelvis', 'free', ...flags];
  return JSON.parse(simCli([...args, '--duration', duration, '--sample-dt', duration])) as {
    columns: string[];
    rows: number[][];
  };
}

/** The sim CLI's stdout for these arguments, run as a user runs it (`npm run -s sim -- ...`). */
export function simCli(args: readonly string[]): string {
  return execFileSync('npm', ['run', '-s', 'sim', '--', ...args], { encoding: 'utf8', maxBuffer: 1 << 28 });
}

/** A CLI run's JSON (`--format json`, the default): the columns, time first, and one row a sample. */
export interface CliRun {
  columns: string[];
  rows: number[][];
}

/** The model panel's Run button (named Pause while it runs). */
export const modelRunButton = (page: Page) =>
  page.locator('[data-testid="model-panel"] .lil-controller').filter({ hasText: /^Run$/ }).locator('button');

/** The model panel's "Back to gait2392" button (closes the model). */
export const backToGait2392Button = (page: Page) =>
  page
    .locator('[data-testid="model-panel"] .lil-controller')
    .filter({ hasText: 'Back to gait2392' })
    .locator('button');

/** `run --model FILE` with these flags for `duration` seconds, sampled once at the end. */
export function modelCliRun(file: string, duration: number, flags: readonly string[] = []): CliRun {
  return JSON.parse(
    simCli([
      'run',
      '--model',
      file,
      ...flags,
      '--duration',
      String(duration),
      '--sample-dt',
      String(duration),
    ]),
  ) as CliRun;
}

/**
 * Every model readout is the same double as the CLI run's last row, the same coordinates in the same order: the
 * page shows rad * (180 / pi) for a rotation (computed the same way here) and metres as they are.
 */
export async function expectModelReadoutsEqual(page: Page, file: string, cli: CliRun): Promise<void> {
  const last = cli.rows.at(-1)!;
  const translational = new Set(
    parseOsim(readFileSync(file, 'utf8'), basename(file))
      .coordinates.filter((c) => c.motionType === 'translational')
      .map((c) => c.name),
  );
  const names = await page
    .locator('[data-testid="model-readouts"] [data-coordinate]')
    .evaluateAll((els) => els.map((e) => e.getAttribute('data-coordinate')!));
  expect(names).toEqual(cli.columns.slice(1));
  for (const [i, name] of names.entries()) {
    const q = last[i + 1]!;
    const shown = await value(page, `[data-testid="model-readouts"] [data-coordinate="${name}"]`);
    expect(shown, name).toBe(translational.has(name) ? q : q * (180 / Math.PI));
  }
}
