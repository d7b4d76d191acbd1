// Standing with the pelvis free in the browser: the muscles alone hold the body up, a push from the panel is
// survived, a named pose is taken standing, and the link holds the push.

import { expect, type Page, test } from '@playwright/test';
import { NAMED_POSES } from '../src/ui/poses.ts';
import {
  expectReadoutsEqual,
  open,
  physicsStep,
  simCli,
  simStep,
  simTime,
  standingReach,
  targetLink,
  track,
  value,
} from './helpers.ts';

const comHeight = (page: Page) => value(page, '[data-testid="com-height"]');

test('a standing link stays up; a 15 N s push forward from the panel is survived, still standing 3 s later; the link holds the push', async ({
  page,
}) => {
  await open(page, '#target=&pelvis=free&preset=seed');
  await expect(page.locator('[data-role="pose-control"] input')).toBeChecked();
  await expect.poll(() => simTime(page), { timeout: 30_000 }).toBeGreaterThan(1);
  const standing = await comHeight(page);
  expect(standing).toBeGreaterThan(0.8);
  await page.locator('[data-folder="push"] > .lil-title').click();
  await page.locator('[data-push="forward"] button').click();
  await expect(page).toHaveURL(/push=\d+:pelvis:150:0:0:0\.1/);
  const pushedAt = await simTime(page);
  // Three simulated seconds later (the push lasts 0.1 s) the COM has never dropped below 0.8 of its height.
  let lowest = Number.POSITIVE_INFINITY;
  await expect
    .poll(
      async () => {
        lowest = Math.min(lowest, await comHeight(page));
        return simTime(page);
      },
      { timeout: 60_000, intervals: [50] },
    )
    .toBeGreaterThan(pushedAt + 3);
  expect(lowest).toBeGreaterThan(0.8 * standing);
  expect(await comHeight(page)).toBeGreaterThan(0.97 * standing);
});

test('shift-dragging a body pushes it (the link holds the push); the body stands 3 s later', async ({
  page,
}) => {
  await open(page, '#target=&pelvis=free&preset=seed');
  await expect.poll(() => simTime(page), { timeout: 30_000 }).toBeGreaterThan(1);
  const standing = await comHeight(page);
  const canvas = (await page.getByTestId('scene').boundingBox())!;
  // The camera frames the body: its middle is near the canvas's centre, 150 px of drag are 15 N s.
  const x = canvas.x + canvas.width / 2;
  const y = canvas.y + canvas.height / 2;
  await page.keyboard.down('Shift');
  await page.mouse.move(x, y);
  await page.mouse.down();
  await page.mouse.move(x + 150, y, { steps: 5 });
  await page.mouse.up();
  await page.keyboard.up('Shift');
  await expect(page).toHaveURL(/push=\d+:[a-z_]+:[-\d.e]+:0:[-\d.e]+:0\.1/);
  const pushedAt = await simTime(page);
  await expect.poll(() => simTime(page), { timeout: 60_000 }).toBeGreaterThan(pushedAt + 3);
  expect(await comHeight(page)).toBeGreaterThan(0.95 * standing);
});

test('choosing "Squat" standing settles both knees within 5 deg of -60 (t = 5-6 s), the body on its feet', async ({
  page,
}) => {
  const squat = NAMED_POSES.find((p) => p.id === 'squat')!;
  await open(page, '#pelvis=free&preset=seed');
  await page.locator('[data-folder="pose"] > .lil-title').click();
  await page.locator(`[data-pose="${squat.id}"] button`).click();
  await expect(page).toHaveURL(/target=.*knee_angle_r:-1\.0472.*&pelvis=free/);
  // The whole-body QP takes the squat within 5 deg from about 4 s (measured: worst 3.3 / 2.2 deg over 5-6 s, seed /
  // opensim; the stance by 2 s).
  await track(page, ['knee_angle_r'], 5, 80_000);
  const k = await track(page, ['knee_angle_r', 'knee_angle_l'], 6, 80_000);
  for (const name of ['knee_angle_r', 'knee_angle_l']) {
    expect(k[name]!.min).toBeGreaterThan(-65);
    expect(k[name]!.max).toBeLessThan(-55);
  }
  expect(await comHeight(page)).toBeGreaterThan(0.6);
});

