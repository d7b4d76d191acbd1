// Motion playback in the browser: OpenSim's walking trial opened by the file button plays on the body; paused,
// the readouts show the file's coordinates at the shown motion time; a scrub, a drop, a link's motion=, and
// bad files or URLs (a message, the simulation runs on), and our own exported .mot and .sto played back.

import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { expect, type Page, test } from '@playwright/test';
import { EXCITATION_PATTERNS } from '../src/ui/patterns.ts';
import { READOUT_ROWS } from '../src/ui/readouts.ts';
import { DEFAULT_STATE, encodeHash } from '../src/ui/urlState.ts';
import { coordinate, MUSCLES, open, simStep, simTime, value } from './helpers.ts';

const WALK = fileURLToPath(new URL('../public/motion/subject01_walk1_ik.mot', import.meta.url));

/** The walk file as the test reads it, on its own: labels and rows of numbers after `endheader`. */
function readWalk(): { labels: string[]; rows: number[][] } {
  const lines = readFileSync(WALK, 'utf8').split(/\r?\n/);
  const end = lines.findIndex((l) => l.trim() === 'endheader');
  const labels = lines[end + 1]!.trim().split(/\t/);
  const rows = lines
    .slice(end + 2)
    .filter((l) => l.trim() !== '')
    .map((l) => l.trim().split(/\s+/).map(Number));
  return { labels, rows };
}
const walk = readWalk();

/** Column `name` (degrees, as the file holds it) linearly interpolated at time t. */
function fileAt(name: string, t: number): number {
  const k = walk.labels.indexOf(name);
  if (k < 0) throw new Error(`the walk has no ${name}`);
  const r = walk.rows;
  if (t <= r[0]![0]!) return r[0]![k]!;
  for (let i = 1; i < r.length; i++) {
    if (t <= r[i]![0]!) {
      const w = (t - r[i - 1]![0]!) / (r[i]![0]! - r[i - 1]![0]!);
      return r[i - 1]![k]! + w * (r[i]![k]! - r[i - 1]![k]!);
    }
  }
  return r[r.length - 1]![k]!;
}

/** Clicks an Export button and returns the downloaded file's name and bytes. */
async function download(page: Page, role: string): Promise<{ name: string; bytes: Buffer }> {
  const [file] = await Promise.all([
    page.waitForEvent('download'),
    page.locator(`[data-role="${role}"] button`).click(),
  ]);
  return { name: file.suggestedFilename(), bytes: readFileSync(await file.path()) };
}

/** Moves the motion bar's scrub to time t, as a drag there would. */
async function seek(page: Page, t: number): Promise<void> {
  await page.getByTestId('motion-scrub').evaluate((el: HTMLInputElement, time) => {
    el.value = String(time);
    el.dispatchEvent(new Event('input', { bubbles: true }));
  }, t);
}

const LEG = READOUT_ROWS.flatMap(([, right, left]) => [right, left]);
const motionTime = (page: Page) => value(page, '[data-testid="motion-time"]');

/** Every leg readout (deg) against the file at the shown motion time; returns the worst difference. */
async function worstAgainstFile(page: Page): Promise<{ time: number; worst: number }> {
  const time = await motionTime(page);
  let worst = 0;
  for (const c of LEG) worst = Math.max(worst, Math.abs((await coordinate(page, c)) - fileAt(c, time)));
  return { time, worst };
}

