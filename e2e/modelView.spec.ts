// A loaded model's view: the angle strip plots its own coordinates (arm26's shoulder and elbow, with finite
// values; gait2354's hip flexion, knee and ankle, a translation in metres), a chooser changes which; the camera
// frames its bodies when it opens (on a desktop and on a phone), not again once the user has moved it, keeps a
// model link's cam=, and gait2392's strip and camera come back with gait2392.
import { fileURLToPath } from 'node:url';
import { expect, type Page, test } from '@playwright/test';
import { installPngPixels, open, simStep } from './helpers.ts';

const fixture = (p: string) => fileURLToPath(new URL(`./fixtures/arm26/${p}`, import.meta.url));
const ARM26 = fixture('arm26.osim');
const GAIT2354 = fileURLToPath(new URL('./fixtures/gait2354/gait2354_simbody.osim', import.meta.url));
const MESHES = ['arm_r_humerus.vtp', 'arm_r_ulna.vtp', 'arm_r_radius.vtp'].map((m) =>
  fixture(`Geometry/${m}`),
);

/** The angle strip's legend: each line's label, its coordinate and its newest value. */
async function strip(page: Page): Promise<{ label: string; coordinate: string; last: number }[]> {
  return page
    .getByTestId('angle-plot')
    .locator('.u-legend .u-series')
    .evaluateAll((rows) =>
      rows.slice(1).map((r) => ({
        label: r.querySelector('.u-label')?.textContent ?? '',
        coordinate: (r as HTMLElement).dataset.plotCoordinate ?? '',
        last: Number((r as HTMLElement).dataset.last),
      })),
    );
}

const samples = (page: Page) =>
  page
    .getByTestId('angle-plot')
    .getAttribute('data-samples')
    .then((v) => Number(v ?? 0));

/**
 * The box (canvas px) around the pixels the body is drawn with: bone (0xe6dccb, lit) and muscle colours are warm
 * (red above blue), the background, the grid and the shadows blue-grey; and the canvas's size.
 */
async function bodyBox(page: Page): Promise<{ width: number; height: number; w: number; h: number }> {
  const png = (await page.getByTestId('scene').screenshot()).toString('base64');
  await installPngPixels(page);
  return page.evaluate(async (b64) => {
    const c = await window.pngPixels!(b64);
    const d = c.data;
    let x0 = c.width;
    let y0 = c.height;
    let x1 = -1;
    let y1 = -1;
    for (let y = 0; y < c.height; y++) {
      for (let x = 0; x < c.width; x++) {
        const i = 4 * (y * c.width + x);
        if (d[i]! > 60 && d[i]! > d[i + 2]! + 10) {
          x0 = Math.min(x0, x);
          x1 = Math.max(x1, x);
          y0 = Math.min(y0, y);
          y1 = Math.max(y1, y);
        }
      }
    }
    return { width: c.width, height: c.height, w: Math.max(0, x1 - x0 + 1), h: Math.max(0, y1 - y0 + 1) };
  }, png);
}

/** The camera the view last drew from: position and target (m, to the millimetre). */
const camera = (page: Page) => page.getByTestId('scene').getAttribute('data-camera');

/** The model's panel button of this name. */
const modelButton = (page: Page, name: string | RegExp) =>
  page.locator('[data-testid="model-panel"] .lil-controller').filter({ hasText: name }).locator('button');

