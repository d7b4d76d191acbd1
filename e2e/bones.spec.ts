// The bones and the view in the browser: the bone meshes load after the first frame and are drawn (as many
// triangles as the file holds for the ragdoll's bodies), the simple view brings the capsules back (panel and
// link), the camera frames the whole body, follows the free pelvis, orbits and zooms by touch, and resets.
import { readFileSync } from 'node:fs';
import { type CDPSession, expect, type Page, test } from '@playwright/test';
import { decodeBoneAsset } from '../src/model/mesh/boneAsset.ts';
import { RAGDOLL_BODIES } from '../src/model/ragdoll/spec.ts';
import { installPngPixels, open, physicsStep, simCli, simStep } from './helpers.ts';

// Chromium here renders with SwiftShader: the app takes the bones simplified for software rendering.
const asset = decodeBoneAsset(new Uint8Array(readFileSync('public/bones-software.bin')));
const BONE_TRIANGLES = asset.meshes
  .filter((m) => (RAGDOLL_BODIES as readonly string[]).includes(m.body))
  .reduce((s, m) => s + m.triangles.length / 3, 0);

const scene = (page: Page) => page.getByTestId('scene');

/** Rows of the canvas holding bone-coloured pixels (beige: red >= green >= blue, not the blue-grey grid). */
async function boneRows(
  page: Page,
): Promise<{ top: number; bottom: number; height: number; pixels: number }> {
  const png = (await scene(page).screenshot()).toString('base64');
  await installPngPixels(page);
  return page.evaluate(async (b64) => {
    const c = await window.pngPixels!(b64);
    const d = c.data;
    let top = c.height;
    let bottom = -1;
    let pixels = 0;
    for (let i = 0; i < d.length; i += 4) {
      const r = d[i]!;
      const g = d[i + 1]!;
      const b = d[i + 2]!;
      if (r > 90 && g > 80 && r >= g && g >= b && r - b > 10 && r - g < 40) {
        const y = Math.floor(i / 4 / c.width);
        top = Math.min(top, y);
        bottom = Math.max(bottom, y);
        pixels++;
      }
    }
    return { top, bottom, height: c.height, pixels };
  }, png);
}

test('the bones load after the first frame and are drawn, filling the view', async ({ page }) => {
  await open(page, '#pelvis=fixed&preset=seed&steps=1');
  await expect(page.locator('body[data-bones="loaded"]')).toBeAttached();
  await expect(scene(page)).toHaveAttribute('data-view', 'bones');
  await expect(scene(page)).toHaveAttribute('data-bone-triangles', String(BONE_TRIANGLES));
  // The software file (22 mm grid): every bone of the legs, trunk, skull and arms, some 6 000 triangles.
  expect(BONE_TRIANGLES).toBeGreaterThan(5_000);
  const rows = await boneRows(page);
  // The whole body, at least half the view's height, none of it cut off at the top or bottom.
  expect((rows.bottom - rows.top) / rows.height).toBeGreaterThan(0.5);
  expect(rows.top).toBeGreaterThan(0);
  expect(rows.bottom).toBeLessThan(rows.height - 1);
  // The About folder gives the meshes' credit.
  await expect(page.locator('[data-folder="about"]')).toContainText('Bone geometry from the OpenSim models');
});

