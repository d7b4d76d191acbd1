// Contact in the browser: OpenSim's dynamic walker (HuntCrossleyForce spheres on a tilted platform) picked with the
// model file button runs on the page, no error, its pelvis held up by its feet on the platform; by a link with
// steps=N it pauses at N with every readout the same double as the CLI's run of the same file.
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import {
  coordinate,
  expectModelReadoutsEqual,
  modelCliRun,
  modelRunButton,
  open,
  physicsStep,
  simStep,
} from './helpers.ts';

const WALKER = fileURLToPath(
  new URL('../tests/fixtures/opensim/contact/dynamic_walker_example_model.osim', import.meta.url),
);
const NAME = 'dynamic_walker_example_model.osim';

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
  await expect(modelRunButton(page)).toBeAttached();
  await expectModelReadoutsEqual(page, WALKER, modelCliRun(WALKER, steps * (await physicsStep(page))));
});