test("arm26's strip plots its shoulder and elbow, the chooser changes it, the camera frames it; gait2392's come back", async ({
  page,
}) => {
  await open(page, '');
  const gaitLegend = await strip(page);
  expect(gaitLegend.map((l) => l.label)).toEqual([
    'Hip R',
    'Hip L',
    'Knee R',
    'Knee L',
    'Ankle R',
    'Ankle L',
  ]);
  await expect.poll(() => samples(page)).toBeGreaterThan(5);
  const gaitCamera = await camera(page);

  await page.getByTestId('model-file').setInputFiles([ARM26, ...MESHES]);
  await expect(page.locator('body')).toHaveAttribute('data-model-meshes', '3');
  await expect.poll(() => simStep(page), { timeout: 30_000 }).toBeGreaterThan(200);
  await expect.poll(() => samples(page), { timeout: 20_000 }).toBeGreaterThan(5);
  await expect(page.getByTestId('angle-plot').locator('.u-title')).toHaveText('Coordinates (deg)');
  const lines = await strip(page);
  expect(lines.map((l) => [l.label, l.coordinate])).toEqual([
    ['Shoulder elev R', 'r_shoulder_elev'],
    ['Elbow flex R', 'r_elbow_flex'],
  ]);
  for (const l of lines) expect(Number.isFinite(l.last), l.coordinate).toBe(true);

  // The camera framed arm26: its bones and muscles span most of the view's height (measured 0.87 at 1280 x 800;
  // 0.31 before, in the whole-body view).
  const armBox = await bodyBox(page);
  expect(await camera(page)).not.toBe(gaitCamera);
  expect(armBox.h / armBox.height).toBeGreaterThan(0.7);
  expect(armBox.h / armBox.height).toBeLessThan(0.95);

  // The chooser: the elbow alone, then both again.
  const chooser = page.getByTestId('plot-chooser');
  await expect(chooser.locator('summary')).toHaveText('Coordinates plotted: 2 of 2');
  await chooser.locator('summary').click();
  await chooser.locator('input[data-plot-coordinate="r_shoulder_elev"]').uncheck();
  await expect(chooser.locator('summary')).toHaveText('Coordinates plotted: 1 of 2');
  expect((await strip(page)).map((l) => l.coordinate)).toEqual(['r_elbow_flex']);
  // Its history is kept: the line shows at once with the strip's samples.
  await expect.poll(async () => (await strip(page))[0]?.last).toBeGreaterThan(-1000);
  await chooser.locator('input[data-plot-coordinate="r_shoulder_elev"]').check();
  expect((await strip(page)).map((l) => l.coordinate)).toEqual(['r_shoulder_elev', 'r_elbow_flex']);

  // A muscle selected: its activation, fiber length in optimal fiber lengths and force over time (no curves).
  await page.locator('[data-testid="model-panel"] [data-muscle="BIClong"] .lil-name').click();
  const muscleChart = page.locator('.plot').nth(1);
  await expect(muscleChart.locator('.u-title')).toHaveText('BIClong');
  await expect
    .poll(async () => Number(await muscleChart.locator('.uplot').getAttribute('data-force')))
    .toBeGreaterThanOrEqual(0);
  const muscleOver = (await muscleChart.locator('.u-over').boundingBox())!;
  // The legend follows the pointer where the strip has samples: moved across it until it shows them (under load
  // the run's samples may not reach far along the time axis yet).
  let at = 0;
  await expect
    .poll(
      async () => {
        at = (at + 1) % 4;
        await page.mouse.move(
          muscleOver.x + muscleOver.width * (0.15 + 0.2 * at),
          muscleOver.y + muscleOver.height / 2,
        );
        // L/Lopt and force, read together (a redraw between two reads may clear them).
        return muscleChart.locator('.u-series .u-value').evaluateAll((cells) =>
          cells
            .slice(2)
            .map((c) => c.textContent)
            .join(' | '),
        );
      },
      { timeout: 30_000 },
    )
    .toMatch(/^\d\.\d{3} \| \d+ N$/);

  // The user zooms out: a restart of the model keeps that camera (it is not framed again).
  const scene = (await page.getByTestId('scene').boundingBox())!;
  await page.mouse.move(scene.x + scene.width / 2, scene.y + scene.height / 2);
  for (let i = 0; i < 4; i++) await page.mouse.wheel(0, 400);
  await expect(page).toHaveURL(/cam=/);
  await expect.poll(async () => (await bodyBox(page)).h).toBeLessThan(armBox.h * 0.6);
  const zoomed = await camera(page);
  await modelButton(page, 'Restart (t = 0)').click();
  await expect.poll(() => samples(page), { timeout: 20_000 }).toBeGreaterThan(5);
  expect(await camera(page)).toBe(zoomed);
  expect((await strip(page)).map((l) => l.coordinate)).toEqual(['r_shoulder_elev', 'r_elbow_flex']);

  // Back to gait2392: today's strip, no chooser, and its camera as it was (no cam= in the link, as before).
  await modelButton(page, 'Back to gait2392').click();
  await expect(page.getByTestId('model-panel')).toHaveCount(0);
  await expect(page.getByTestId('plot-chooser')).toHaveCount(0);
  await expect(page.getByTestId('angle-plot').locator('.u-title')).toHaveText(
    'Joint angles: hip flexion, knee, ankle',
  );
  expect((await strip(page)).map((l) => [l.label, l.coordinate])).toEqual([
    ['Hip R', 'hip_flexion_r'],
    ['Hip L', 'hip_flexion_l'],
    ['Knee R', 'knee_angle_r'],
    ['Knee L', 'knee_angle_l'],
    ['Ankle R', 'ankle_angle_r'],
    ['Ankle L', 'ankle_angle_l'],
  ]);
  await expect(page).not.toHaveURL(/cam=/);
  await expect.poll(() => camera(page)).toBe(gaitCamera);
});

