import { expect, test } from '@playwright/test';
import { EXCITATION_PATTERNS } from '../src/ui/patterns.ts';
import { DEFAULT_STATE, encodeHash } from '../src/ui/urlState.ts';
import {
  canvasPixels,
  coordinate,
  dragSliderToFull,
  expectReadoutsEqual,
  MUSCLES,
  open,
  physicsStep,
  presetHash,
  simCli,
  simStep,
  simTime,
  track,
} from './helpers.ts';

const KNEES = ['knee_angle_r', 'knee_angle_l'];

test('the knee-flexion link flexes the right knee past 30 deg within 2 s, the left stays within 5 deg', async ({
  page,
}) => {
  await open(page, presetHash('knee-flexion'));
  const k = await track(page, KNEES, 2);
  // OpenSim's sign: flexion is negative.
  expect(k.knee_angle_r!.min).toBeLessThan(-30);
  expect(Math.max(Math.abs(k.knee_angle_l!.min), Math.abs(k.knee_angle_l!.max))).toBeLessThan(5);
});

test('with no activation both knees stay within 5 deg', async ({ page }) => {
  await open(page, encodeHash(DEFAULT_STATE, MUSCLES));
  const k = await track(page, KNEES, 2);
  for (const name of KNEES) {
    expect(Math.abs(k[name]!.min)).toBeLessThan(5);
    expect(Math.abs(k[name]!.max)).toBeLessThan(5);
  }
});

test('the seed-experiment link does what OpenSim shows: the knee does not flex', async ({ page }) => {
  await open(page, presetHash('seed-experiment'));
  const k = await track(page, KNEES, 2);
  // OpenSim 4.6 (tests/fixtures/opensim/forward.json, seed_experiment): knee_angle_r never below 0, +21 deg at 2 s.
  expect(k.knee_angle_r!.min).toBeGreaterThan(-5);
  expect(k.knee_angle_r!.last).toBeGreaterThanOrEqual(0);
});

