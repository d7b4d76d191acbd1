// A phone (390 x 844, touch): the panel is a bottom sheet, closed at start, the body has the screen, nothing
// scrolls sideways, sliders move by touch, every control can be reached; a desktop keeps the panel beside the view.
import { type CDPSession, expect, type Page, test } from '@playwright/test';
import { DEFAULT_STATE, encodeHash } from '../src/ui/urlState.ts';
import { installPngPixels, MUSCLES, open, simStep } from './helpers.ts';

/** Sampling step (CSS px) of the coverage grid. */
const GRID = 5;

/**
 * The share of the screen where the 3D view is what a touch reaches (no element over it), sampled every GRID px,
 * and the rectangle those samples span.
 */
async function viewCoverage(page: Page) {
  return page.evaluate((step) => {
    const canvas = document.querySelector('[data-testid="scene"]');
    let hit = 0;
    let all = 0;
    for (let y = step / 2; y < innerHeight; y += step) {
      for (let x = step / 2; x < innerWidth; x += step) {
        all++;
        if (document.elementFromPoint(x, y) === canvas) hit++;
      }
    }
    return { share: hit / all, width: innerWidth, height: innerHeight };
  }, GRID);
}

/**
 * The body's bounds on the screen (CSS px): the pixels of a screenshot, outside the panel, that are muscle (at rest
 * every muscle is the seed scale's red; the panel's colour key is red too) or bone (ivory, as e2e/bones.spec.ts
 * sorts them), and how many of them are not on the 3D view.
 */
async function bodyBounds(page: Page) {
  const png = (await page.screenshot()).toString('base64');
  await installPngPixels(page);
  return page.evaluate(async (b64) => {
    const c = await window.pngPixels!(b64);
    const d = c.data;
    const scene = document.querySelector('[data-testid="scene"]');
    const panel = document.getElementById('panel')!;
    const scale = c.width / innerWidth;
    let red = 0;
    let bone = 0;
    let outside = 0;
    let [x0, y0, x1, y1] = [Number.POSITIVE_INFINITY, Number.POSITIVE_INFINITY, -1, -1];
    for (let i = 0; i < d.length; i += 4) {
      const [r, g, b] = [d[i]!, d[i + 1]!, d[i + 2]!];
      const muscle = r > 150 && g < 90 && b < 90;
      const ivory = r > 90 && g > 80 && r >= g && g >= b && r - b > 10 && r - g < 40;
      if (!muscle && !ivory) continue;
      const p = i / 4;
      const x = (p % c.width) / scale;
      const y = Math.floor(p / c.width) / scale;
      const at = document.elementFromPoint(x, y);
      if (at && panel.contains(at)) continue;
      if (muscle) red++;
      else bone++;
      if (at !== scene) outside++;
      x0 = Math.min(x0, x);
      y0 = Math.min(y0, y);
      x1 = Math.max(x1, x);
      y1 = Math.max(y1, y);
    }
    const v = scene!.getBoundingClientRect();
    return {
      red,
      bone,
      outside,
      box: { x0, y0, x1, y1 },
      canvas: { x0: v.left, y0: v.top, x1: v.right, y1: v.bottom },
    };
  }, png);
}

async function noSidewaysScroll(page: Page): Promise<void> {
  const s = await page.evaluate(() => {
    const before = { width: document.scrollingElement!.scrollWidth, inner: innerWidth };
    // Even a script cannot scroll the page sideways.
    window.scrollTo(500, 0);
    const x = window.scrollX;
    window.scrollTo(0, 0);
    return { ...before, x };
  });
  expect(s.width).toBeLessThanOrEqual(s.inner);
  expect(s.x).toBe(0);
}