test('the first frame does not wait for the bones', async ({ page }) => {
  let release: () => void = () => {};
  const held = new Promise<void>((resolve) => {
    release = resolve;
  });
  let requested = false;
  await page.route('**/bones-software.bin', async (route) => {
    requested = true;
    await held;
    await route.continue();
  });
  await open(page, '#pelvis=fixed&preset=seed');
  // The first frame is on screen with the capsules while the bones are still on their way.
  await expect(page.locator('body[data-bones="loading"]')).toBeAttached();
  await expect(scene(page)).toHaveAttribute('data-view', 'simple');
  const order = await page.evaluate(() => {
    const first = performance.getEntriesByName('musclepose:first-frame')[0]!.startTime;
    const bones = performance
      .getEntriesByType('resource')
      .filter((e) => e.name.endsWith('/bones-software.bin'));
    return { first, bonesStart: bones[0]?.startTime ?? null };
  });
  expect(requested).toBe(true);
  // Not asked for before the first frame (a finished request would be listed with its start).
  if (order.bonesStart !== null) expect(order.bonesStart).toBeGreaterThanOrEqual(order.first);
  release();
  await expect(page.locator('body[data-bones="loaded"]')).toBeAttached();
  await expect(scene(page)).toHaveAttribute('data-view', 'bones');
  const timing = await page.evaluate(() => {
    const first = performance.getEntriesByName('musclepose:first-frame')[0]!.startTime;
    const bones = performance
      .getEntriesByType('resource')
      .find((e) => e.name.endsWith('/bones-software.bin'));
    return { first, bonesStart: bones!.startTime };
  });
  expect(timing.bonesStart).toBeGreaterThanOrEqual(timing.first);
});

test('the simple view: capsules from the panel and from the link', async ({ page }) => {
  await open(page, '#pelvis=fixed&preset=seed&steps=1');
  await expect(scene(page)).toHaveAttribute('data-view', 'bones');
  await page.locator('[data-role="simple-view"] input').check();
  await expect(scene(page)).toHaveAttribute('data-view', 'simple');
  await expect(scene(page)).toHaveAttribute('data-bone-triangles', '0');
  await expect(page).toHaveURL(/&view=simple/);

  await page.goto('about:blank');
  await open(page, '#pelvis=fixed&preset=seed&steps=1&view=simple');
  await expect(page.locator('body[data-bones="loaded"]')).toBeAttached();
  await expect(scene(page)).toHaveAttribute('data-view', 'simple');
  await expect(page.locator('[data-role="simple-view"] input')).toBeChecked();
  await page.locator('[data-role="simple-view"] input').uncheck();
  await expect(scene(page)).toHaveAttribute('data-bone-triangles', String(BONE_TRIANGLES));
  await expect(page).not.toHaveURL(/view=/);
});

test('a wrong view in the link is named and the bones are drawn', async ({ page }) => {
  await open(page, '#pelvis=fixed&preset=seed&view=xray');
  await expect(page.getByTestId('url-warnings')).toContainText('view: "xray" is not bones or simple');
  await expect(scene(page)).toHaveAttribute('data-view', 'bones');
});

/** The camera the link holds (cam=px,py,pz,tx,ty,tz), or null. */
async function cameraInUrl(page: Page): Promise<number[] | null> {
  const m = /cam=([-\d.,e]+)/.exec(page.url());
  return m ? m[1]!.split(',').map(Number) : null;
}

async function touch(
  cdp: CDPSession,
  type: 'touchStart' | 'touchMove' | 'touchEnd',
  points: { x: number; y: number }[],
): Promise<void> {
  await cdp.send('Input.dispatchTouchEvent', {
    type,
    touchPoints: points.map((p, id) => ({ x: p.x, y: p.y, id })),
  });
}

