// Mesh contact in the browser: opensim-core's EF bouncing ball (an ElasticFoundationForce on its sphere.obj
// ContactMesh) picked without its mesh is refused with the ContactMesh and the file named, gait2392 running on;
// picked with it, it opens and runs; by a link (its mesh fetched beside it) with pelvis=free and steps=N it
// pauses at N with every readout the same double as the CLI's run of the same file.
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import { expectModelReadoutsEqual, modelCliRun, open, physicsStep, simStep } from './helpers.ts';

const fixture = (f: string) =>
  fileURLToPath(new URL(`../tests/fixtures/opensim/contact/${f}`, import.meta.url));
const BALL = fixture('BouncingBallModelEF.osim');
const MESH = fixture('sphere.obj');
const NAME = 'BouncingBallModelEF.osim';

test('the EF ball picked without its mesh is refused by name; with it, it opens and runs', async ({
  page,
}) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await open(page, '#pelvis=free');
  await page.getByTestId('model-file').setInputFiles([BALL]);
  await expect(page.getByTestId('model-status')).toContainText(
    "ContactMesh 'sphere': its mesh file 'sphere.obj' was not among the files given with the model",
  );
  // gait2392 runs on: no model open.
  expect((await page.locator('body').getAttribute('data-model')) ?? '').toBe('');
  const before = await simStep(page);
  await expect.poll(() => simStep(page), { timeout: 30_000 }).toBeGreaterThan(before);
  await page.getByTestId('model-file').setInputFiles([BALL, MESH]);
  await expect(page.locator('body')).toHaveAttribute('data-model', NAME);
  await expect(page.getByTestId('model-status')).not.toContainText(/error|not supported|not opened/i);
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBeGreaterThan(100);
  expect(errors).toEqual([]);
});

test('the EF ball by link with pelvis=free and steps=N: its mesh fetched beside it, the CLI run', async ({
  page,
}) => {
  await page.route(`**/models/${NAME}`, (route) => route.fulfill({ path: BALL, contentType: 'text/xml' }));
  await page.route('**/models/Geometry/sphere.obj', (route) => route.fulfill({ status: 404 }));
  await page.route('**/models/sphere.obj', (route) =>
    route.fulfill({ path: MESH, contentType: 'text/plain' }),
  );
  const steps = 150;
  await open(page, `#pelvis=free&steps=${steps}&model=models%2F${NAME}`);
  // A link's model is named by its URL's base name, in lower case.
  await expect(page.locator('body')).toHaveAttribute('data-model', NAME.toLowerCase());
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  await expectModelReadoutsEqual(
    page,
    BALL,
    modelCliRun(BALL, steps * (await physicsStep(page)), ['--pelvis', 'free']),
  );
});
