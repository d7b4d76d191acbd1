// The colour-blind-safe muscle scale: one click in the panel, held by the link, and the lines drawn in it (blue
// at rest to orange fully active, src/ui/colour.ts), paused or running.
import { expect, type Page, test } from '@playwright/test';
import { C_MI, CB_FULL, CB_REST, type Rgb } from '../src/ui/colour.ts';
import { DEFAULT_STATE, encodeHash } from '../src/ui/urlState.ts';
import { dragSliderToFull, installPngPixels, MUSCLES, open } from './helpers.ts';

/** Canvas pixels within `tolerance` (per channel, 0..255) of each display colour. */
async function pixelsNear(page: Page, colours: Record<string, Rgb>, tolerance = 40) {
  const png = (await page.getByTestId('scene').screenshot()).toString('base64');
  await installPngPixels(page);
  return page.evaluate(
    async ([b64, colours, tolerance]) => {
      const c = await window.pngPixels!(b64);
      const d = c.data;
      const out: Record<string, number> = {};
      const targets = Object.entries(colours).map(([k, v]) => [k, v.map((x) => x * 255)] as const);
      for (const [k] of targets) out[k] = 0;
      for (let i = 0; i < d.length; i += 4) {
        for (const [k, t] of targets) {
          if (
            Math.abs(d[i]! - t[0]!) <= tolerance &&
            Math.abs(d[i + 1]! - t[1]!) <= tolerance &&
            Math.abs(d[i + 2]! - t[2]!) <= tolerance
          )
            out[k]!++;
        }
      }
      return out;
    },
    [png, colours, tolerance] as const,
  );
}

const COLOURS = { red: C_MI, blue: CB_REST, orange: CB_FULL };
const toggle = (page: Page) => page.locator('[data-role="colour-scale"] input');

test('the panel switches the muscles to the colour-blind scale and back; the link holds it', async ({
  page,
}) => {
  await open(page, encodeHash(DEFAULT_STATE, MUSCLES));
  const seed = await pixelsNear(page, COLOURS);
  expect(seed.red).toBeGreaterThan(500);
  expect(seed.blue).toBe(0);

  await toggle(page).click();
  await expect(page).toHaveURL(/&colour=cb$/);
  await expect(page.locator('#viewport')).toHaveAttribute('data-colour-scale', 'cb');
  await expect(page.getByTestId('colour-key')).toHaveAttribute('data-scale', 'cb');
  await expect.poll(async () => (await pixelsNear(page, COLOURS)).blue).toBeGreaterThan(500);
  expect((await pixelsNear(page, COLOURS)).red).toBe(0);

  await toggle(page).click();
  await expect(page).toHaveURL(/#pelvis=fixed&preset=seed$/);
  await expect.poll(async () => (await pixelsNear(page, COLOURS)).red).toBeGreaterThan(500);
  expect((await pixelsNear(page, COLOURS)).blue).toBe(0);
});

test('a link with colour=cb opens in it; an active muscle turns orange', async ({ page }) => {
  await open(page, `${encodeHash(DEFAULT_STATE, MUSCLES)}&colour=cb`);
  await expect(toggle(page)).toBeChecked();
  await expect(page.getByTestId('url-warnings')).toBeHidden();
  await expect.poll(async () => (await pixelsNear(page, COLOURS)).blue).toBeGreaterThan(500);
  expect((await pixelsNear(page, COLOURS)).orange).toBe(0);

  await dragSliderToFull(page, 'rect_fem_r');
  await expect(page).toHaveURL(/#a=rect_fem_r:1&pelvis=fixed&preset=seed&colour=cb$/);
  await expect
    .poll(async () => (await pixelsNear(page, COLOURS)).orange, { timeout: 10_000 })
    .toBeGreaterThan(30);
  expect((await pixelsNear(page, COLOURS)).red).toBe(0);
});

test('paused, the switch recolours the lines at once', async ({ page }) => {
  await open(page, encodeHash({ ...DEFAULT_STATE, steps: 0 }, MUSCLES));
  await expect.poll(async () => (await pixelsNear(page, COLOURS)).red).toBeGreaterThan(500);
  await toggle(page).click();
  await expect(page).toHaveURL(/steps=0&colour=cb$/);
  await expect.poll(async () => (await pixelsNear(page, COLOURS)).blue).toBeGreaterThan(500);
  expect((await pixelsNear(page, COLOURS)).red).toBe(0);
});

test('a bad colour value is named in the warning and the seed scale is kept', async ({ page }) => {
  await open(page, `${encodeHash(DEFAULT_STATE, MUSCLES)}&colour=viridis`);
  const warnings = page.getByTestId('url-warnings');
  await expect(warnings).toBeVisible();
  await expect(warnings).toContainText('colour: "viridis" is not seed or cb, using seed');
  await expect(toggle(page)).not.toBeChecked();
  await expect(page).toHaveURL(/#pelvis=fixed&preset=seed$/);
  expect((await pixelsNear(page, COLOURS)).red).toBeGreaterThan(500);
});