test('dragging a slider updates the URL and turns that muscle from red to green', async ({ page }) => {
  await open(page, encodeHash(DEFAULT_STATE, MUSCLES));
  const before = await canvasPixels(page);
  expect(before.red).toBeGreaterThan(500);
  expect(before.green).toBe(0);

  // Rectus femoris runs down the front of the thigh, in view of the default camera.
  const row = await dragSliderToFull(page, 'rect_fem_r');
  await expect(page).toHaveURL(/#a=rect_fem_r:1&/);

  // Activation rises within a few tenths of a second (Thelen's time constants); the line turns green.
  await expect.poll(async () => (await canvasPixels(page)).green, { timeout: 10_000 }).toBeGreaterThan(30);
  // The thigh swings as the muscle pulls: pause so the pixels found are where the line still is when pointed at.
  await page.getByText('Pause', { exact: true }).click();
  await expect(page.getByText('Play', { exact: true })).toBeVisible();
  const held = await simStep(page);
  await page.waitForTimeout(200);
  expect(await simStep(page)).toBe(held);
  const after = await canvasPixels(page);
  expect(after.green).toBeGreaterThan(30);
  // Pointing at the green pixels names the muscle that was dragged.
  const canvas = (await page.getByTestId('scene').boundingBox())!;
  await page.mouse.move(canvas.x + after.greenAt!.x, canvas.y + after.greenAt!.y);
  await expect(page.locator('#tooltip')).toBeVisible();
  await expect(page.locator('#tooltip')).toContainText('rect_fem_r');
  await expect(page.locator('#tooltip')).toContainText(/\d+ N/);

  // Clicking empty space clears the selection; clicking the line selects the muscle in the panel and plots.
  // (The bottom left corner: the motion bar's buttons sit in the top left one, the reset-view button top right.)
  await page.mouse.click(canvas.x + 20, canvas.y + canvas.height - 20);
  await expect(row).not.toHaveClass(/selected/);
  await page.mouse.click(canvas.x + after.greenAt!.x, canvas.y + after.greenAt!.y);
  await expect(row).toHaveClass(/selected/);
  await expect(page.locator('.plots')).toContainText('Rectus femoris (R)');
});

test('reset all sets every muscle back to 0 and the link to no activation', async ({ page }) => {
  await open(page, encodeHash({ ...DEFAULT_STATE, excitations: { rect_fem_r: 1, tib_ant_r: 1 } }, MUSCLES));
  await expect.poll(async () => (await canvasPixels(page)).green, { timeout: 10_000 }).toBeGreaterThan(30);
  await page.getByText('Reset all').click();
  await expect(page).toHaveURL(/#pelvis=fixed&preset=seed$/);
  await page.locator('.lil-controller.lil-string input').fill('_r');
  for (const name of ['rect_fem_r', 'tib_ant_r']) {
    await expect(page.locator(`[data-muscle="${name}"]`)).toBeVisible();
    await expect(page.locator(`[data-muscle="${name}"] input`)).toHaveValue('0');
  }
  await expect.poll(async () => (await canvasPixels(page)).green, { timeout: 10_000 }).toBe(0);
});

test('a bad link warns, lists what it ignored, shows no markup, and runs', async ({ page }) => {
  let dialogs = 0;
  page.on('dialog', (d) => {
    dialogs++;
    void d.dismiss();
  });
  await open(
    page,
    '#a=sar_r:2,nope_r:0.5,grac_r:abc,%3Cimg%20src%3Dx%20onerror%3Dalert(1)%3E:1&pelvis=%3Cb%3Ebold%3C%2Fb%3E&zoom=9',
  );
  const warnings = page.getByTestId('url-warnings');
  await expect(warnings).toBeVisible();
  for (const text of ['sar_r', 'nope_r', 'grac_r', '<img src=x onerror=alert(1)>', '<b>bold</b>', 'zoom']) {
    await expect(warnings).toContainText(text);
  }
  expect(await page.locator('img, b').count()).toBe(0);
  // What was kept: sar_r clamped to 1, the default pelvis; the link is rewritten to that.
  await expect(page).toHaveURL(/#a=sar_r:1&pelvis=fixed&preset=seed$/);
  const t0 = await simTime(page);
  await expect.poll(() => simTime(page)).toBeGreaterThan(t0 + 0.2);
  expect(dialogs).toBe(0);
});

test('the canvas is not blank: body, grid and red muscle lines are drawn', async ({ page }) => {
  await open(page, encodeHash({ ...DEFAULT_STATE, steps: 0 }, MUSCLES));
  const px = await canvasPixels(page);
  expect(px.drawn / (px.width * px.height)).toBeGreaterThan(0.05);
  expect(px.colours).toBeGreaterThan(20);
  expect(px.red).toBeGreaterThan(500);
});

// Every physics function is IEEE-exact arithmetic or src/model/math/libm.ts (fdlibm ports), so Chromium's worker
// and Node's CLI compute the same doubles: every readout equals the CLI's value exactly, however long the run.
const DETERMINISM_RUNS = [
  {
    name: 'knee flexion, seed preset, pelvis fixed, 1500 steps',
    excitations: EXCITATION_PATTERNS.find((p) => p.id === 'knee-flexion')!.excitations,
    pelvis: 'fixed',
    preset: 'seed',
    steps: 1500,
  },
  {
    name: 'hips, knees and ankles at work, opensim preset, pelvis free (a fall), 1000 steps',
    excitations: {
      psoas_r: 0.9,
      iliacus_r: 0.7,
      semimem_r: 0.6,
      soleus_l: 1,
      tib_ant_r: 0.4,
      glut_med1_l: 0.8,
    },
    pelvis: 'free',
    preset: 'opensim',
    steps: 1000,
  },
  {
    name: 'knee flexion, Millard muscles, seed preset, pelvis fixed, 750 steps',
    excitations: EXCITATION_PATTERNS.find((p) => p.id === 'knee-flexion')!.excitations,
    pelvis: 'fixed',
    preset: 'seed',
    steps: 750,
    muscleModel: 'millard',
  },
  {
    name: 'knee flexion, De Groote muscles, opensim preset, pelvis fixed, 750 steps',
    excitations: EXCITATION_PATTERNS.find((p) => p.id === 'knee-flexion')!.excitations,
    pelvis: 'fixed',
    preset: 'opensim',
    steps: 750,
    muscleModel: 'degroote',
  },
] as const;

for (const run of DETERMINISM_RUNS) {
  test(`determinism: every readout after N steps in the browser equals the Node CLI exactly (${run.name})`, async ({
    page,
  }) => {
    const { excitations, pelvis, preset, steps } = run;
    const muscleModel = 'muscleModel' in run ? run.muscleModel : 'thelen';
    await open(
      page,
      encodeHash({ ...DEFAULT_STATE, excitations, pelvis, preset, steps, muscleModel }, MUSCLES),
    );
    await expect.poll(() => simStep(page), { timeout: 30_000 }).toBe(steps);
    // The CLI runs the same number of steps of the same physics step.
    const duration = steps * (await physicsStep(page));
    const out = simCli([
      'run',
      '--activations',
      JSON.stringify(excitations),
      '--duration',
      String(duration),
      '--preset',
      preset,
      '--pelvis',
      pelvis,
      '--muscle-model',
      muscleModel,
      '--sample-dt',
      String(duration),
    ]);
    const cli = JSON.parse(out) as { columns: string[]; rows: number[][] };
    const last = cli.rows[cli.rows.length - 1]!;
    expect(last[0]).toBeCloseTo(duration, 12);
    await expectReadoutsEqual(page, cli);
  });
}

test("switching the muscle model changes the selected muscle's force and keeps the link", async ({
  page,
}) => {
  const hash = encodeHash({ ...DEFAULT_STATE, excitations: { vas_int_r: 0.5 }, steps: 250 }, MUSCLES);
  await open(page, hash);
  // Select the muscle from its panel row: its plots follow it.
  await page.locator('.lil-controller.lil-string input').fill('vas_int_r');
  await page.locator('[data-muscle="vas_int_r"] .lil-name').click();
  const chart = page.locator('.plots [data-muscle-model]');
  await expect(page.locator('.plots')).toContainText('Vastus intermedius (R)');
  const note = page.locator('[data-role="preset-note"]');
  await expect(note).toContainText('apply to Thelen only');
  /** The selected muscle's force once the run has paused at its 250th step, under `model`. */
  const forceAt250 = async (model: string) => {
    await expect(chart).toHaveAttribute('data-muscle-model', model);
    // Step and force read together, from the same drawn frame: the force attribute is gone until the new run's
    // first frame, so an old run's step 250 never pairs with a force.
    const read = () =>
      chart.evaluate((el) => {
        const step = document.querySelector('[data-testid="sim-step"]')?.getAttribute('data-value');
        return { step: Number(step), force: (el as HTMLElement).dataset.force ?? null };
      });
    await expect
      .poll(async () => (await read()).step === 250 && (await read()).force !== null, {
        timeout: 30_000,
      })
      .toBe(true);
    const { step, force } = await read();
    expect(step).toBe(250);
    return Number(force);
  };
  /**
   * Restarts the link's run once it has paused at 250 and waits for the new run's first steps: a restart clicked
   * while the old run still went on could land after its step 250 had been read.
   */
  const restart = async () => {
    const step = async () => Number(await page.getByTestId('sim-step').getAttribute('data-value'));
    await expect.poll(step, { timeout: 30_000 }).toBe(250);
    await page.getByText('Restart (t = 0)', { exact: true }).click();
    await expect.poll(step, { timeout: 30_000 }).toBeLessThan(250);
  };
  // The plots take the muscle's values from the frames that follow: replay the link's 250 steps.
  await restart();
  const thelen = await forceAt250('thelen');
  expect(thelen).toBeGreaterThan(10);
  const forces: Record<string, number> = { thelen };
  for (const model of ['millard', 'degroote'] as const) {
    await page.locator('[data-role="muscle-model"] select').selectOption(model);
    // The link keeps everything and holds the muscle model; the run restarts from t = 0 to the same stop step.
    await expect(page).toHaveURL(
      new RegExp(`#a=vas_int_r:0\\.5&pelvis=fixed&preset=seed&muscle=${model}&steps=250$`),
    );
    forces[model] = await forceAt250(model);
    await expect(note).toContainText('apply to Thelen only');
  }
  expect(new Set(Object.values(forces)).size).toBe(3);
  // The link replays: opened afresh, it runs the De Groote muscles to the same force.
  await page.reload();
  await expect(page.locator('body[data-first-frame="true"]')).toBeAttached();
  await expect(page.locator('[data-role="muscle-model"] select')).toHaveValue('degroote');
  await page.locator('.lil-controller.lil-string input').fill('vas_int_r');
  await page.locator('[data-muscle="vas_int_r"] .lil-name').click();
  await restart();
  expect(await forceAt250('degroote')).toBe(forces.degroote);
  // A bad value is dropped with a visible warning, Thelen runs.
  await open(page, `${hash}&muscle=hill`);
  await expect(page.getByTestId('url-warnings')).toContainText(
    'muscle: "hill" is not thelen or millard or degroote',
  );
});

test('a worker that fails shows what happened and a restart button that brings it back', async ({ page }) => {
  // The worker script fails to load once; the restart loads it again.
  let failed = false;
  await page.route(/\/assets\/worker-[^/]*\.js$/, async (route) => {
    if (failed) return route.continue();
    failed = true;
    return route.fulfill({ status: 500, body: 'broken' });
  });
  await page.goto(`/${encodeHash(DEFAULT_STATE, MUSCLES)}`);
  const failure = page.getByTestId('failure');
  await expect(failure).toBeVisible();
  await expect(failure.locator('[data-role="message"]')).not.toBeEmpty();
  await failure.getByRole('button', { name: /restart/i }).click();
  await expect(failure).toBeHidden();
  await expect(page.locator('body[data-first-frame="true"]')).toBeAttached();
  const t0 = await simTime(page);
  await expect.poll(() => simTime(page)).toBeGreaterThan(t0 + 0.1);
});

test('a new hash typed into the address bar restarts from t = 0 with its excitations', async ({ page }) => {
  await open(page, encodeHash(DEFAULT_STATE, MUSCLES));
  await expect.poll(() => simTime(page)).toBeGreaterThan(0.5);
  await page.evaluate(() => {
    window.location.hash = '#a=tib_ant_r:1&pelvis=fixed&preset=seed';
  });
  await expect.poll(() => simTime(page)).toBeLessThan(0.5);
  await page.locator('.lil-controller.lil-string input').fill('tib_ant');
  await expect(page.locator('[data-muscle="tib_ant_r"] input')).toHaveValue('1');
  // Tibialis anterior dorsiflexes the ankle (positive in OpenSim).
  await expect.poll(() => coordinate(page, 'ankle_angle_r')).toBeGreaterThan(10);
});

test('pause holds the simulation, single step advances it by exactly one step, play runs on', async ({
  page,
}) => {
  await open(page, encodeHash(DEFAULT_STATE, MUSCLES));
  await expect.poll(() => simStep(page)).toBeGreaterThan(10);
  await page.getByText('Pause', { exact: true }).click();
  await expect(page.getByText('Play', { exact: true })).toBeVisible();
  const held = await simStep(page);
  await page.waitForTimeout(300);
  expect(await simStep(page)).toBe(held);
  await page.getByText('Single step').click();
  await expect.poll(() => simStep(page)).toBe(held + 1);
  await page.getByText('Play', { exact: true }).click();
  await expect.poll(() => simStep(page)).toBeGreaterThan(held + 20);
});
