// Springs, bushings and path forces in the browser: opensim-core's bushing ball (a BushingForce alone, no muscle)
// picked with the model file button runs on the page, no error, the ball pulled down its slider; the generator's
// model of all four (a PointToPointSpring, a BushingForce, a wrapped PathSpring and a Ligament) by a link with
// steps=N pauses at N with every readout the same double as the CLI's run of the same file.
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import { coordinate, expectModelReadoutsEqual, modelCliRun, open, physicsStep, simStep } from './helpers.ts';

const fixture = (file: string) =>
  fileURLToPath(new URL(`../tests/fixtures/opensim/forces/${file}`, import.meta.url));
const BALL = 'BushingForceOffsetModel_30000.osim';
const SYNTHETIC = 'forces_synthetic.osim';

test("opensim-core's bushing ball from the file button runs on its bushing, no error", async ({ page }) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await open(page, '');
  await page.getByTestId('model-file').setInputFiles([fixture(BALL)]);
  await expect(page.getByTestId('model-status')).toContainText(`${BALL}: 1 bodies, 0 muscles, 1 coordinates`);
  await expect(page.locator('body')).toHaveAttribute('data-model', BALL);
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBeGreaterThan(100);
  // Gravity and the bushing pull it down its slider (OpenSim 4.6: -0.75 m at 0.2 s, -7.4 m at 1 s).
  const h = await coordinate(page, 'ball_h');
  expect(Number.isFinite(h)).toBe(true);
  expect(h).toBeLessThan(-0.3);
  await expect(page.getByTestId('model-status')).not.toContainText(/error|not supported/i);
  expect(errors).toEqual([]);
});

test('a model of a spring, a bushing, a PathSpring and a Ligament by link with steps=N: the CLI run', async ({
  page,
}) => {
  const file = fixture(SYNTHETIC);
  await page.route(`**/models/${SYNTHETIC}`, (route) =>
    route.fulfill({ path: file, contentType: 'text/xml' }),
  );
  const steps = 200;
  await open(page, `#steps=${steps}&model=models%2F${SYNTHETIC}`);
  await expect(page.locator('body')).toHaveAttribute('data-model', SYNTHETIC);
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  await expectModelReadoutsEqual(page, file, modelCliRun(file, steps * (await physicsStep(page))));
});
