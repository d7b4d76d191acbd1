// The pose controller in the browser: a named pose chosen in the panel, and the muscles alone take
// the knee there; the link then holds the target.
import { expect, type Page, test } from '@playwright/test';
import { NAMED_POSES } from '../src/ui/poses.ts';
import { coordinate, dragSliderToFull, open, simTime, track } from './helpers.ts';

test('choosing "Knee 60 deg" settles the right knee within 3 deg of -60 (t = 2-3 s), the sliders follow the controller, the link holds the target', async ({
  page,
}) => {
  const preset = NAMED_POSES.find((p) => p.id === 'knee-60')!;
  await open(page, '#pelvis=fixed&preset=seed');
  // Let the run get past t = 3 s first, so the restart the preset makes is seen as a drop in time (the restarted
  // run takes 3 s of wall time to get back there).
  await expect.poll(() => simTime(page), { timeout: 30_000 }).toBeGreaterThan(3);
  const before = await simTime(page);
  await page.locator('[data-folder="pose"] > .lil-title').click();
  await page.locator(`[data-pose="${preset.id}"] button`).click();
  await expect.poll(() => simTime(page), { intervals: [20] }).toBeLessThan(Math.min(before, 3) - 0.5);
  // The controller's excitations on the sliders while the knee moves (and later once it holds).
  const moving = await sliderValues(page);
  await expect(page).toHaveURL(/#target=knee_angle_r:-1\.0472&pelvis=fixed&preset=seed$/);
  await expect(page.locator('[data-role="pose-control"] input')).toBeChecked();
  await track(page, ['knee_angle_r'], 2, 50_000);
  const held = await sliderValues(page);
  // Settled: over the last second of a 3 s run the knee never leaves -60 +- 3 deg; the other knee, which has no
  // target, is held straight where it started.
  const k = await track(page, ['knee_angle_r', 'knee_angle_l'], 3, 50_000);
  expect(k.knee_angle_r!.min).toBeGreaterThan(-63);
  expect(k.knee_angle_r!.max).toBeLessThan(-57);
  expect(Math.max(Math.abs(k.knee_angle_l!.min), Math.abs(k.knee_angle_l!.max))).toBeLessThan(3);
  // The sliders show the controller's choice, live: some muscle pulls well above the 0.01 floor every muscle
  // gets (the hamstrings hold the knee), and the values changed between the reach and the hold.
  expect(Math.max(...Object.values(held))).toBeGreaterThan(0.05);
  expect(Object.keys(held).filter((m) => held[m] !== moving[m]).length).toBeGreaterThan(0);
});

/** Every muscle slider's number box, by muscle id. */
function sliderValues(page: Page): Promise<Record<string, number>> {
  return page
    .locator('[data-muscle]')
    .evaluateAll((rows) =>
      Object.fromEntries(
        rows.map((r) => [
          r.getAttribute('data-muscle')!,
          Number((r.querySelector('input') as HTMLInputElement | null)?.value),
        ]),
      ),
    );
}

test('a target link bends the knee; dragging a muscle slider takes over from the controller', async ({
  page,
}) => {
  await open(page, '#target=knee_angle_r:-1.0472&pelvis=fixed&preset=seed');
  await expect(page.locator('[data-role="pose-control"] input')).toBeChecked();
  await expect.poll(() => coordinate(page, 'knee_angle_r'), { timeout: 30_000 }).toBeLessThan(-45);
  await dragSliderToFull(page, 'tib_ant_r');
  // Pose control off; the link keeps the controller's excitations (so more than the dragged muscle) instead.
  await expect(page.locator('[data-role="pose-control"] input')).not.toBeChecked();
  await expect(page).not.toHaveURL(/target=/);
  await expect(page).toHaveURL(/#a=.*tib_ant_r:1[,&]/);
  const a = /#a=([^&]*)/.exec(page.url())![1]!.split(',');
  expect(a.length).toBeGreaterThan(1);
});