test('the walking trial opened by the file button plays; paused, the readouts are the file at the motion time', async ({
  page,
}) => {
  await open(page, '');
  await page.getByTestId('motion-file').setInputFiles(WALK);
  const message = page.getByTestId('motion-message');
  await expect(message).toContainText(
    'subject01_walk1_ik.mot: 0.500–4.000 s, 211 rows, 19 coordinates played',
  );
  await expect(message).toContainText('rotations in degrees');
  await expect(message).toContainText(
    'Muscles: the current excitations, fibers at equilibrium at each pose.',
  );
  await expect(message).toContainText(
    'The body has no subtalar_angle_r, mtp_angle_r, subtalar_angle_l, mtp_angle_l',
  );
  await expect(message).not.toHaveClass(/error/);
  // It plays: the motion time moves on from the file's start, the simulation is held.
  const held = await simTime(page);
  await expect.poll(() => motionTime(page), { timeout: 20_000 }).toBeGreaterThan(1.2);
  await page.getByTestId('motion-play').click();
  await expect(page.getByTestId('motion-play')).toHaveAttribute('data-playing', 'false');
  const paused = await worstAgainstFile(page);
  // Wherever it paused (on a loaded machine the click can land after a loop round): inside the file.
  expect(paused.time).toBeGreaterThan(0.5);
  expect(paused.time).toBeLessThanOrEqual(4);
  // The target is 1 deg; the body's pose reads back as the file to rounding.
  expect(paused.worst).toBeLessThan(1e-9);
  expect(await simTime(page)).toBe(held);
  // Still paused a moment later: the same time, the same readouts.
  await page.waitForTimeout(300);
  expect(await motionTime(page)).toBe(paused.time);

  // Scrubbing to 2.5 s shows the file there.
  await page.getByTestId('motion-scrub').evaluate((el: HTMLInputElement) => {
    el.value = '2.5';
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await expect.poll(() => motionTime(page)).toBe(2.5);
  const scrubbed = await worstAgainstFile(page);
  expect(scrubbed.worst).toBeLessThan(1e-9);
  expect(Math.abs((await coordinate(page, 'knee_angle_r')) - fileAt('knee_angle_r', 2.5))).toBeLessThan(1e-9);

  // Not looping, from 3.9 s at 2x: it stops on the last row.
  await page.getByTestId('motion-loop').uncheck();
  await page.getByTestId('motion-speed').selectOption('2');
  await page.getByTestId('motion-scrub').evaluate((el: HTMLInputElement) => {
    el.value = '3.9';
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await expect.poll(() => motionTime(page)).toBe(3.9);
  await page.getByTestId('motion-play').click();
  // Only playing takes it from 3.9 s to the end; there it has stopped.
  await expect.poll(() => motionTime(page), { timeout: 10_000 }).toBe(4);
  await expect(page.getByTestId('motion-play')).toHaveAttribute('data-playing', 'false');
  expect((await worstAgainstFile(page)).worst).toBeLessThan(1e-9);

  // Closed, the simulation runs on from where it was held.
  await page.getByTestId('motion-close').click();
  await expect(message).toContainText('Motion closed');
  await expect.poll(() => simTime(page), { timeout: 20_000 }).toBeGreaterThan(held + 0.2);
});

test('a bad file and a bad motion URL get a message; the simulation runs on', async ({ page }) => {
  await open(page, '');
  const message = page.getByTestId('motion-message');
  await page.getByTestId('motion-file').setInputFiles({
    name: 'notes.mot',
    mimeType: 'text/plain',
    buffer: Buffer.from('these are not coordinates\n'),
  });
  await expect(message).toHaveText(
    'The motion was not opened (the simulation runs on): motion.text: notes.mot: no "endheader" line: not an OpenSim motion or storage file (.mot, .sto)',
  );
  await expect(message).toHaveClass(/error/);
  // A broken row names its line and column.
  const broken = readFileSync(WALK, 'utf8').replace('19.25296658866297500000', '19.2x');
  await page.getByTestId('motion-file').setInputFiles({
    name: 'walk.mot',
    mimeType: 'text/plain',
    buffer: Buffer.from(broken),
  });
  await expect(message).toContainText('walk.mot: line 13, column 8: "19.2x" is not a number (hip_flexion_r)');
  const t = await simTime(page);
  await expect.poll(() => simTime(page), { timeout: 20_000 }).toBeGreaterThan(t + 0.2);
  await expect(page.getByTestId('failure')).toBeHidden();

  // The preview server answers a missing file with the app's page; a server nobody runs does not answer.
  await open(page, '#motion=motion/missing.mot');
  await expect(page.getByTestId('motion-message')).toContainText(
    'The motion motion/missing.mot was not opened (the simulation runs on): the server sent a web page (text/html',
  );
  const u = await simTime(page);
  await expect.poll(() => simTime(page), { timeout: 20_000 }).toBeGreaterThan(u + 0.2);
  await open(page, '#motion=http%3A%2F%2F127.0.0.1%3A9%2Fwalk.mot');
  await expect(page.getByTestId('motion-message')).toContainText(
    'The motion http://127.0.0.1:9/walk.mot was not opened (the simulation runs on): it could not be fetched',
  );
  const v = await simTime(page);
  await expect.poll(() => simTime(page), { timeout: 20_000 }).toBeGreaterThan(v + 0.2);
  await expect(page.getByTestId('failure')).toBeHidden();
});

test("a link's motion= opens the walk, and a file dropped on the page opens too", async ({ page }) => {
  await open(page, '#motion=motion%2Fsubject01_walk1_ik.mot');
  await expect(page.getByTestId('motion-message')).toContainText('subject01_walk1_ik.mot: 0.500–4.000 s');
  await expect.poll(() => motionTime(page), { timeout: 20_000 }).toBeGreaterThan(0.6);
  // A dropped states file (OpenSim 4 names, radians) replaces it; the link no longer names a motion.
  const sto = [
    'states',
    'version=1',
    'inDegrees=no',
    'endheader',
    'time\t/jointset/knee_r/knee_angle_r/value\t/forceset/sar_r/activation',
    '0\t-0.5\t0.2',
    '1\t-1.0\t0.8',
  ].join('\n');
  await page.evaluate((text) => {
    const data = new DataTransfer();
    data.items.add(new File([text], 'knee.sto', { type: 'text/plain' }));
    document.body.dispatchEvent(
      new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }),
    );
  }, sto);
  const message = page.getByTestId('motion-message');
  await expect(message).toContainText(
    'knee.sto: 0.000–1.000 s, 2 rows, 1 coordinates played (rotations in radians)',
  );
  await expect(message).toContainText("Muscles: the file's activations");
  await expect(page).not.toHaveURL(/motion=/);
  await page.getByTestId('motion-play').click();
  await page.getByTestId('motion-scrub').evaluate((el: HTMLInputElement) => {
    el.value = '0.5';
    el.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await expect.poll(() => motionTime(page)).toBe(0.5);
  expect(await coordinate(page, 'knee_angle_r')).toBeCloseTo((-0.75 * 180) / Math.PI, 9);
  // A new link without a motion gives the body back to the simulation.
  await page.evaluate(() => {
    window.location.hash = '#a=sar_r:0.5&pelvis=fixed&preset=seed';
  });
  await expect(message).toContainText('Motion closed');
  await expect(page.getByTestId('motion-scrub')).toBeHidden();
  await expect.poll(() => simTime(page), { timeout: 20_000 }).toBeGreaterThan(0.2);
});

test('our own exported .mot and .sto open by the file button and play the run back: the readouts are the run', async ({
  page,
}) => {
  test.setTimeout(120_000);
  const excitations = EXCITATION_PATTERNS.find((p) => p.id === 'knee-flexion')!.excitations;
  await open(page, encodeHash({ ...DEFAULT_STATE, excitations, steps: 750 }, MUSCLES));
  await expect.poll(() => simStep(page), { timeout: 30_000 }).toBe(750);
  const end = await simTime(page);
  const atEnd = Object.fromEntries(
    await Promise.all(LEG.map(async (c) => [c, await coordinate(page, c)] as const)),
  );
  expect(atEnd.knee_angle_r).toBeLessThan(-20);
  await page.locator('[data-folder="export"] > .lil-title').click();
  const mot = await download(page, 'export-mot');
  const sto = await download(page, 'export-sto');

  // The .mot: every ragdoll coordinate (30: the neck's and arms' too), in degrees; at the run's end the readouts
  // are the run's.
  await page
    .getByTestId('motion-file')
    .setInputFiles({ name: mot.name, mimeType: 'text/plain', buffer: mot.bytes });
  const message = page.getByTestId('motion-message');
  await expect(message).toContainText(
    `${mot.name}: 0.000–${end.toFixed(3)} s, 151 rows, 30 coordinates played`,
  );
  await expect(message).not.toContainText('not used');
  await expect(message).not.toContainText('has no');
  await page.getByTestId('motion-play').click();
  await seek(page, end);
  await expect.poll(() => motionTime(page)).toBe(end);
  for (const c of LEG) expect(Math.abs((await coordinate(page, c)) - atEnd[c]!)).toBeLessThan(1e-9);
  // Mid-run, on a row of the file: the file's value.
  const rows = mot.bytes.toString('utf8').split('\n');
  const labels = rows[rows.indexOf('endheader') + 1]!.split('\t');
  const row = rows
    .find((r) => r.startsWith('0.75\t'))!
    .split('\t')
    .map(Number);
  await seek(page, 0.75);
  await expect.poll(() => motionTime(page)).toBe(0.75);
  for (const c of LEG)
    expect(Math.abs((await coordinate(page, c)) - row[labels.indexOf(c)]!)).toBeLessThan(1e-9);

  // The .sto: OpenSim 4 state names in radians, with the muscles' activations.
  await page
    .getByTestId('motion-file')
    .setInputFiles({ name: sto.name, mimeType: 'text/plain', buffer: sto.bytes });
  await expect(message).toContainText(`${sto.name}: 0.000–${end.toFixed(3)} s, 151 rows`);
  await expect(message).toContainText('(rotations in radians)');
  await expect(message).toContainText("Muscles: the file's activations");
  await page.getByTestId('motion-play').click();
  await seek(page, end);
  await expect.poll(() => motionTime(page)).toBe(end);
  for (const c of LEG) expect(Math.abs((await coordinate(page, c)) - atEnd[c]!)).toBeLessThan(1e-9);
});
