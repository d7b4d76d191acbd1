// Export: the run so far as OpenSim files and CSV from the worker's recording (each equal, byte for byte, to the
// CLI's file of the same link), a PNG screenshot of the view and a WebM video of it.
import { readFileSync } from 'node:fs';
import { expect, type Page, test } from '@playwright/test';
import { EXCITATION_PATTERNS } from '../src/ui/patterns.ts';
import { DEFAULT_STATE, encodeHash } from '../src/ui/urlState.ts';
import { installPngPixels, MUSCLES, open, physicsStep, simCli, simStep } from './helpers.ts';

const STEPS = 750;
const excitations = EXCITATION_PATTERNS.find((p) => p.id === 'knee-flexion')!.excitations;

/** Clicks an Export button and returns the downloaded file's name and bytes. */
async function download(page: Page, role: string): Promise<{ name: string; bytes: Buffer }> {
  const [file] = await Promise.all([
    page.waitForEvent('download'),
    page.locator(`[data-role="${role}"] button`).click(),
  ]);
  const path = await file.path();
  return { name: file.suggestedFilename(), bytes: readFileSync(path) };
}

function cliFile(format: string, duration: number): string {
  return simCli([
    'run',
    '--activations',
    JSON.stringify(excitations),
    '--duration',
    String(duration),
    '--preset',
    'seed',
    '--pelvis',
    'fixed',
    '--sample-dt',
    '0.01',
    '--format',
    format,
  ]);
}

/** Header lines (up to endheader), the labels and the rows of a tab-separated OpenSim file. */
function table(text: string) {
  const lines = text.split('\n');
  const end = lines.indexOf('endheader');
  return { header: lines.slice(0, end), labels: lines[end + 1]!.split('\t'), rows: lines.slice(end + 2, -1) };
}

test('the .mot, .sto and CSV of the run so far equal the CLI files of the same link', async ({ page }) => {
  // Three CLI runs besides the page's.
  test.setTimeout(180_000);
  await open(page, encodeHash({ ...DEFAULT_STATE, excitations, steps: STEPS }, MUSCLES));
  await expect.poll(() => simStep(page), { timeout: 30_000 }).toBe(STEPS);
  const duration = STEPS * (await physicsStep(page));
  await page.locator('[data-folder="export"] > .lil-title').click();

  const mot = await download(page, 'export-mot');
  expect(mot.name).toBe('musclepose-coordinates.mot');
  const m = table(mot.bytes.toString('utf8'));
  expect(m.header).toContain('inDegrees=yes');
  expect(m.header).toContain(`nRows=${STEPS / 5 + 1}`);
  expect(m.labels.slice(0, 3)).toEqual(['time', 'pelvis_tilt', 'pelvis_list']);
  expect(m.labels).toContain('knee_angle_r');
  const cliMot = cliFile('mot', duration);
  // The last row (t = 1.5 s, the knee flexed tens of degrees), then the whole file, as the CLI writes them.
  const last = m.rows.at(-1)!.split('\t').map(Number);
  expect(last[0]).toBeCloseTo(duration, 12);
  expect(last[m.labels.indexOf('knee_angle_r')]).toBeLessThan(-20);
  expect(m.rows.at(-1)).toBe(table(cliMot).rows.at(-1));
  expect(mot.bytes.toString('utf8')).toBe(cliMot);

  const sto = await download(page, 'export-sto');
  expect(sto.name).toBe('musclepose-states.sto');
  const s = table(sto.bytes.toString('utf8'));
  expect(s.header).toEqual([
    'musclepose states',
    'version=1',
    `nRows=${STEPS / 5 + 1}`,
    'nColumns=231',
    'inDegrees=no',
  ]);
  expect(s.labels).toContain('/jointset/knee_r/knee_angle_r/value');
  expect(s.labels).toContain('/forceset/sar_r/fiber_length');
  expect(sto.bytes.toString('utf8')).toBe(cliFile('sto', duration));

  const csv = await download(page, 'export-csv');
  expect(csv.name).toBe('musclepose-run.csv');
  const header = csv.bytes.toString('utf8').split('\r\n')[0]!.split(',');
  expect(header.slice(0, 2)).toEqual(['time', 'pelvis_tilt']);
  expect(header).toContain('semimem_r.tendon_force');
  expect(csv.bytes.toString('utf8')).toBe(cliFile('csv', duration));
  await expect(page.locator('[data-role="export-note"]')).toHaveText(
    `Exported ${STEPS / 5 + 1} samples, t = 0.00..${duration.toFixed(2)} s.`,
  );
});

test('a PNG screenshot of the view and a WebM video of it', async ({ page }) => {
  await open(page, encodeHash({ ...DEFAULT_STATE, excitations }, MUSCLES));
  await page.locator('[data-folder="export"] > .lil-title').click();

  const png = await download(page, 'export-png');
  expect(png.name).toBe('musclepose-view.png');
  expect([...png.bytes.subarray(0, 8)]).toEqual([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]);
  const size = await page.getByTestId('scene').evaluate((c: HTMLCanvasElement) => [c.width, c.height]);
  // IHDR: width and height, big-endian, at bytes 16..23: the canvas's own pixels.
  expect([png.bytes.readUInt32BE(16), png.bytes.readUInt32BE(20)]).toEqual(size);
  // The body and its muscles are in it, not a blank frame: many colours.
  await installPngPixels(page);
  const colours = await page.evaluate(async (b64) => {
    const c = await window.pngPixels!(b64);
    const d = c.data;
    const seen = new Set<number>();
    for (let i = 0; i < d.length; i += 4) seen.add((d[i]! << 16) | (d[i + 1]! << 8) | d[i + 2]!);
    return seen.size;
  }, png.bytes.toString('base64'));
  expect(colours).toBeGreaterThan(50);

  const button = page.locator('[data-role="export-video"]');
  await button.locator('button').click();
  await expect(button).toHaveAttribute('data-recording', 'true');
  await expect(button).toContainText('Stop video');
  // Record while the body moves (the link runs on), then stop: the file comes.
  await page.waitForTimeout(2000);
  const webm = await download(page, 'export-video');
  await expect(button).toHaveAttribute('data-recording', 'false');
  expect(webm.name).toBe('musclepose-view.webm');
  // An EBML header (WebM's container), and more than a header: frames.
  expect([...webm.bytes.subarray(0, 4)]).toEqual([0x1a, 0x45, 0xdf, 0xa3]);
  expect(webm.bytes.length).toBeGreaterThan(5000);
});
