// PrescribedForces and body actuators in the browser: the generator's body-actuator model (two PointActuators,
// two PointToPointActuators, two TorqueActuators) by a link with `u=` and steps=N: each actuator a slider in the
// "Actuators" folder, labelled with its bodies and unit, at its control times its optimal force, and every
// readout at N the same double as the CLI's run of the same file with those controls; the generator's
// PrescribedForce model picked with the file button runs, its forces of time swinging it, no error.
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import { coordinate, expectModelReadoutsEqual, modelCliRun, open, physicsStep, simStep } from './helpers.ts';

const fixture = (file: string) =>
  fileURLToPath(new URL(`../tests/fixtures/opensim/forces/${file}`, import.meta.url));
const ACTUATORS = 'body_actuators.osim';
const PRESCRIBED = 'prescribed_force.osim';

test("body actuators by link with u= and steps=N: sliders in N and N m on their bodies, the CLI's run", async ({
  page,
}) => {
  const file = fixture(ACTUATORS);
  await page.route(`**/models/${ACTUATORS}`, (route) =>
    route.fulfill({ path: file, contentType: 'text/xml' }),
  );
  const steps = 150;
  await open(page, `#steps=${steps}&model=models%2F${ACTUATORS}&u=hip_torque:1,push_local:0.5`);
  await expect(page.locator('body')).toHaveAttribute('data-model', ACTUATORS);
  const folder = page.locator('[data-testid="model-panel"] [data-folder="actuators"]');
  await expect(folder.locator('.lil-title').first()).toHaveText('Actuators');
  // 1 x 8 N m and 0.5 x 30 N.
  await expect(page.locator('[data-actuator="hip_torque"] input')).toHaveValue('8');
  await expect(page.locator('[data-actuator="hip_torque"] .lil-name')).toHaveText(
    'hip_torque → thigh / ground (N m)',
  );
  await expect(page.locator('[data-actuator="push_local"] input')).toHaveValue('15');
  await expect(page.locator('[data-actuator="push_local"] .lil-name')).toHaveText('push_local → shank (N)');
  await expect(page.locator('[data-actuator="p2p_local"] .lil-name')).toHaveText(
    'p2p_local → sled / shank (N)',
  );
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  await expectModelReadoutsEqual(
    page,
    file,
    modelCliRun(file, steps * (await physicsStep(page)), [
      '--activations',
      JSON.stringify({ hip_torque: 1, push_local: 0.5 }),
    ]),
  );
});

test('a model of PrescribedForces from the file button runs, its forces of time acting, no error', async ({
  page,
}) => {
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await open(page, '');
  await page.getByTestId('model-file').setInputFiles([fixture(PRESCRIBED)]);
  await expect(page.getByTestId('model-status')).toContainText(
    `${PRESCRIBED}: 3 bodies, 0 muscles, 3 coordinates`,
  );
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBeGreaterThan(200);
  // The cart on its slider, pushed by its force of time (OpenSim 4.6: 0.2 m at rest, 0.30 at 0.2 s, 0.62 at 0.4 s).
  await expect.poll(() => coordinate(page, 'cart_x'), { timeout: 30_000 }).toBeGreaterThan(0.3);
  await expect(page.getByTestId('model-status')).not.toContainText(/error|not supported/i);
  expect(errors).toEqual([]);
});
