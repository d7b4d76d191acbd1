// Any OpenSim model in the browser: arm26 and three of its meshes picked with the model file button runs on
// the page (its own panel, readouts and bodies), its biceps flex its elbow; a broken file dropped on the page
// gets the reader's message and arm26 runs on; a model whose simulation diverges is paused with its reason; a
// link's model= opens it by URL, a URL that fails is said; back
// to gait2392; a link's excitations drive its model; gait2354 by link with pelvis=free lands on the ground and its
// Root fixed goes into the link; a model link with steps=N pauses at N with every readout the CLI's double
// (arm26 held, gait2354 on the ground); on a phone the model file row is inset and 44 px tall.
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { expect, type Page, test } from '@playwright/test';
import {
  backToGait2392Button,
  coordinate,
  expectModelReadoutsEqual,
  modelCliRun,
  modelRunButton,
  open,
  physicsStep,
  simStep,
  value,
} from './helpers.ts';

const fixture = (p: string) => fileURLToPath(new URL(`./fixtures/arm26/${p}`, import.meta.url));
const ARM26 = fixture('arm26.osim');
const GAIT2354 = fileURLToPath(new URL('./fixtures/gait2354/gait2354_simbody.osim', import.meta.url));
// leg6dof9musc, an OpenSim 2 file (Version 20303) of opensim-core's tests: its root is planar.
const LEG6DOF9MUSC = fileURLToPath(
  new URL('../tests/fixtures/opensim/legacy/leg6dof9musc.osim', import.meta.url),
);
// arm26 as an OpenSim 2 file (Version 20303) of opensim-core's tests.
const LEGACY_ARM26 = fileURLToPath(new URL('../tests/fixtures/opensim/legacy/arm26.osim', import.meta.url));
const MESHES = ['arm_r_humerus.vtp', 'arm_r_ulna.vtp', 'arm_r_radius.vtp'].map((m) =>
  fixture(`Geometry/${m}`),
);

/** Sets a muscle of the model panel to full excitation in its number box, as a user can type it. */
async function fullExcitation(page: Page, muscle: string): Promise<void> {
  const input = page.locator(`[data-testid="model-panel"] [data-muscle="${muscle}"] input`);
  await input.fill('1');
  await input.press('Enter');
  await expect(input).toHaveValue('1');
}

/** arm26 with a CoordinateActuator `elbow_motor` on r_elbow_flex of this optimal force (N m), controls in -1..1. */
function withElbowMotor(optimalForce: number): string {
  const motor = `<ForceSet name="forceset">\n\t\t\t<objects>\n<CoordinateActuator name="elbow_motor"><coordinate>r_elbow_flex</coordinate><optimal_force>${optimalForce}</optimal_force><min_control>-1</min_control><max_control>1</max_control></CoordinateActuator>`;
  const text = readFileSync(ARM26, 'utf8').replace('<ForceSet name="forceset">\n\t\t\t<objects>', motor);
  expect(text).toContain('elbow_motor');
  return text;
}

/** The step readout moves on: frames keep coming. */
async function framesComing(page: Page): Promise<void> {
  const before = await simStep(page);
  await expect.poll(() => simStep(page), { timeout: 20_000 }).toBeGreaterThan(before);
}