test("a model link with cam= keeps the link's camera: a shared view of the model", async ({ page }) => {
  await page.route('**/models/arm26.osim', (route) =>
    route.fulfill({ path: ARM26, contentType: 'text/xml' }),
  );
  await page.route('**/models/Geometry/*.vtp', (route) => route.fulfill({ status: 404 }));
  await open(page, '#cam=0.5,0.6,0.9,0,0.45,0&model=models%2Farm26.osim');
  await expect(page.locator('body')).toHaveAttribute('data-model-meshes', '0');
  await expect.poll(() => simStep(page), { timeout: 30_000 }).toBeGreaterThan(100);
  expect(await camera(page)).toBe('0.500,0.600,0.900,0.000,0.450,0.000');
  await expect(page).toHaveURL(/cam=0\.5,0\.6,0\.9,0,0\.45,0/);
});

test("gait2354's strip: hip flexion, knee and ankle of both sides; a translation ticked is plotted in metres", async ({
  page,
}) => {
  await page.route('**/models/gait2354_simbody.osim', (route) =>
    route.fulfill({ path: GAIT2354, contentType: 'text/xml' }),
  );
  await page.route(/\/models\/.*\.vtp$/, (route) => route.fulfill({ status: 404 }));
  await open(page, '#model=models%2Fgait2354_simbody.osim');
  await expect(page.locator('body')).toHaveAttribute('data-model', 'gait2354_simbody.osim');
  await expect.poll(() => samples(page), { timeout: 30_000 }).toBeGreaterThan(5);
  expect((await strip(page)).map((l) => l.label)).toEqual([
    'Hip flexion R',
    'Hip flexion L',
    'Knee angle R',
    'Knee angle L',
    'Ankle angle R',
    'Ankle angle L',
  ]);
  const chooser = page.getByTestId('plot-chooser');
  await expect(chooser.locator('summary')).toHaveText('Coordinates plotted: 6 of 23');
  await chooser.locator('summary').click();
  await chooser.locator('input[data-plot-coordinate="pelvis_ty"]').check();
  // The held pelvis's height, in metres on its own axis, first (the pelvis comes first in the model).
  await expect(page.getByTestId('angle-plot').locator('.u-title')).toHaveText('Coordinates (m, deg)');
  // The list lies over the strip: closed, the strip is under the pointer.
  await chooser.locator('summary').click();
  await expect(chooser.locator('.plot-chooser-list')).toBeHidden();
  const over = (await page.getByTestId('angle-plot').locator('.u-over').boundingBox())!;
  await page.mouse.move(over.x + over.width * 0.8, over.y + over.height / 2);
  await expect(
    page.getByTestId('angle-plot').locator('.u-legend .u-series').nth(1).locator('.u-value'),
  ).toHaveText('0.950 m');
  await expect
    .poll(async () => (await strip(page))[0])
    .toEqual({
      label: 'Pelvis ty',
      coordinate: 'pelvis_ty',
      last: 0.95,
    });
  // Eight at most: with the eighth ticked the other boxes wait.
  await chooser.locator('summary').click();
  await chooser.locator('input[data-plot-coordinate="lumbar_extension"]').check();
  expect(await strip(page)).toHaveLength(8);
  await expect(chooser.locator('input:not(:checked)').first()).toBeDisabled();
  await expect(chooser.locator('input:disabled')).toHaveCount(23 - 8);
  // Default gives the six lines back.
  await chooser.getByRole('button', { name: 'Default' }).click();
  expect((await strip(page)).map((l) => l.coordinate)).toEqual([
    'hip_flexion_r',
    'hip_flexion_l',
    'knee_angle_r',
    'knee_angle_l',
    'ankle_angle_r',
    'ankle_angle_l',
  ]);
  // A press elsewhere closes the list, as a menu's.
  await page.getByTestId('scene').click({ position: { x: 5, y: 5 } });
  await expect(chooser.locator('.plot-chooser-list')).toBeHidden();
});

test.describe('phone', () => {
  test.use({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });

  test('arm26 by link fills the view above the controls', async ({ page }) => {
    await page.route('**/models/arm26.osim', (route) =>
      route.fulfill({ path: ARM26, contentType: 'text/xml' }),
    );
    await page.route('**/models/Geometry/*.vtp', (route) => {
      const name = new URL(route.request().url()).pathname.split('/').at(-1)!;
      const path = fixture(`Geometry/${name}`);
      return MESHES.includes(path) ? route.fulfill({ path }) : route.fulfill({ status: 404 });
    });
    await open(page, '#model=models%2Farm26.osim');
    await expect(page.locator('body')).toHaveAttribute('data-model-meshes', '3');
    await expect.poll(() => simStep(page), { timeout: 30_000 }).toBeGreaterThan(100);
    // Measured 0.84 of the height (0.31 in the whole-body view); the arm hangs: its box is tall and narrow.
    const box = await bodyBox(page);
    expect(box.h / box.height).toBeGreaterThan(0.7);
    expect(box.h / box.height).toBeLessThan(0.95);
  });
});