/** A one-finger drag through Chromium's input pipeline (Playwright's touchscreen only taps). */
async function touchDrag(
  cdp: CDPSession,
  from: { x: number; y: number },
  to: { x: number; y: number },
  steps = 8,
): Promise<void> {
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [from] });
  for (let i = 1; i <= steps; i++) {
    const p = { x: from.x + ((to.x - from.x) * i) / steps, y: from.y + ((to.y - from.y) * i) / steps };
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: [p] });
  }
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
}

test.describe('phone', () => {
  test.use({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });

  test('opens with the panel closed, the whole body in view on most of the screen, nothing scrolling sideways', async ({
    page,
  }) => {
    await open(page, encodeHash(DEFAULT_STATE, MUSCLES));
    expect(await page.evaluate(() => matchMedia('(pointer: coarse)').matches)).toBe(true);
    const toggle = page.getByTestId('panel-toggle');
    await expect(toggle).toBeVisible();
    await expect(toggle).toHaveAttribute('aria-expanded', 'false');
    await expect(page.locator('#panel')).toBeHidden();
    // The open button is a touch target: at least 44 x 44 CSS px.
    const t = (await toggle.boundingBox())!;
    expect(Math.min(t.width, t.height)).toBeGreaterThanOrEqual(44);

    const cover = await viewCoverage(page);
    // Measured: 0.668 (the view above the drawer's bar and the readouts); the issue asks for 0.4.
    expect(cover.share).toBeGreaterThanOrEqual(0.6);

    await expect(page.locator('body[data-bones="loaded"]')).toBeAttached();
    const m = await bodyBounds(page);
    expect(m.red).toBeGreaterThan(500);
    expect(m.bone).toBeGreaterThan(2000);
    // Every pixel of the body is on the uncovered view, none at its edges, and the body is most of the screen's
    // height (measured: 0.56, 470 of 844 px, framed below the view's top buttons; 0.60 before).
    expect(m.outside).toBe(0);
    expect((m.box.y1 - m.box.y0) / 844).toBeGreaterThan(0.5);
    expect(m.box.x0).toBeGreaterThan(m.canvas.x0 + 2);
    expect(m.box.y0).toBeGreaterThan(m.canvas.y0 + 2);
    expect(m.box.x1).toBeLessThan(m.canvas.x1 - 2);
    expect(m.box.y1).toBeLessThan(m.canvas.y1 - 2);

    await noSidewaysScroll(page);
    // The readouts show; the plots are folded away and unfold with a tap, no wider than the screen.
    await expect(page.locator('[data-coordinate="knee_angle_r"]')).toBeVisible();
    const plots = page.locator('.plots');
    await expect(plots).toBeHidden();
    await page.getByTestId('plots-toggle').tap();
    await expect(plots).toBeVisible();
    for (const chart of await page.locator('.plot .uplot').all()) {
      const b = (await chart.boundingBox())!;
      expect(b.x).toBeGreaterThanOrEqual(0);
      expect(b.x + b.width).toBeLessThanOrEqual(390);
    }
    await noSidewaysScroll(page);
    await page.getByTestId('plots-toggle').tap();
    await expect(plots).toBeHidden();
  });

  test('a standing link (the pelvis free, the body upright) frames the whole body below the buttons on the view', async ({
    page,
  }) => {
    await open(page, '#target=&pelvis=free&preset=seed&steps=500');
    await expect.poll(() => simStep(page), { timeout: 30_000 }).toBe(500);
    await expect(page.locator('body[data-bones="loaded"]')).toBeAttached();
    // The buttons on the view's top edge, then hidden, so that what they covered is seen.
    const overlays = [page.locator('.timeline'), page.getByTestId('reset-view')];
    let below = 0;
    for (const o of overlays) {
      const b = (await o.boundingBox())!;
      below = Math.max(below, b.y + b.height);
      await o.evaluate((e) => {
        (e as HTMLElement).style.visibility = 'hidden';
      });
    }
    const m = await bodyBounds(page);
    expect(m.bone).toBeGreaterThan(2000);
    expect(m.outside).toBe(0);
    // Measured: the skull's top at 64 px, the buttons' bottom at 43, the body 0.56 of the screen's height; the
    // skull's top was at 23, under the motion bar's "Walk sample", before the framing kept the buttons' rows clear.
    expect(m.box.y0).toBeGreaterThan(below);
    expect(m.box.y1).toBeLessThan(m.canvas.y1 - 2);
    expect((m.box.y1 - m.box.y0) / 844).toBeGreaterThan(0.5);
  });

  test('the sheet opens with the body still in view, a slider moves by touch, a swipe scrolls, and it closes', async ({
    page,
  }) => {
    await open(page, encodeHash(DEFAULT_STATE, MUSCLES));
    const toggle = page.getByTestId('panel-toggle');
    await toggle.tap();
    await expect(toggle).toHaveAttribute('aria-expanded', 'true');
    await expect(page.locator('#panel')).toBeVisible();
    // The view shrinks above the sheet and keeps the whole body.
    await expect(page.locator('body[data-bones="loaded"]')).toBeAttached();
    const m = await bodyBounds(page);
    expect(m.red).toBeGreaterThan(200);
    expect(m.bone).toBeGreaterThan(500);
    expect(m.outside).toBe(0);
    expect(m.box.y0).toBeGreaterThan(m.canvas.y0 + 2);
    expect(m.box.y1).toBeLessThan(m.canvas.y1 - 2);
    expect((await viewCoverage(page)).share).toBeGreaterThan(0.3);
    await noSidewaysScroll(page);

    const cdp = await page.context().newCDPSession(page);
    // A vertical swipe that starts on a slider scrolls the list and leaves the slider alone.
    await page.locator('.lil-title', { hasText: 'Right leg' }).tap();
    await page.locator('.lil-title', { hasText: 'Knee extensors' }).first().tap();
    const row = page.locator('[data-muscle="rect_fem_r"]');
    await row.scrollIntoViewIfNeeded();
    const list = page.locator('#panel .lil-root > .lil-children');
    const scrolled = await list.evaluate((e) => e.scrollTop);
    const s = (await row.locator('.lil-slider').boundingBox())!;
    expect(s.height).toBeGreaterThanOrEqual(44);
    const mid = { x: s.x + s.width / 2, y: s.y + s.height / 2 };
    await touchDrag(cdp, mid, { x: mid.x + 4, y: mid.y - 200 });
    await expect.poll(() => list.evaluate((e) => e.scrollTop)).toBeGreaterThan(scrolled + 50);
    await page.waitForTimeout(400);
    expect(page.url()).not.toContain('rect_fem_r');

    // A sideways drag along the slider sets the excitation: past the right end, 1.
    await row.scrollIntoViewIfNeeded();
    const b = (await row.locator('.lil-slider').boundingBox())!;
    const y = b.y + b.height / 2;
    await touchDrag(cdp, { x: b.x + 4, y }, { x: b.x + b.width + 20, y }, 10);
    await expect(page).toHaveURL(/#a=rect_fem_r:1&/);
    await expect(row.locator('input')).toHaveValue('1');

    await toggle.tap();
    await expect(toggle).toHaveAttribute('aria-expanded', 'false');
    await expect(page.locator('#panel')).toBeHidden();
    expect((await viewCoverage(page)).share).toBeGreaterThanOrEqual(0.6);
    await expect(page).toHaveURL(/#a=rect_fem_r:1&/);
  });

  test('every control can be reached in the sheet: on screen, on top, 44 px tall', async ({ page }) => {
    // Standing: the push controls are enabled too.
    await open(page, encodeHash({ ...DEFAULT_STATE, pelvis: 'free' }, MUSCLES));
    await page.getByTestId('panel-toggle').tap();
    // Open every folder, outer ones first (document order).
    await page.evaluate(() => {
      for (const t of document.querySelectorAll<HTMLElement>('#panel .lil-gui.lil-closed > .lil-title'))
        t.click();
    });
    await expect(page.locator('#panel .lil-gui.lil-closed')).toHaveCount(0);
    // lil-gui animates a folder's height as it opens.
    await expect(page.locator('#panel .lil-transition')).toHaveCount(0);
    await expect(page.locator('#panel .lil-disabled')).toHaveCount(0);
    const report = await page.evaluate(() => {
      const bad: string[] = [];
      const controllers = [...document.querySelectorAll<HTMLElement>('#panel .lil-controller')];
      for (const c of controllers) {
        c.scrollIntoView({ block: 'center' });
        const r = c.getBoundingClientRect();
        const name = c.querySelector('.lil-name')?.textContent ?? '?';
        if (r.left < 0 || r.right > innerWidth || r.top < 0 || r.bottom > innerHeight)
          bad.push(`${name}: off screen`);
        const widget = c.querySelector<HTMLElement>('.lil-widget');
        const w = widget?.getBoundingClientRect();
        if (!w || w.height < 44) bad.push(`${name}: widget ${w?.height ?? 0} px tall`);
        const x = w ? w.left + w.width / 2 : r.left + r.width / 2;
        const y = w ? w.top + w.height / 2 : r.top + r.height / 2;
        const top = document.elementFromPoint(x, y);
        if (!top || !c.contains(top)) bad.push(`${name}: covered by ${top?.tagName}.${top?.className}`);
      }
      return { count: controllers.length, bad };
    });
    // 92 muscles and the rest of the panel.
    expect(report.count).toBeGreaterThan(92 + 20);
    expect(report.bad).toEqual([]);
    await noSidewaysScroll(page);
  });
});

test.describe('phone, the motion bar', () => {
  test.use({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });

  test('playing the walk sample, every control of the motion bar is on screen and on top', async ({
    page,
  }) => {
    await open(page, encodeHash(DEFAULT_STATE, MUSCLES));
    await page.getByTestId('motion-sample').tap();
    await expect(page.getByTestId('motion-close')).toBeVisible();
    const bad = await page.evaluate(() => {
      const out: string[] = [];
      for (const c of document.querySelectorAll<HTMLElement>(
        '.timeline button, .timeline input, .timeline select',
      )) {
        // The file input is visually hidden inside its label (the label is the control).
        const target = c.closest('label') ?? c;
        const r = target.getBoundingClientRect();
        const name = c.dataset.testid ?? target.textContent ?? c.tagName;
        if (r.width === 0) continue;
        if (r.left < 0 || r.right > innerWidth || r.top < 0 || r.bottom > innerHeight)
          out.push(`${name}: off screen`);
        const top = document.elementFromPoint(r.left + r.width / 2, r.top + r.height / 2);
        if (!top || !target.contains(top)) out.push(`${name}: covered by ${top?.tagName}`);
      }
      return out;
    });
    expect(bad).toEqual([]);
    await noSidewaysScroll(page);
    await page.getByTestId('motion-close').tap();
    await expect(page.getByTestId('motion-close')).toBeHidden();
  });
});

test.describe('desktop 1280 x 800', () => {
  test('keeps the panel beside the view, the plots open and no drawer button', async ({ page }) => {
    await open(page, encodeHash(DEFAULT_STATE, MUSCLES));
    await expect(page.getByTestId('panel-toggle')).toBeHidden();
    const panel = (await page.locator('#panel').boundingBox())!;
    expect(panel).toEqual({ x: 940, y: 0, width: 340, height: 800 });
    const view = (await page.getByTestId('scene').boundingBox())!;
    expect(view.x).toBe(0);
    expect(view.width).toBe(940);
    // Measured: 406.6 px with the plots' live legends (412 before them, with two static legends).
    expect(view.height).toBeGreaterThanOrEqual(400);
    await expect(page.locator('.plots')).toBeVisible();
    await noSidewaysScroll(page);
  });
});
