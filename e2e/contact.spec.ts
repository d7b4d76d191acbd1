// Contact in the browser: OpenSim's dynamic walker (HuntCrossleyForce spheres on a tilted platform) picked with the
// model file button runs on the page, no error, its pelvis held up by its feet on the platform; by a link with
// steps=N it pauses at N with every readout the same double as the CLI's run of the same file.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { expect, type Page, test } from '@playwright/test';
import { parseOsim } from '../src/model/osim/parse.ts';
import { coordinate, open, physicsStep, simCli, simStep, value } from './helpers.ts';

const WALKER = fileURLToPath(
  new URL('../tests/fixtures/opensim/contact/dynamic_walker_example_model.osim', import.meta.url),
);
const NAME = 'dynamic_walker_example_model.osim';

/** The model panel's Run button (named Pause while it runs). */
const runButton = (page: Page) =>
  page.locator('[data-testid="model-panel"] .lil-controller').filter({ hasText: /^Run$/ }).locator('button');

test('the dynamic walker from the file button runs on its contact spheres, no error', async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await open(page, '');
  await page.getByTestId('model-file').setInputFiles([WALKER]);
  await expect(page.getByTestId('model-status')).toContainText(`${NAME}: 8 bodies, 0 muscles, 7 coordinates`);
  await expect(page.locator('body')).toHaveAttribute('data-model', NAME);
  await expect(page.locator('[data-testid="model-readouts"] [data-coordinate]')).toHaveCount(7);
  // Runs on: 0.6 s of simulated time (300 steps) and more.
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBeGreaterThan(300);
  // Its feet on the platform hold the pelvis up (0.96 m at the start; falling through, it would pass 0).
  const ty = await coordinate(page, 'Pelvis_ty');
  expect(Number.isFinite(ty)).toBe(true);
  expect(ty).toBeGreaterThan(0.3);
  await expect(page.getByTestId('model-status')).not.toContainText(/error|not supported/i);
  expect(errors).toEqual([]);
});

test('the dynamic walker by link with steps=N pauses at N, every readout the CLI run of the same file', async ({
  page,
}) => {
  await page.route(`**/models/${NAME}`, (route) => route.fulfill({ path: WALKER, contentType: 'text/xml' }));
  const steps = 250;
  await open(page, `#steps=${steps}&model=models%2F${NAME}`);
  await expect(page.locator('body')).toHaveAttribute('data-model', NAME);
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  await expect(runButton(page)).toBeAttached();
  const duration = steps * (await physicsStep(page));
  const cli = JSON.parse(
    simCli(['run', '--model', WALKER, '--duration', String(duration), '--sample-dt', String(duration)]),
  ) as { columns: string[]; rows: number[][] };
  const last = cli.rows.at(-1)!;
  const translational = new Set(
    parseOsim(readFileSync(WALKER, 'utf8'), NAME)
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
});
