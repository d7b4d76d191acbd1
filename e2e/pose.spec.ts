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

test('a target link bends the knee; dragging a muscle slider takes over from the controller', async ({
  page,
}) => {
  await open(page, '#target=knee_angle_r:-1.0472&pelvis=fixed&preset=seed');
  await expect(page.locator('[data-role="pose-control"] input')).toBeChecked();
  await expect.poll(() => coordinate(page, 'knee_angle_r'), { timeout: 30_000 }).toBeLessThan(-45);
  await page.locator('.lil-controller.lil-string input').fill('tib_ant');
  const row = page.locator('[data-muscle="tib_ant_r"]');
  await expect(row).toBeVisible();
  const slider = row.locator('.lil-slider');
  const box = (await slider.boundingBox())!;
  await page.mouse.move(box.x + 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width + 20, box.y + box.height / 2, { steps: 5 });
  await page.mouse.up();
  // Pose control off; the link keeps the controller's excitations (so more than the dragged muscle) instead.
  await expect(page.locator('[data-role="pose-control"] input')).not.toBeChecked();
  await expect(page).not.toHaveURL(/target=/);
  await expect(page).toHaveURL(/#a=.*tib_ant_r:1[,&]/);
  const a = /#a=([^&]*)/.exec(page.url())![1]!.split(',');
  expect(a.length).toBeGreaterThan(1);
});
