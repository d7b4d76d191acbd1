// The plots' legends: units on every value, the values under the pointer.
import { expect, type Page, test } from '@playwright/test';
import { DEFAULT_STATE, encodeHash } from '../src/ui/urlState.ts';
import { MUSCLES, open } from './helpers.ts';

/** The legend values of chart `i` (joint angles, selected muscle, force-length, force-velocity) by label. */
async function legend(page: Page, i: number): Promise<Record<string, string>> {
  return page
    .locator('.plot')
    .nth(i)
    .locator('.u-legend .u-series')
    .evaluateAll((rows) =>
      Object.fromEntries(
        rows.map((r) => [
          r.querySelector('.u-label')?.textContent ?? '',
          r.querySelector('.u-value')?.textContent ?? '',
        ]),
      ),
    );
}

async function hover(page: Page, i: number, fx: number, fy = 0.5): Promise<void> {
  const over = (await page.locator('.plot').nth(i).locator('.u-over').boundingBox())!;
  await page.mouse.move(over.x + over.width * fx, over.y + over.height * fy);
}

test('the legends show the values under the pointer with their units', async ({ page }) => {
  await open(page, encodeHash({ ...DEFAULT_STATE, excitations: { rect_fem_r: 1 } }, MUSCLES));
  // Select the muscle from the panel (its name), so the muscle strip fills.
  await page.locator('.lil-controller.lil-string input').fill('rect_fem_r');
  await page.locator('[data-muscle="rect_fem_r"] .lil-name').click();
  await expect(page.locator('.plots')).toContainText('Rectus femoris (R)');
  await expect
    .poll(() => page.getByTestId('sim-time').getAttribute('data-value').then(Number))
    .toBeGreaterThan(2);

  const before = await legend(page, 0);
  expect(Object.keys(before)).toEqual(['t', 'Hip R', 'Hip L', 'Knee R', 'Knee L', 'Ankle R', 'Ankle L']);
  await hover(page, 0, 0.8);
  await expect.poll(async () => (await legend(page, 0)).t).toMatch(/^\d+\.\d\d s$/);
  const angles = await legend(page, 0);
  for (const name of ['Hip R', 'Knee R', 'Ankle L']) expect(angles[name]).toMatch(/^-?\d+\.\d°$/);
  // Another place, another time.
  await hover(page, 0, 0.3);
  await expect.poll(async () => (await legend(page, 0)).t).not.toBe(angles.t);
  // The muscle strip: its time and values, force in newtons.
  await hover(page, 1, 0.8);
  await expect.poll(async () => (await legend(page, 1)).t).toMatch(/^\d+\.\d\d s$/);
  const muscle = await legend(page, 1);
  expect(muscle.activation).toMatch(/^0\.\d{3}$|^1\.000$/);
  expect(muscle.force).toMatch(/^\d+ N$/);
  expect(muscle['L/Lopt']).toMatch(/^\d\.\d{3}$/);

  // The force-length curves under the pointer: the fiber length and each model's a fL.
  await hover(page, 2, 0.43);
  const fl = await legend(page, 2);
  expect(fl['L/Lopt']).toMatch(/^1\.0\d$/);
  for (const m of ['Thelen', 'Millard', 'De Groote']) expect(fl[m]).toMatch(/^\d\.\d{3}$/);
});