test('determinism: a standing run with a push, in the browser and in the Node CLI, gives the same doubles', async ({
  page,
}) => {
  const steps = 1000;
  await open(page, `#target=&pelvis=free&preset=opensim&steps=${steps}&push=250:pelvis:150:0:0:0.1`);
  await expect.poll(() => simStep(page), { timeout: 40_000 }).toBe(steps);
  const duration = steps * (await physicsStep(page));
  const out = simCli([
    'reach',
    '--target',
    '{}',
    '--pelvis',
    'free',
    '--preset',
    'opensim',
    '--duration',
    String(duration),
    '--sample-dt',
    String(duration),
    '--push',
    JSON.stringify([
      { t: 250 * (await physicsStep(page)), duration: 0.1, body: 'pelvis', force: [150, 0, 0] },
    ]),
  ]);
  const cli = JSON.parse(out) as { columns: string[]; rows: number[][] };
  const last = cli.rows[cli.rows.length - 1]!;
  await expectReadoutsEqual(page, cli);
  // Standing all along: the CLI's COM height at the end.
  expect(last[cli.columns.indexOf('com_y')]!).toBeGreaterThan(0.8);
});

test('the Balance control: the whole-body QP by default, the quasi-static stance chosen goes into the link; a stance link with a push pauses at its step with every readout the same double as `reach --balance stance --push`', async ({
  page,
}) => {
  await open(page, '#target=&pelvis=free&preset=seed');
  const balance = page.locator('[data-role="balance"] select');
  await expect(balance).toHaveValue('whole-body QP');
  const note = page.locator('[data-role="balance-note"]');
  await expect(note).toContainText('Whole-body QP');
  await expect(note).toContainText('a lifted leg waits');
  await balance.selectOption('quasi-static stance');
  await expect(page).toHaveURL(/#target=&pelvis=free&preset=seed&balance=stance$/);
  await expect(note).toContainText('Quasi-static stance');
  // On the fixed pelvis there is no balance to choose.
  await page.locator('[data-role="pelvis"] select').selectOption('fixed');
  await expect(balance).toBeDisabled();
  await expect(page).not.toHaveURL(/balance=/);
  await expect(note).toHaveText('');
  const steps = 1000;
  await open(
    page,
    `#target=&pelvis=free&preset=seed&balance=stance&steps=${steps}&push=250:pelvis:0:0:150:0.1`,
  );
  await expect(balance).toHaveValue('quasi-static stance');
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  const push = { t: 250 * (await physicsStep(page)), duration: 0.1, body: 'pelvis', force: [0, 0, 150] };
  const cli = await standingReach(page, {}, steps, ['--balance', 'stance', '--push', JSON.stringify([push])]);
  await expectReadoutsEqual(page, cli);
  expect(cli.rows.at(-1)![cli.columns.indexOf('com_y')]!).toBeGreaterThan(0.8);
});

test('subtalar feet: a one-leg link pauses at its step with every readout the same double as `reach --feet subtalar`; the Feet control switches and goes into the link, and "One leg" stands the body on subtalar feet and says how the foot lifts', async ({
  page,
}) => {
  const oneLeg = NAMED_POSES.find((p) => p.id === 'one-leg')!;
  const steps = 500;
  await open(
    page,
    `#target=${targetLink(oneLeg.targets)}&pelvis=free&preset=seed&feet=subtalar&steps=${steps}`,
  );
  const feet = page.locator('[data-role="feet"] select');
  await expect(feet).toHaveValue('ankle + subtalar');
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  const cli = await standingReach(page, oneLeg.targets, steps, ['--feet', 'subtalar']);
  expect(cli.columns).toContain('subtalar_angle_l');
  // The readouts have a Subtalar row on these feet (its cells compared with the CLI's too).
  await expect(page.locator('[data-coordinate="subtalar_angle_l"]')).toHaveCount(1);
  await expectReadoutsEqual(page, cli);
  // The control: hinge feet leave the link (One leg's note then says what it needs), subtalar feet come back.
  const note = page.locator('[data-role="note"]');
  await feet.selectOption('one-axis ankle');
  await expect(page).not.toHaveURL(/feet=/);
  await expect(page.locator('[data-coordinate="subtalar_angle_l"]')).toHaveCount(0);
  await expect(note).toContainText('Single-leg stance needs Simulation > Feet "ankle + subtalar"');
  await feet.selectOption('ankle + subtalar');
  await expect(page).toHaveURL(/&feet=subtalar/);
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  await feet.selectOption('one-axis ankle');
  await expect(page).not.toHaveURL(/feet=/);
  // "One leg" starts the run again from t = 0, its target set there, on the subtalar feet it needs.
  await page.locator('[data-folder="pose"] > .lil-title').click();
  await page.locator(`[data-pose="${oneLeg.id}"] button`).click();
  await expect(feet).toHaveValue('ankle + subtalar');
  await expect(page.locator('[data-coordinate="subtalar_angle_l"]')).toHaveCount(1);
  await expect(note).toContainText('the right foot lifts about 1 s after the target is set');
  // Under the named poses' buttons, where it was asked for (the patterns' folder is above, maybe out of view).
  await expect(page.locator('[data-folder="pose"] [data-role="note"]')).toHaveCount(1);
  await expect(page).toHaveURL(
    /#target=hip_flexion_r:0\.7854,knee_angle_r:-1\.0472&pelvis=free&preset=seed&feet=subtalar$/,
  );
});

test('subtalar feet: one-leg targets set from the sliders at 1 s of quiet standing lift the right foot and are held (t = 8-9 s, within 5 deg), the body standing', async ({
  page,
}) => {
  // Paused at 1 s (steps=500) while the sliders are set, so the targets start at the same step however busy the
  // machine: set as the run goes, a slower page set them later (the single-leg shift is sensitive to when).
  await open(page, '#target=&pelvis=free&preset=seed&feet=subtalar&steps=500');
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(500);
  await page.locator('[data-folder="pose"] > .lil-title').click();
  // Readable labels, the OpenSim name (the link's) on hover.
  const hip = page.locator('[data-target="hip_flexion_r"]');
  await expect(hip.locator('.lil-name')).toHaveText('Hip flexion R (deg)');
  await expect(hip).toHaveAttribute('title', 'hip_flexion_r');
  await page.locator('[data-target="hip_flexion_r"] input').fill('45');
  await page.locator('[data-target="knee_angle_r"] input').fill('-60');
  await expect(page).toHaveURL(/hip_flexion_r:0\.7854,knee_angle_r:-1\.0472/);
  expect(await simStep(page)).toBe(500);
  await page.getByText('Play', { exact: true }).click();
  await track(page, ['hip_flexion_r'], 8, 60_000);
  const held = await track(page, ['hip_flexion_r', 'knee_angle_r'], 9, 30_000);
  for (const [name, deg] of [
    ['hip_flexion_r', 45],
    ['knee_angle_r', -60],
  ] as const) {
    expect(held[name]!.min).toBeGreaterThan(deg - 5);
    expect(held[name]!.max).toBeLessThan(deg + 5);
  }
  expect(await comHeight(page)).toBeGreaterThan(0.9);
});

test('"Lunge" standing starts from its stride and settles the knees within 5 deg (t = 2-3 s); "Squat" puts the feet side by side again', async ({
  page,
}) => {
  const lunge = NAMED_POSES.find((p) => p.id === 'lunge')!;
  await open(page, '#pelvis=free&preset=seed');
  await page.locator('[data-folder="pose"] > .lil-title').click();
  await page.locator(`[data-pose="${lunge.id}"] button`).click();
  await expect(page).toHaveURL(/target=.*knee_angle_l:-0\.3345.*&pelvis=free&preset=seed&stride=0\.3$/);
  await expect(page.locator('[data-role="stride"] input').first()).toHaveValue('0.3');
  await expect(page.locator('[data-role="note"]')).toContainText('the right foot 0.3 m ahead of the left');
  await track(page, ['knee_angle_r'], 2, 50_000);
  const k = await track(page, ['knee_angle_r', 'knee_angle_l'], 3, 50_000);
  for (const name of ['knee_angle_r', 'knee_angle_l']) {
    const deg = (lunge.targets[name]! * 180) / Math.PI;
    expect(k[name]!.min).toBeGreaterThan(deg - 5);
    expect(k[name]!.max).toBeLessThan(deg + 5);
  }
  expect(await comHeight(page)).toBeGreaterThan(0.9);
  // Squat stands side by side: the stride leaves the link and the slider.
  await page.locator('[data-pose="squat"] button').click();
  await expect(page).toHaveURL(/knee_angle_r:-1\.0472&pelvis=free&preset=seed$/);
  await expect(page.locator('[data-role="stride"] input').first()).toHaveValue('0');
  // The slider: a new run from t = 0 with the left foot ahead.
  await page.locator('[data-role="stride"] input').first().fill('-0.2');
  await page.locator('[data-role="stride"] input').first().press('Enter');
  await expect(page).toHaveURL(/&stride=-0\.2$/);
  expect(await comHeight(page)).toBeGreaterThan(0.9);
});

test('a lunge link (stride=0.3) pauses at its step with every readout the same double as `reach --stride 0.3`', async ({
  page,
}) => {
  const lunge = NAMED_POSES.find((p) => p.id === 'lunge')!;
  const steps = 400;
  await open(page, `#target=${targetLink(lunge.targets)}&pelvis=free&preset=seed&stride=0.3&steps=${steps}`);
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  await expectReadoutsEqual(page, await standingReach(page, lunge.targets, steps, ['--stride', '0.3']));
});