test('orbit and zoom by touch, orbit and pan by mouse, and the reset views frame the body again', async ({
  page,
}) => {
  await page.setViewportSize({ width: 900, height: 1100 });
  await open(page, '#pelvis=fixed&preset=seed&steps=1');
  await expect(page.locator('body[data-bones="loaded"]')).toBeAttached();
  await page.getByTestId('reset-view').click();
  await expect(page).toHaveURL(/cam=/);
  const framed = (await cameraInUrl(page))!;
  const box = (await scene(page).boundingBox())!;
  const cx = box.x + box.width / 2;
  const cy = box.y + box.height / 2;

  // One finger orbits.
  const cdp = await page.context().newCDPSession(page);
  await touch(cdp, 'touchStart', [{ x: cx, y: cy }]);
  for (let k = 1; k <= 8; k++) await touch(cdp, 'touchMove', [{ x: cx + 15 * k, y: cy }]);
  await touch(cdp, 'touchEnd', []);
  await expect.poll(async () => (await cameraInUrl(page))![0]).not.toBeCloseTo(framed[0]!, 2);
  const orbited = (await cameraInUrl(page))!;
  const distance = (c: number[]) => Math.hypot(c[0]! - c[3]!, c[1]! - c[4]!, c[2]! - c[5]!);
  // Orbiting keeps the distance to the target (to the link's millimetres).
  expect(Math.abs(distance(orbited) - distance(framed))).toBeLessThan(0.005);

  // Two fingers apart zoom in.
  await touch(cdp, 'touchStart', [
    { x: cx - 20, y: cy },
    { x: cx + 20, y: cy },
  ]);
  for (let k = 1; k <= 8; k++)
    await touch(cdp, 'touchMove', [
      { x: cx - 20 - 15 * k, y: cy },
      { x: cx + 20 + 15 * k, y: cy },
    ]);
  await touch(cdp, 'touchEnd', []);
  await expect.poll(async () => distance((await cameraInUrl(page))!)).toBeLessThan(distance(orbited) - 0.1);

  // A mouse drag orbits too.
  const beforeMouse = (await cameraInUrl(page))!;
  await page.mouse.move(cx, cy);
  await page.mouse.down();
  await page.mouse.move(cx - 120, cy + 40, { steps: 6 });
  await page.mouse.up();
  await expect.poll(async () => (await cameraInUrl(page))!.join()).not.toBe(beforeMouse.join());

  // A right-button drag pans: camera and target move together, the distance kept.
  const beforePan = (await cameraInUrl(page))!;
  await page.mouse.move(cx, cy);
  await page.mouse.down({ button: 'right' });
  await page.mouse.move(cx + 80, cy + 60, { steps: 6 });
  await page.mouse.up({ button: 'right' });
  await expect
    .poll(async () => (await cameraInUrl(page))!.slice(3).join())
    .not.toBe(beforePan.slice(3).join());
  const panned = (await cameraInUrl(page))!;
  expect(Math.abs(distance(panned) - distance(beforePan))).toBeLessThan(0.005);

  // Reset (the panel's button): the framing from the start again, the whole body in view.
  await page.locator('[data-role="reset-view"] button').click();
  await expect.poll(async () => (await cameraInUrl(page))!.join()).toBe(framed.join());
  const rows = await boneRows(page);
  expect((rows.bottom - rows.top) / rows.height).toBeGreaterThan(0.5);
});

test('the camera follows the free pelvis over the ground', async ({ page }) => {
  // Pushed hard forward (60 N s) while standing: the body falls forward, off where it stood.
  const steps = 1000;
  const cam = [2, 1.5, 2, 0.1, 0.6, -0.05];
  await open(
    page,
    `#target=&pelvis=free&preset=seed&steps=${steps}&push=0:pelvis:600:0:0:0.1&cam=${cam.join(',')}`,
  );
  await expect.poll(() => simStep(page), { timeout: 40_000 }).toBe(steps);
  const dt = await physicsStep(page);
  const out = simCli([
    ...['reach', '--target', '{}', '--pelvis', 'free', '--preset', 'seed'],
    ...['--duration', String(steps * dt), '--sample-dt', String(steps * dt)],
    ...['--push', JSON.stringify([{ t: 0, duration: 0.1, body: 'pelvis', force: [600, 0, 0] }])],
  ]);
  const cli = JSON.parse(out) as { columns: string[]; rows: number[][] };
  const at = (row: number, name: string) => cli.rows[row]![cli.columns.indexOf(name)]!;
  const last = cli.rows.length - 1;
  const dx = at(last, 'pelvis_tx') - at(0, 'pelvis_tx');
  const dz = at(last, 'pelvis_tz') - at(0, 'pelvis_tz');
  expect(Math.hypot(dx, dz)).toBeGreaterThan(0.1);
  // The target moved with the pelvis over the ground (to the attribute's millimetres), not up or down.
  const target = (await scene(page).getAttribute('data-camera-target'))!.split(',').map(Number);
  expect(Math.abs(target[0]! - (cam[3]! + dx))).toBeLessThan(0.0011);
  expect(Math.abs(target[1]! - cam[4]!)).toBeLessThan(0.0011);
  expect(Math.abs(target[2]! - (cam[5]! + dz))).toBeLessThan(0.0011);
});

