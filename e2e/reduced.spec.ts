// A model in its own coordinates in the browser (src/sim/reducedSimulation.ts, which createModelPlant takes for a
// model whose body constraints close loops): the four-bar of the loop fixtures by a link with steps=N pauses at N
// with every readout the same double as the CLI's run of the same file, and the page says nothing went wrong.
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import { expectModelReadoutsEqual, modelCliRun, open, physicsStep, simStep } from './helpers.ts';

const FOUR_BAR = 'four_bar.osim';

test('the four-bar by link with steps=N, run in its own coordinates: the CLI run, double for double', async ({
  page,
}) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  const file = fileURLToPath(new URL(`../tests/fixtures/opensim/loops/${FOUR_BAR}`, import.meta.url));
  await page.route(`**/models/${FOUR_BAR}`, (route) =>
    route.fulfill({ path: file, contentType: 'text/xml' }),
  );
  const steps = 300;
  await open(page, `#steps=${steps}&model=models%2F${FOUR_BAR}`);
  await expect(page.locator('body')).toHaveAttribute('data-model', FOUR_BAR);
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  await expectModelReadoutsEqual(page, file, modelCliRun(file, steps * (await physicsStep(page))));
  await expect(page.getByTestId('model-status')).not.toContainText(/error|diverged|not supported/i);
  expect(errors).toEqual([]);
});