test('arm26 with its meshes from the file button: the biceps flex the elbow; a broken drop is refused, arm26 runs on', async ({
  page,
}) => {
  await open(page, '#cam=0.5,0.6,0.9,0,0.45,0');
  await page.getByTestId('model-file').setInputFiles([ARM26, ...MESHES]);
  const status = page.getByTestId('model-status');
  await expect(status).toContainText('arm26.osim: 3 bodies, 6 muscles, 2 coordinates; Thelen2003Muscle');
  await expect(page.getByTestId('model-panel')).toBeVisible();
  // gait2392's panel gives way to the model's.
  await expect(
    page.locator('.lil-gui.lil-root').filter({ hasText: 'Colour-blind safe colours' }),
  ).toBeHidden();
  await expect(page.locator('body')).toHaveAttribute('data-model', 'arm26.osim');
  // The bench is gait2392's: not drawn under a loaded model.
  await expect(page.locator('#viewport canvas')).toHaveAttribute('data-bench', 'hidden');
  // Three meshes drawn on their bodies; the model's others were not supplied.
  await expect(page.locator('body')).toHaveAttribute('data-model-meshes', '3');
  await expect(status).toContainText('meshes drawn: 3, 33 not supplied (inertia ellipsoids instead)');
  await expect(page).not.toHaveURL(/model=/);
  // Its muscles filed by side and joints crossed, and its coordinates in the readouts.
  await expect(
    page.locator('[data-testid="model-panel"] .lil-title').filter({ hasText: 'Right: shoulder and elbow' }),
  ).toBeVisible();
  await expect(page.locator('[data-testid="model-readouts"] [data-coordinate]')).toHaveCount(2);
  await framesComing(page);

  const start = await coordinate(page, 'r_elbow_flex');
  await fullExcitation(page, 'BIClong');
  await fullExcitation(page, 'BICshort');
  // r_elbow_flex (deg) increases: the elbow flexes.
  await expect.poll(() => coordinate(page, 'r_elbow_flex'), { timeout: 30_000 }).toBeGreaterThan(start + 20);

  // A broken file dropped on the page: the reader's message naming the element; arm26 keeps running.
  const broken = readFileSync(ARM26, 'utf8').replace(
    '<max_isometric_force>798.51999999999998<',
    '<max_isometric_force>x<',
  );
  await page.evaluate((text) => {
    const data = new DataTransfer();
    data.items.add(new File([text], 'broken.osim', { type: 'text/xml' }));
    document.body.dispatchEvent(
      new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }),
    );
  }, broken);
  await expect(status).toHaveAttribute('data-state', 'error');
  await expect(status).toContainText(
    'The model was not opened (what ran runs on): openModel.text: broken.osim: ',
  );
  await expect(status).toContainText(
    'broken.osim: OpenSimDocument/Model[arm26]/ForceSet[forceset]/objects/Thelen2003Muscle[TRIlong]/max_isometric_force: "x" is not a number',
  );
  await expect(page.locator('body')).toHaveAttribute('data-model', 'arm26.osim');
  await framesComing(page);
  await expect(page.getByTestId('failure')).toBeHidden();

  // Back to gait2392: its panel and readouts again, the ragdoll running.
  await backToGait2392Button(page).click();
  await expect(page.getByTestId('model-panel')).toHaveCount(0);
  await expect(
    page.locator('.lil-gui.lil-root').filter({ hasText: 'Colour-blind safe colours' }),
  ).toBeVisible();
  await expect(page.locator('[data-coordinate="knee_angle_r"]')).toBeVisible();
  await expect(page.locator('#viewport canvas')).toHaveAttribute('data-bench', 'shown');
  await framesComing(page);
});

test('an OpenSim 2 arm26 (joints inside bodies, VisibleObject meshes) from the file button: its meshes drawn, the biceps flex the elbow', async ({
  page,
}) => {
  await open(page, '#cam=0.5,0.6,0.9,0,0.45,0');
  await page.getByTestId('model-file').setInputFiles([LEGACY_ARM26, ...MESHES]);
  const status = page.getByTestId('model-status');
  // Its ground body became the Ground (the 4.x arm26 has a third body, its base, welded there).
  await expect(status).toContainText('arm26.osim: 2 bodies, 6 muscles, 2 coordinates; Thelen2003Muscle');
  // Its 30 body meshes named under VisibleObject, three of them supplied and drawn.
  await expect(page.locator('body')).toHaveAttribute('data-model-meshes', '3');
  await expect(status).toContainText('meshes drawn: 3, 27 not supplied (inertia ellipsoids instead)');
  await framesComing(page);
  const start = await coordinate(page, 'r_elbow_flex');
  await fullExcitation(page, 'BIClong');
  await fullExcitation(page, 'BICshort');
  await expect.poll(() => coordinate(page, 'r_elbow_flex'), { timeout: 30_000 }).toBeGreaterThan(start + 20);
});