test.describe('on a portrait phone (390 x 844, touch)', () => {
  test.use({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });

  test('the whole body fills at least half the view height', async ({ page }) => {
    await open(page, '#pelvis=fixed&preset=seed&steps=1');
    await expect(page.locator('body[data-bones="loaded"]')).toBeAttached();
    const rows = await boneRows(page);
    expect((rows.bottom - rows.top) / rows.height).toBeGreaterThan(0.5);
    expect(rows.top).toBeGreaterThan(0);
    expect(rows.bottom).toBeLessThan(rows.height - 1);
  });
});

test('in a wide, low window the whole body is framed by its height', async ({ page }) => {
  await page.setViewportSize({ width: 1600, height: 560 });
  await open(page, '#pelvis=free&preset=seed&target=&steps=1');
  await expect(page.locator('body[data-bones="loaded"]')).toBeAttached();
  const rows = await boneRows(page);
  expect((rows.bottom - rows.top) / rows.height).toBeGreaterThan(0.5);
  expect(rows.top).toBeGreaterThan(0);
  expect(rows.bottom).toBeLessThan(rows.height - 1);
});

test("the camera follows a played motion's pelvis over the ground (OpenSim's walk, on the bench)", async ({
  page,
}) => {
  await open(page, '#pelvis=fixed&preset=seed&motion=motion%2Fsubject01_walk1_ik.mot');
  await expect(page.getByTestId('motion-message')).toContainText('subject01_walk1_ik.mot');
  const target = async () => (await scene(page).getAttribute('data-camera-target'))!.split(',').map(Number);
  const motionTime = async () =>
    Number((await page.getByTestId('motion-time').getAttribute('data-value')) ?? Number.NaN);
  const at = async (time: number) => {
    await page.getByTestId('motion-scrub').evaluate((el: HTMLInputElement, t) => {
      el.value = String(t);
      el.dispatchEvent(new Event('input', { bubbles: true }));
    }, time);
    await expect.poll(motionTime).toBe(time);
    await page.waitForTimeout(300);
    return target();
  };
  // Paused, so each scrubbed time stays on screen.
  await expect.poll(motionTime, { timeout: 20_000 }).toBeGreaterThan(0.5);
  await page.getByTestId('motion-play').click();
  await expect(page.getByTestId('motion-play')).toHaveAttribute('data-playing', 'false');
  const a = await at(1);
  const b = await at(3);
  // The trial's pelvis (a treadmill walk): x 0.593 -> 0.580, z 0.0453 -> -0.0131 m from 1 s to 3 s.
  const walk = readFileSync('public/motion/subject01_walk1_ik.mot', 'utf8').split('\n');
  const header = walk.findIndex((l) => l.trim() === 'endheader') + 1;
  const columns = walk[header]!.trim().split(/\s+/);
  const row = (t: number) =>
    walk
      .slice(header + 1)
      .map((l) => l.trim().split(/\s+/).map(Number))
      .find((r) => Math.abs(r[0]! - t) < 1e-9)!;
  const col = (name: string) => columns.indexOf(name);
  const dx = row(3)[col('pelvis_tx')]! - row(1)[col('pelvis_tx')]!;
  const dz = row(3)[col('pelvis_tz')]! - row(1)[col('pelvis_tz')]!;
  expect(Math.abs(dz)).toBeGreaterThan(0.05);
  expect(Math.abs(b[0]! - a[0]! - dx)).toBeLessThan(0.002);
  expect(Math.abs(b[2]! - a[2]! - dz)).toBeLessThan(0.002);
  expect(b[1]).toBe(a[1]);
});
