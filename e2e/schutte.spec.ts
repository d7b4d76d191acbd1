// A model of Schutte1993Muscles on the page: arm26 with its muscles made Schutte1993Muscle (a 2.x file's name,
// read as Schutte1993Muscle_Deprecated; the class's defaults for its curves) picked with the model file button
// gets sliders like any other model's, the status line names the class, and the biceps flex the elbow.
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect, test } from '@playwright/test';
import { coordinate, open, simStep } from './helpers.ts';

const ARM26 = fileURLToPath(new URL('./fixtures/arm26/arm26.osim', import.meta.url));

test('arm26 of Schutte muscles: its sliders, its class in the status line, the biceps flex the elbow', async ({
  page,
}) => {
  const dir = mkdtempSync(join(tmpdir(), 'musclepose-schutte-'));
  const file = join(dir, 'arm26_schutte.osim');
  writeFileSync(file, readFileSync(ARM26, 'utf8').replaceAll('Thelen2003Muscle', 'Schutte1993Muscle'));
  try {
    await open(page, '#cam=0.5,0.6,0.9,0,0.45,0');
    await page.getByTestId('model-file').setInputFiles([file]);
    const status = page.getByTestId('model-status');
    await expect(status).toContainText(
      'arm26_schutte.osim: 3 bodies, 6 muscles, 2 coordinates; Schutte1993Muscle_Deprecated',
    );
    const panel = page.getByTestId('model-panel');
    await expect(panel).toBeVisible();
    await expect(panel.locator('[data-muscle]')).toHaveCount(6);
    const before = await simStep(page);
    await expect.poll(() => simStep(page), { timeout: 20_000 }).toBeGreaterThan(before);

    const start = await coordinate(page, 'r_elbow_flex');
    for (const muscle of ['BIClong', 'BICshort']) {
      const input = panel.locator(`[data-muscle="${muscle}"] input`);
      await input.fill('1');
      await input.press('Enter');
      await expect(input).toHaveValue('1');
    }
    // r_elbow_flex (deg) increases: the elbow flexes.
    await expect
      .poll(() => coordinate(page, 'r_elbow_flex'), { timeout: 30_000 })
      .toBeGreaterThan(start + 20);
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
});