test('model=<url> opens a model by URL with its meshes beside it; a URL that fails is said, gait2392 runs on', async ({
  page,
}) => {
  await page.route('**/models/arm26.osim', (route) =>
    route.fulfill({ path: ARM26, contentType: 'text/xml' }),
  );
  await page.route('**/models/Geometry/*.vtp', (route) => {
    const name = new URL(route.request().url()).pathname.split('/').at(-1)!;
    const path = fixture(`Geometry/${name}`);
    return MESHES.includes(path) ? route.fulfill({ path }) : route.fulfill({ status: 404 });
  });
  await page.route('**/models/missing.osim', (route) => route.fulfill({ status: 404 }));
  await open(page, '#model=models%2Fmissing.osim');
  const status = page.getByTestId('model-status');
  await expect(status).toHaveText(
    'The model models/missing.osim could not be fetched (the simulation runs on): HTTP 404 Not Found',
  );
  await framesComing(page);

  // The link's excitations are the model's muscles': on its sliders, the elbow flexing; one it lacks is said.
  await open(page, '#a=BIClong:1,BICshort:1,nope:0.5&model=models%2Farm26.osim');
  await expect(status).toContainText('arm26.osim: 3 bodies, 6 muscles, 2 coordinates');
  await expect(status).toContainText('excitations of muscles the model lacks were dropped: nope');
  await expect(page.locator('body')).toHaveAttribute('data-model-meshes', '3');
  const slider = (m: string) => page.locator(`[data-testid="model-panel"] [data-muscle="${m}"] input`);
  await expect(slider('BIClong')).toHaveValue('1');
  await expect(page).toHaveURL(
    /#a=BIClong:1,BICshort:1&pelvis=fixed&preset=seed&model=models%2Farm26\.osim$/,
  );
  // The elbow (0 deg in the file) flexes from t = 0.
  await expect.poll(() => coordinate(page, 'r_elbow_flex'), { timeout: 30_000 }).toBeGreaterThan(20);
  // A slider moved is in the link, by muscle name, in the model's order.
  await fullExcitation(page, 'TRIlat');
  await expect(page).toHaveURL(/#a=TRIlat:1,BIClong:1,BICshort:1&/);
  // Restarted from t = 0, the sliders keep their excitations. (The list has scrolled under the panel's sticky
  // title: the button is clicked as an event, not at its place on the screen.)
  const before = await simStep(page);
  await page
    .locator('[data-testid="model-panel"] .lil-controller')
    .filter({ hasText: 'Restart (t = 0)' })
    .locator('button')
    .dispatchEvent('click');
  await expect.poll(() => simStep(page), { timeout: 20_000 }).toBeLessThan(before);
  await expect(slider('TRIlat')).toHaveValue('1');
  await expect(slider('BIClong')).toHaveValue('1');
  await expect(page).toHaveURL(/#a=TRIlat:1,BIClong:1,BICshort:1&/);
});

test('a model whose simulation diverges is paused with when and which body; the page runs on and closes it', async ({
  page,
}) => {
  // arm26 with a 1e6 N m elbow motor at full control: the arm turns past any body's motion within two steps.
  const text = withElbowMotor(1_000_000);
  await page.route('**/models/spinner.osim', (route) =>
    route.fulfill({ body: text, contentType: 'text/xml' }),
  );
  await page.route(/\/models\/.*\.vtp$/, (route) => route.fulfill({ status: 404 }));
  await open(page, '#model=models%2Fspinner.osim&u=elbow_motor:1');
  const status = page.getByTestId('model-status');
  await expect(status).toHaveAttribute('data-state', 'error');
  await expect(status).toContainText(
    "The model's simulation stopped, paused where it was (close the model to go back): the simulation diverged at t = 0.004 s: body r_humerus turns at",
  );
  await expect(page.locator('body')).toHaveAttribute('data-model', 'spinner.osim');
  await expect(page.getByTestId('failure')).toBeHidden();
  await backToGait2392Button(page).click();
  await expect(page.getByTestId('model-panel')).toHaveCount(0);
  await expect(page.locator('[data-coordinate="knee_angle_r"]')).toBeVisible();
  // The pause the divergence made holds for the ragdoll too, until Play.
  await page.getByText('Play', { exact: true }).click();
  await framesComing(page);
});

test("a model's CoordinateActuator control in the link drives it from the start, on its slider", async ({
  page,
}) => {
  const text = withElbowMotor(20);
  await page.route('**/models/motor.osim', (route) => route.fulfill({ body: text, contentType: 'text/xml' }));
  await page.route(/\/models\/.*\.vtp$/, (route) => route.fulfill({ status: 404 }));
  await open(page, '#model=models%2Fmotor.osim&u=elbow_motor:1');
  await expect(page.locator('[data-actuator="elbow_motor"] input')).toHaveValue('20');
  // 20 N m on the elbow, no muscle: it flexes (0 deg in the file).
  await expect.poll(() => coordinate(page, 'r_elbow_flex'), { timeout: 30_000 }).toBeGreaterThan(20);
  await expect(page).toHaveURL(/#pelvis=fixed&preset=seed&model=models%2Fmotor\.osim&u=elbow_motor:1$/);

  // With steps=, the link's control and excitation replay the CLI's run of the same file to the same doubles.
  const dir = mkdtempSync(join(tmpdir(), 'musclepose-e2e-'));
  try {
    const file = join(dir, 'motor.osim');
    writeFileSync(file, text);
    await expectCliReplay(
      page,
      '#a=TRIlong:0.5&steps=250&model=models%2Fmotor.osim&u=elbow_motor:0.75',
      file,
      250,
      { TRIlong: 0.5, elbow_motor: 0.75 },
      [],
    );
  } finally {
    rmSync(dir, { recursive: true });
  }
});

test('a floating model by link with pelvis=free lands on the ground; its Root fixed is in the link and holds it', async ({
  page,
}) => {
  await page.route('**/models/gait2354_simbody.osim', (route) =>
    route.fulfill({ path: GAIT2354, contentType: 'text/xml' }),
  );
  // No meshes: its bodies are drawn as their inertia ellipsoids. Some answer 404, the others with an HTML page
  // and 200, as a single-page host (vite preview) answers any path it lacks.
  await page.route(/\/models\/.*\.vtp$/, (route) =>
    /_r\.vtp$/.test(route.request().url())
      ? route.fulfill({ status: 200, contentType: 'text/html', body: '<!doctype html><html></html>' })
      : route.fulfill({ status: 404 }),
  );
  await open(page, '#pelvis=free&model=models%2Fgait2354_simbody.osim');
  await expect(page.getByTestId('model-status')).toContainText(
    'gait2354_simbody.osim: 12 bodies, 54 muscles',
  );
  // Meshes its server does not have (404) are not supplied, not failures.
  await expect(page.getByTestId('model-status')).toContainText('meshes drawn: 0, 19 not supplied');
  // Its 23 coordinates' readouts scroll in their column: the view keeps more than 45% of the 800 px height.
  const view = await page.locator('#viewport').boundingBox();
  expect(view!.height).toBeGreaterThan(360);
  const ty = () => value(page, '[data-testid="model-readouts"] [data-coordinate="pelvis_ty"]');
  // After 0.5 s a free fall would have taken the pelvis from 0.95 m to -0.28 m; the ground (under the feet, at
  // -0.064 m) holds the body, which collapses onto it.
  await expect.poll(() => simStep(page), { timeout: 30_000 }).toBeGreaterThan(250);
  expect(await ty()).toBeGreaterThan(-0.064);
  expect(await ty()).toBeLessThan(0.95);
  await page
    .locator('[data-testid="model-panel"] .lil-controller')
    .filter({ hasText: 'Root' })
    .locator('select')
    .selectOption('fixed');
  await expect(page).toHaveURL(/#pelvis=fixed&preset=seed&model=models%2Fgait2354_simbody\.osim$/);
  await expect.poll(ty, { timeout: 20_000 }).toBe(0.95);
});

/**
 * Opens a model by a link with `steps`, waits until it has paused there, and expects every model readout to be the
 * same double as the last row of the CLI's `run --model` of the same file, excitations and root: the page shows
 * rad * (180 / pi) for a rotation (computed the same way here) and metres as they are.
 */
async function expectCliReplay(
  page: Page,
  hash: string,
  file: string,
  steps: number,
  excitations: Readonly<Record<string, number>>,
  pelvis: readonly string[],
): Promise<void> {
  await open(page, hash);
  await expect(page.locator('body')).toHaveAttribute('data-model', file.split('/').at(-1)!);
  await expect.poll(() => simStep(page), { timeout: 60_000 }).toBe(steps);
  await expect(modelRunButton(page)).toBeAttached();
  const duration = steps * (await physicsStep(page));
  const cli = modelCliRun(file, duration, ['--activations', JSON.stringify(excitations), ...pelvis]);
  expect(cli.rows.at(-1)![0]).toBe(duration);
  await expectModelReadoutsEqual(page, file, cli);
}

test('a model link with steps=N pauses at N, every readout the same double as the CLI run of the same file', async ({
  page,
}) => {
  await page.route('**/models/arm26.osim', (route) =>
    route.fulfill({ path: ARM26, contentType: 'text/xml' }),
  );
  await page.route(/\/models\/.*\.vtp$/, (route) => route.fulfill({ status: 404 }));
  const excitations = { BIClong: 0.8, TRIlong: 0.35 };
  const steps = 300;
  await expectCliReplay(
    page,
    `#a=BIClong:0.8,TRIlong:0.35&steps=${steps}&model=models%2Farm26.osim`,
    ARM26,
    steps,
    excitations,
    [],
  );
  // The muscles moved the elbow from its default 0 deg (the triceps' long head extends it past 0 by 300 steps).
  expect(Math.abs(await coordinate(page, 'r_elbow_flex'))).toBeGreaterThan(5);
  await expect(page).toHaveURL(/steps=300/);
  // Run on past it: the link no longer says where the motion ends.
  await modelRunButton(page).dispatchEvent('click');
  await expect.poll(() => simStep(page), { timeout: 20_000 }).toBeGreaterThan(steps);
  await expect(page).not.toHaveURL(/steps=/);
});

test('a floating model by link with pelvis=free and steps=N: the same doubles as the CLI run on the ground', async ({
  page,
}) => {
  await page.route('**/models/gait2354_simbody.osim', (route) =>
    route.fulfill({ path: GAIT2354, contentType: 'text/xml' }),
  );
  await page.route(/\/models\/.*\.vtp$/, (route) => route.fulfill({ status: 404 }));
  const steps = 200;
  await expectCliReplay(
    page,
    `#a=soleus_r:0.6,vas_int_l:0.4&pelvis=free&steps=${steps}&model=models%2Fgait2354_simbody.osim`,
    GAIT2354,
    steps,
    { soleus_r: 0.6, vas_int_l: 0.4 },
    ['--pelvis', 'free'],
  );
});

test('an OpenSim 2 file of a 2D model (planar root) by link with pelvis=free and steps=N: the same doubles as the CLI', async ({
  page,
}) => {
  await page.route('**/models/leg6dof9musc.osim', (route) =>
    route.fulfill({ path: LEG6DOF9MUSC, contentType: 'text/xml' }),
  );
  await page.route(/\/models\/.*\.vtp$/, (route) => route.fulfill({ status: 404 }));
  const steps = 200;
  await expectCliReplay(
    page,
    `#a=vas_int_r:0.5,bifemlh_r:0.3&pelvis=free&steps=${steps}&model=models%2Fleg6dof9musc.osim`,
    LEG6DOF9MUSC,
    steps,
    { vas_int_r: 0.5, bifemlh_r: 0.3 },
    ['--pelvis', 'free'],
  );
  await expect(page.getByTestId('model-status')).toContainText(
    'leg6dof9musc.osim: 7 bodies, 9 muscles, 7 coordinates; Thelen2003Muscle',
  );
});

test.describe('phone', () => {
  test.use({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true });

  test('the model file row in the sheet: inset from the edge, its button 44 px tall', async ({ page }) => {
    await open(page, '');
    await page.getByTestId('panel-toggle').tap();
    const input = page.getByTestId('model-file');
    await expect(input).toBeVisible();
    const box = (await input.boundingBox())!;
    expect(box.x).toBeGreaterThanOrEqual(8);
    expect(box.height).toBeGreaterThanOrEqual(44);
  });
});
