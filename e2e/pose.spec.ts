// The pose controller in the browser (issue #5): a pose preset chosen in the panel, and the muscles alone take
// the knee there; the link then holds the target.
import { expect, test } from '@playwright/test';
import { POSE_PRESETS } from '../src/ui/presets.ts';
import { coordinate, open, simTime, track } from './helpers.ts';

test('choosing "Knee 60 deg" bends the right knee to within 3 deg of -60 and the link holds the target', async ({
  page,
}) => {
  const preset = POSE_PRESETS.find((p) => p.id === 'knee-60')!;
  await open(page, '#pelvis=fixed&preset=seed');
  // Let the run get past t = 2 s first, so the restart the preset makes is seen as a drop in time.
  await expect.poll(() => simTime(page), { timeout: 30_000 }).toBeGreaterThan(2);
  await page.locator('[data-folder="pose"] > .lil-title').click();
  await page.locator(`[data-pose-preset="${preset.id}"] button`).click();
  await expect.poll(() => simTime(page), { intervals: [20] }).toBeLessThan(1.5);
  await expect(page).toHaveURL(/#target=knee_angle_r:-1\.0472&pelvis=fixed&preset=seed$/);
  await expect(page.locator('[data-role="pose-control"] input')).toBeChecked();
  const k = await track(page, ['knee_angle_r', 'knee_angle_l'], 3, 90_000);
  expect(Math.abs(k.knee_angle_r!.last + 60)).toBeLessThan(3);
  // The other knee has no target: held straight where it started.
  expect(Math.abs(k.knee_angle_l!.last)).toBeLessThan(3);
  expect(Math.abs((await coordinate(page, 'knee_angle_r')) + 60)).toBeLessThan(3);
  // The controller's excitations reach the muscle sliders: some muscle's slider is off zero.
  const slidersOn = await page
    .locator('[data-muscle] input[type="number"], [data-muscle] input')
    .evaluateAll((inputs) => inputs.filter((i) => Number((i as HTMLInputElement).value) > 0).length);
  expect(slidersOn).toBeGreaterThan(0);
});
