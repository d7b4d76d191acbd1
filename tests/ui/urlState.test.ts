import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import {
  BALANCES,
  DEFAULT_BALANCE,
  FEET,
  MAX_STRIDE,
  MUSCLE_MODELS,
  PELVIS_MODES,
  PRESETS,
} from '../../src/host/protocol.ts';
import { poseCoordinates } from '../../src/model/ragdoll/poseCoordinates.ts';
import { RAGDOLL_BODIES, SUBTALAR_BODIES } from '../../src/model/ragdoll/spec.ts';
import { COLOUR_SCALES } from '../../src/ui/colour.ts';
import {
  BODY_VIEWS,
  configOf,
  DEFAULT_STATE,
  decodeHash,
  encodeHash,
  MAX_HASH_LENGTH,
  quantiseExcitation,
  quantiseTarget,
  runOf,
  type UrlState,
} from '../../src/ui/urlState.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const muscles = model.muscles.map((m) => m.name);
const coordinates = poseCoordinates(model);

/** Any subset of the pose coordinates, each at any double in its range. */
const targetsArb = fc
  .subarray(coordinates)
  .chain((cs) =>
    fc
      .tuple(...cs.map((c) => fc.double({ min: c.range[0], max: c.range[1], noNaN: true })))
      .map((values) => Object.fromEntries(cs.map((c, i) => [c.name, values[i]! + 0]))),
  );

const mm = fc.integer({ min: -100_000, max: 100_000 }).map((v) => v / 1000 + 0);
const baseArb = fc.record({
  excitations: fc
    .uniqueArray(fc.constantFrom(...muscles), { maxLength: 20 })
    .chain((names) =>
      fc
        .tuple(...names.map(() => fc.double({ min: Number.MIN_VALUE, max: 1, noNaN: true })))
        .map((values) => Object.fromEntries(names.map((n, i) => [n, values[i]!]))),
    ),
  pelvis: fc.constantFrom(...PELVIS_MODES),
  preset: fc.constantFrom(...PRESETS),
  activationDynamics: fc.boolean(),
  muscleModel: fc.constantFrom(...MUSCLE_MODELS),
  feet: fc.constantFrom(...FEET),
  colourScale: fc.constantFrom(...COLOUR_SCALES),
  steps: fc.option(fc.integer({ min: 0, max: 1_000_000 }), { nil: null }),
  camera: fc.option(fc.record({ position: fc.tuple(mm, mm, mm), target: fc.tuple(mm, mm, mm) }), {
    nil: null,
  }),
  view: fc.constantFrom(...BODY_VIEWS),
  // Relative paths and http(s) URLs, with the characters a link must escape (&, =, #, %, spaces).
  motion: fc.option(
    fc
      .tuple(
        fc.constantFrom('', 'https://example.org/', 'http://127.0.0.1:8000/a b/'),
        fc.string({ minLength: 1, maxLength: 30 }),
      )
      .map(([base, path]) => `${base}${path.replace(/^[a-z][a-z0-9+.-]*:/i, 'x')}`),
    { nil: null },
  ),
  model: fc.option(
    fc
      .tuple(fc.constantFrom('', 'https://example.org/models/'), fc.string({ minLength: 1, maxLength: 30 }))
      .map(([base, path]) => `${base}${path.replace(/^[a-z][a-z0-9+.-]*:/i, 'x')}.osim`),
    { nil: null },
  ),
});
/** Pushes in step order (ties kept in order), any body of the feet's ragdoll but the pelvis when it is fixed. */
const pushesArb = (pelvis: string, feet: string) =>
  fc
    .array(
      fc.record({
        step: fc.integer({ min: 0, max: 1_000_000 }),
        body: fc.constantFrom(
          ...(feet === 'subtalar' ? SUBTALAR_BODIES : RAGDOLL_BODIES).filter(
            (b) => pelvis === 'free' || b !== 'pelvis',
          ),
        ),
        force: fc.tuple(mm, mm, mm),
        duration: fc.integer({ min: 1, max: 1000 }).map((ms) => ms / 1000),
      }),
      { maxLength: 4 },
    )
    .map((p) => p.sort((a, b) => a.step - b.step));
const stateArb: fc.Arbitrary<UrlState> = baseArb.chain((base) =>
  fc
    .tuple(
      fc.option(targetsArb, { nil: null }),
      pushesArb(base.pelvis, base.feet),
      // A stride is the free pelvis's (any double within MAX_STRIDE), none on the fixed pelvis.
      base.pelvis === 'free' ? fc.double({ min: -MAX_STRIDE, max: MAX_STRIDE, noNaN: true }) : fc.constant(0),
      // A balance is the free pelvis's; on the fixed pelvis the default.
      base.pelvis === 'free' ? fc.constantFrom(...BALANCES) : fc.constant(DEFAULT_BALANCE),
    )
    .map(
      ([targets, pushes, stride, balance]): UrlState => ({
        ...base,
        stride: stride === 0 ? 0 : stride,
        balance,
        targets,
        pushes,
        // A model's actuator controls, any finite value (a model's only).
        controls: base.model === null ? {} : { elbow_motor: -2.5, 'r shoulder': 0.125 },
      }),
    ),
);

describe('pose URL', () => {
  it('view=simple draws the capsules; bones, the default, is not written; anything else is named', () => {
    const simple = decodeHash('#pelvis=fixed&preset=seed&view=simple', muscles);
    expect(simple.warnings).toEqual([]);
    expect(simple.state.view).toBe('simple');
    expect(encodeHash(simple.state, muscles)).toBe('#pelvis=fixed&preset=seed&view=simple');
    expect(encodeHash({ ...simple.state, view: 'bones' }, muscles)).toBe('#pelvis=fixed&preset=seed');
    const bad = decodeHash('#pelvis=fixed&view=xray', muscles);
    expect(bad.state.view).toBe('bones');
    expect(bad.warnings).toEqual(['view: "xray" is not bones or simple, using bones']);
  });

  it('reads the issue example', () => {
    const { state, warnings } = decodeHash('#a=sar_r:0.8,grac_r:0.6&pelvis=fixed&preset=seed', muscles);
    expect(warnings).toEqual([]);
    expect(state).toEqual({ ...DEFAULT_STATE, excitations: { sar_r: 0.8, grac_r: 0.6 } });
    // The model lists sar_r before grac_r: excitations are written in model order.
    expect(encodeHash(state, muscles)).toBe('#a=sar_r:0.8,grac_r:0.6&pelvis=fixed&preset=seed');
  });

  it('round-trips every state exactly, without warnings', () => {
    fc.assert(
      fc.property(stateArb, (state) => {
        const hash = encodeHash(state, muscles);
        const back = decodeHash(hash, muscles, coordinates);
        expect(back.warnings).toEqual([]);
        expect(back.state).toEqual(state);
        expect(encodeHash(back.state, muscles)).toBe(hash);
      }),
    );
  });

  it('an empty hash is the default state', () => {
    expect(decodeHash('', muscles)).toEqual({ state: DEFAULT_STATE, warnings: [] });
    expect(decodeHash('#', muscles)).toEqual({ state: DEFAULT_STATE, warnings: [] });
  });

  it('reads the colour scale, writes it only when not the seed scale, drops a bad one with a warning', () => {
    const cb = decodeHash('#a=sar_r:0.5&pelvis=fixed&preset=seed&colour=cb', muscles);
    expect(cb.warnings).toEqual([]);
    expect(cb.state.colourScale).toBe('cb');
    expect(encodeHash(cb.state, muscles)).toBe('#a=sar_r:0.5&pelvis=fixed&preset=seed&colour=cb');
    const seed = decodeHash('#pelvis=fixed&preset=seed&colour=seed', muscles);
    expect(seed.warnings).toEqual([]);
    expect(encodeHash(seed.state, muscles)).toBe('#pelvis=fixed&preset=seed');
    const bad = decodeHash('#colour=<i>viridis</i>', muscles);
    expect(bad.state.colourScale).toBe('seed');
    expect(bad.warnings).toEqual(['colour: "<i>viridis</i>" is not seed or cb, using seed']);
    // The colour is not the motion: the run a link describes is the same under either scale.
    expect(runOf(cb.state)).toEqual(runOf({ ...cb.state, colourScale: 'seed' }));
  });

  it('reads the muscle model, writes it only when not Thelen, drops a bad one with a warning', () => {
    const millard = decodeHash('#a=sar_r:0.5&pelvis=fixed&preset=seed&muscle=millard', muscles);
    expect(millard.warnings).toEqual([]);
    expect(millard.state.muscleModel).toBe('millard');
    expect(encodeHash(millard.state, muscles)).toBe('#a=sar_r:0.5&pelvis=fixed&preset=seed&muscle=millard');
    expect(configOf(millard.state).muscleModel).toBe('millard');
    const thelen = decodeHash('#pelvis=fixed&preset=seed&muscle=thelen', muscles).state;
    expect(encodeHash(thelen, muscles)).toBe('#pelvis=fixed&preset=seed');
    const bad = decodeHash('#muscle=hill', muscles);
    expect(bad.state.muscleModel).toBe('thelen');
    expect(bad.warnings).toEqual(['muscle: "hill" is not thelen or millard or degroote, using thelen']);
  });

  it('reads the stride standing, writes it only when not 0 with the pelvis free, drops a bad one with a warning', () => {
    const link = '#target=&pelvis=free&preset=seed&stride=0.35';
    const split = decodeHash(link, muscles, coordinates);
    expect(split.warnings).toEqual([]);
    expect(split.state.stride).toBe(0.35);
    expect(encodeHash(split.state, muscles)).toBe(link);
    expect(runOf(split.state).config.stride).toBe(0.35);
    expect(decodeHash('#pelvis=free&stride=-0.2', muscles).state.stride).toBe(-0.2);
    const side = decodeHash('#pelvis=free&preset=seed&stride=0', muscles).state;
    expect(side.stride).toBe(0);
    expect(encodeHash(side, muscles)).toBe('#pelvis=free&preset=seed');
    expect(runOf(side).config).not.toHaveProperty('stride');
    for (const [value, shown] of [
      ['0.6', '"0.6"'],
      ['-0.51', '"-0.51"'],
      ['far', '"far"'],
      ['', '""'],
      ['Infinity', '"Infinity"'],
    ]) {
      const bad = decodeHash(`#pelvis=free&stride=${value}`, muscles);
      expect(bad.state.stride).toBe(0);
      expect(bad.warnings).toEqual([`stride: ${shown} is not a stride in -0.5..0.5 m, using 0`]);
    }
    const fixed = decodeHash('#pelvis=fixed&stride=0.35', muscles);
    expect(fixed.state.stride).toBe(0);
    expect(fixed.warnings).toEqual([
      'stride: the pelvis is fixed (the stride is where the feet stand, with pelvis=free), ignored',
    ]);
  });

  it('reads the balance standing, writes it only when not the default with the pelvis free, names a bad one', () => {
    const other = BALANCES.find((b) => b !== DEFAULT_BALANCE)!;
    const link = `#target=&pelvis=free&preset=seed&balance=${other}`;
    const qp = decodeHash(link, muscles, coordinates);
    expect(qp.warnings).toEqual([]);
    expect(qp.state.balance).toBe(other);
    expect(encodeHash(qp.state, muscles)).toBe(link);
    expect(runOf(qp.state).config.balance).toBe(other);
    const named = decodeHash(
      `#target=&pelvis=free&preset=seed&balance=${DEFAULT_BALANCE}`,
      muscles,
      coordinates,
    );
    expect(named.warnings).toEqual([]);
    expect(encodeHash(named.state, muscles)).toBe('#target=&pelvis=free&preset=seed');
    expect(runOf(named.state).config).not.toHaveProperty('balance');
    const bad = decodeHash('#pelvis=free&balance=pid', muscles);
    expect(bad.state.balance).toBe(DEFAULT_BALANCE);
    expect(bad.warnings).toEqual([`balance: "pid" is not stance or qp, using ${DEFAULT_BALANCE}`]);
    const fixed = decodeHash(`#pelvis=fixed&balance=${other}`, muscles);
    expect(fixed.state.balance).toBe(DEFAULT_BALANCE);
    expect(fixed.warnings).toEqual([
      'balance: the pelvis is fixed (the balance stands the body, with pelvis=free), ignored',
    ]);
    expect(runOf(fixed.state).config).not.toHaveProperty('balance');
  });

  it('reads the feet, writes them only when subtalar, drops a bad value with a warning', () => {
    const link =
      '#target=hip_flexion_r:0.7854,knee_angle_r:-1.0472&pelvis=free&preset=seed&feet=subtalar&steps=5';
    const subtalar = decodeHash(link, muscles, coordinates);
    expect(subtalar.warnings).toEqual([]);
    expect(subtalar.state.feet).toBe('subtalar');
    expect(encodeHash(subtalar.state, muscles)).toBe(link);
    expect(runOf(subtalar.state).config.feet).toBe('subtalar');
    const hinge = decodeHash('#pelvis=free&preset=seed&feet=hinge', muscles).state;
    expect(hinge.feet).toBe('hinge');
    expect(encodeHash(hinge, muscles)).toBe('#pelvis=free&preset=seed');
    expect(decodeHash('#pelvis=free', muscles).state.feet).toBe('hinge');
    const bad = decodeHash('#pelvis=free&feet=flat', muscles);
    expect(bad.state.feet).toBe('hinge');
    expect(bad.warnings).toEqual(['feet: "flat" is not hinge or subtalar, using hinge']);
    // A talus is a body of subtalar feet: pushed there, and dropped with a warning on hinge feet.
    const push = 'push=10:talus_l:0:0:30:0.1,20:foot_l:0:0:30:0.1';
    const talus = decodeHash(`#pelvis=free&preset=seed&feet=subtalar&${push}`, muscles);
    expect(talus.warnings).toEqual([]);
    expect(talus.state.pushes.map((p) => p.body)).toEqual(['talus_l', 'foot_l']);
    const dropped = decodeHash(`#pelvis=free&preset=seed&${push}`, muscles);
    expect(dropped.warnings).toEqual([
      'push: a talus is a body of subtalar feet only (feet=subtalar), its pushes ignored',
    ]);
    expect(dropped.state.pushes.map((p) => p.body)).toEqual(['foot_l']);
  });

  it('drops or clamps bad input and names each problem', () => {
    const { state, warnings } = decodeHash(
      '#a=sar_r:1.5,nope_r:0.3,grac_r:abc,vas_int_r:-2,semimem_r:0x1,semiten_r:,bifemsh_r:0.25&pelvis=flying&preset=x&foo=1&steps=1.5&cam=1,2',
      muscles,
    );
    expect(state.excitations).toEqual({ sar_r: 1, bifemsh_r: 0.25 });
    expect(state.pelvis).toBe('fixed');
    expect(state.preset).toBe('seed');
    expect(state.steps).toBeNull();
    expect(state.camera).toBeNull();
    const text = warnings.join('\n');
    for (const fragment of [
      'sar_r',
      'nope_r',
      'grac_r',
      'vas_int_r',
      'semimem_r',
      'semiten_r',
      'flying',
      '"x"',
      'foo',
      'steps',
      'cam',
    ]) {
      expect(text).toContain(fragment);
    }
    expect(warnings).toHaveLength(11);
  });

  it('reads pose targets, clamps or drops bad ones, on either pelvis', () => {
    const knee = coordinates.find((c) => c.name === 'knee_angle_r')!;
    const ok = decodeHash('#target=knee_angle_r:-1.05,hip_flexion_r:0.5&pelvis=fixed', muscles, coordinates);
    expect(ok.warnings).toEqual([]);
    expect(ok.state.targets).toEqual({ knee_angle_r: -1.05, hip_flexion_r: 0.5 });
    expect(encodeHash(ok.state, muscles)).toBe(
      '#target=hip_flexion_r:0.5,knee_angle_r:-1.05&pelvis=fixed&preset=seed',
    );
    // `target=` alone: pose control on, nothing set (every coordinate held where it starts).
    expect(decodeHash('#target=', muscles, coordinates).state.targets).toEqual({});
    const bad = decodeHash(
      '#target=knee_angle_r:-9,pelvis_tilt:0.1,ankle_angle_r:x,hip_flexion_l:0.2,hip_flexion_l:0.3',
      muscles,
      coordinates,
    );
    expect(bad.state.targets).toEqual({ knee_angle_r: knee.range[0], hip_flexion_l: 0.3 });
    const text = bad.warnings.join('\n');
    for (const fragment of ['knee_angle_r', 'clamped', 'pelvis_tilt', 'ankle_angle_r', 'hip_flexion_l']) {
      expect(text).toContain(fragment);
    }
    expect(bad.warnings).toHaveLength(4);
    const free = decodeHash('#target=knee_angle_r:-1&pelvis=free', muscles, coordinates);
    expect(free.state.targets).toEqual({ knee_angle_r: -1 });
    expect(free.warnings).toEqual([]);
    // Without the coordinates every target is unknown, never kept.
    expect(decodeHash('#target=knee_angle_r:-1', muscles).state.targets).toEqual({});
    const html = decodeHash(`#target=${encodeURIComponent('<b>x</b>')}:1`, muscles, coordinates);
    expect(html.state.targets).toEqual({});
    expect(html.warnings.join('\n')).toContain('"<b>x</b>"');
  });

  it('reads pushes, drops bad ones with a warning, and the pelvis only when it is free', () => {
    const ok = decodeHash('#pelvis=free&push=900:torso:0:0:-150:0.1,500:pelvis:150:0:0:0.1', muscles);
    expect(ok.warnings).toEqual([]);
    expect(ok.state.pushes).toEqual([
      { step: 500, body: 'pelvis', force: [150, 0, 0], duration: 0.1 },
      { step: 900, body: 'torso', force: [0, 0, -150], duration: 0.1 },
    ]);
    expect(encodeHash(ok.state, muscles)).toBe(
      '#pelvis=free&preset=seed&push=500:pelvis:150:0:0:0.1,900:torso:0:0:-150:0.1',
    );
    const bad = decodeHash(
      '#pelvis=free&push=1.5:pelvis:1:0:0:0.1,5:hand:1:0:0:0.1,5:torso:1:0:0,5:torso:1e9:0:0:0.1,5:torso:1:0:0:0,5:torso:1:0:0:0.2',
      muscles,
    );
    expect(bad.state.pushes).toEqual([{ step: 5, body: 'torso', force: [1, 0, 0], duration: 0.2 }]);
    expect(bad.warnings).toHaveLength(5);
    const fixed = decodeHash('#pelvis=fixed&push=5:pelvis:1:0:0:0.1', muscles);
    expect(fixed.state.pushes).toEqual([]);
    expect(fixed.warnings.join('\n')).toContain('pelvis is fixed');
  });

  it('reads a motion URL, relative or http(s), escaped in the link; drops other schemes with a warning', () => {
    const state = { ...DEFAULT_STATE, motion: 'motion/walk trial.mot?a=1&b=2#x' };
    const hash = encodeHash(state, muscles);
    expect(hash).toBe('#pelvis=fixed&preset=seed&motion=motion%2Fwalk%20trial.mot%3Fa%3D1%26b%3D2%23x');
    expect(decodeHash(hash, muscles)).toEqual({ state, warnings: [] });
    expect(decodeHash('#motion=https%3A%2F%2Fexample.org%2Fw.mot', muscles).state.motion).toBe(
      'https://example.org/w.mot',
    );
    expect(decodeHash('#motion=javascript:alert(1)', muscles)).toEqual({
      state: DEFAULT_STATE,
      warnings: ['motion: "javascript:alert(1)" is not an http(s) or relative URL, ignored'],
    });
    expect(decodeHash('#motion=', muscles).warnings).toEqual([
      'motion: a URL of 1..2000 characters is needed, ignored',
    ]);
  });

  it('reads a model URL like a motion URL, escaped in the link; drops other schemes with a warning', () => {
    const state = { ...DEFAULT_STATE, model: 'models/arm 26.osim?v=1' };
    const hash = encodeHash(state, muscles);
    expect(hash).toBe('#pelvis=fixed&preset=seed&model=models%2Farm%2026.osim%3Fv%3D1');
    expect(decodeHash(hash, muscles)).toEqual({ state, warnings: [] });
    expect(decodeHash('#model=file:///etc/passwd', muscles)).toEqual({
      state: DEFAULT_STATE,
      warnings: ['model: "file:///etc/passwd" is not an http(s) or relative URL, ignored'],
    });
    expect(decodeHash('#model=', muscles).warnings).toEqual([
      'model: a URL of 1..2000 characters is needed, ignored',
    ]);
  });

  it("with a model, a= names the model's muscles (any name, clamped to 0..1) and gait2392 runs without them", () => {
    const state: UrlState = {
      ...DEFAULT_STATE,
      excitations: { BIClong: 1, 'bic & long #2': 0.25, TRIlat: 0.5 },
      pelvis: 'free',
      model: 'models/arm26.osim',
    };
    // The order given first (the model's muscles, once known), then any others by name; odd names escaped.
    const hash = encodeHash(state, ['TRIlat']);
    expect(hash).toBe(
      '#a=TRIlat:0.5,BIClong:1,bic%20%26%20long%20%232:0.25&pelvis=free&preset=seed&model=models%2Farm26.osim',
    );
    expect(decodeHash(hash, muscles)).toEqual({ state, warnings: [] });
    expect(runOf(state).excitations).toEqual({});
    expect(runOf({ ...state, model: null }).excitations).toEqual(state.excitations);
    const clamped = decodeHash('#a=BIClong:2,BRA:0&model=arm26.osim', muscles);
    expect(clamped.state.excitations).toEqual({ BIClong: 1 });
    expect(clamped.warnings).toEqual(['BIClong: 2 is outside 0..1, clamped to 1']);
    // A model key that opens nothing leaves gait2392's muscles only.
    const none = decodeHash('#a=BIClong:1,sar_r:0.5&model=', muscles);
    expect(none.state.excitations).toEqual({ sar_r: 0.5 });
    expect(none.warnings).toEqual([
      'model: a URL of 1..2000 characters is needed, ignored',
      'unknown muscle "BIClong" ignored',
    ]);
  });

  it("with a model, u= holds its actuators' controls by name; without one they are ignored and said", () => {
    const state: UrlState = { ...DEFAULT_STATE, model: 'tug.osim', controls: { push: -0.5, pull: 2 } };
    const hash = encodeHash(state, muscles);
    expect(hash).toBe('#pelvis=fixed&preset=seed&model=tug.osim&u=pull:2,push:-0.5');
    expect(decodeHash(hash, muscles)).toEqual({ state, warnings: [] });
    expect(decodeHash('#u=push:1', muscles)).toEqual({
      state: DEFAULT_STATE,
      warnings: ["u: actuator controls are a loaded model's, and no model is opened: ignored"],
    });
    expect(decodeHash('#model=tug.osim&u=push:x,pull:0', muscles).warnings).toEqual([
      'push: "x" is not a number, ignored',
    ]);
  });

  it('quantises pose targets to 1e-4 rad', () => {
    expect(quantiseTarget((-60 * Math.PI) / 180)).toBe(-1.0472);
    expect(quantiseTarget(-0)).toBe(0);
    expect(Object.is(quantiseTarget(-0.00001), 0)).toBe(true);
  });

  it('quotes markup as text and never keeps it', () => {
    const { state, warnings } = decodeHash(
      `#a=${encodeURIComponent('<img src=x onerror=alert(1)>')}:1&${encodeURIComponent('<b>')}=1`,
      muscles,
    );
    expect(state).toEqual(DEFAULT_STATE);
    expect(warnings.join('\n')).toContain('"<img src=x onerror=alert(1)>"');
  });

  it('survives malformed escapes and over-long links', () => {
    const bad = decodeHash('#a=sar_r:%E0%A4%A&pelvis=free', muscles);
    expect(bad.state.pelvis).toBe('free');
    expect(bad.warnings).toHaveLength(1);
    const long = decodeHash(`#pelvis=free&${'x'.repeat(MAX_HASH_LENGTH)}`, muscles);
    expect(long.state.pelvis).toBe('free');
    expect(long.warnings[0]).toContain(String(MAX_HASH_LENGTH));
  });

  it('never throws, and whatever it keeps is valid', () => {
    const pieces = fc.oneof(
      fc.string(),
      fc.constantFrom(
        'a=',
        'sar_r:',
        ':',
        ',',
        '&',
        '=',
        '%',
        '%3C',
        'pelvis=',
        'steps=',
        'cam=',
        'target=',
        'knee_angle_r:',
        'pelvis=free',
        'feet=',
        'subtalar',
        '0.5',
        '1e3',
        '-1',
      ),
      fc.constantFrom(...muscles),
    );
    fc.assert(
      fc.property(fc.array(pieces, { maxLength: 30 }), (parts) => {
        const { state, warnings } = decodeHash(parts.join(''), muscles, coordinates);
        for (const [name, e] of Object.entries(state.excitations)) {
          // With a model its muscles' names are not known here: any name.
          if (state.model === null) expect(muscles).toContain(name);
          expect(e).toBeGreaterThan(0);
          expect(e).toBeLessThanOrEqual(1);
        }
        expect(PELVIS_MODES).toContain(state.pelvis);
        expect(PRESETS).toContain(state.preset);
        expect(MUSCLE_MODELS).toContain(state.muscleModel);
        expect(FEET).toContain(state.feet);
        for (const w of warnings) expect(typeof w).toBe('string');
        // Re-encoding what was kept reads back to the same state with nothing to warn about.
        for (const [name, q] of Object.entries(state.targets ?? {})) {
          const c = coordinates.find((x) => x.name === name)!;
          expect(q).toBeGreaterThanOrEqual(c.range[0]);
          expect(q).toBeLessThanOrEqual(c.range[1]);
        }
        if (state.targets !== null) expect(state.pelvis).toBe('fixed');
        const again = decodeHash(encodeHash(state, muscles), muscles, coordinates);
        expect(again.warnings).toEqual([]);
      }),
    );
  });

  it('names every excitation it drops or clamps, and keeps every good one as given', () => {
    const known = fc.constantFrom(...muscles);
    const unknown = fc.stringMatching(/^[a-z_]{1,8}$/).filter((n) => !muscles.includes(n));
    const value = fc.oneof(
      fc.integer({ min: 1, max: 1000 }).map((k) => ({ kind: 'good' as const, text: String(k / 1000) })),
      fc.integer({ min: 1001, max: 100_000 }).map((k) => ({ kind: 'high' as const, text: String(k / 1000) })),
      fc.integer({ min: 1, max: 1000 }).map((k) => ({ kind: 'negative' as const, text: String(-k / 1000) })),
      fc.constantFrom('', 'abc', '0x1', '1..2', 'NaN').map((text) => ({ kind: 'nan' as const, text })),
    );
    const entry = fc.record({ name: fc.oneof(known, unknown), value });
    fc.assert(
      fc.property(fc.uniqueArray(entry, { selector: (e) => e.name, maxLength: 12 }), (entries) => {
        const hash = `#a=${entries.map((e) => `${e.name}:${e.value.text}`).join(',')}`;
        const { state, warnings } = decodeHash(hash, muscles, coordinates);
        const about = (name: string) => warnings.some((w) => w.startsWith(`${name}: `));
        const kept: Record<string, number> = {};
        for (const { name, value: v } of entries) {
          if (!muscles.includes(name)) {
            expect(warnings).toContain(`unknown muscle "${name}" ignored`);
          } else if (v.kind === 'good') {
            kept[name] = Number(v.text);
            expect(about(name)).toBe(false);
          } else {
            if (v.kind === 'high') kept[name] = 1;
            expect(about(name), `${name}:${v.text}`).toBe(true);
          }
        }
        expect(state.excitations).toEqual(kept);
        expect(warnings.length).toBe(
          entries.filter((e) => !muscles.includes(e.name) || e.value.kind !== 'good').length,
        );
      }),
    );
  });

  it('quantises panel excitations to short, exact decimals', () => {
    expect(quantiseExcitation(0.35000000000000003)).toBe(0.35);
    expect(quantiseExcitation(-1)).toBe(0);
    expect(quantiseExcitation(7)).toBe(1);
    expect(quantiseExcitation(Number.NaN)).toBe(0);
    fc.assert(
      fc.property(fc.double({ min: -1, max: 2, noNaN: true }), (v) => {
        const q = quantiseExcitation(v);
        expect(q).toBeGreaterThanOrEqual(0);
        expect(q).toBeLessThanOrEqual(1);
        expect(Math.abs(q - Math.min(1, Math.max(0, v)))).toBeLessThanOrEqual(0.0005 + 1e-12);
        expect(String(q)).toMatch(/^(0|1|0\.\d{1,3})$/);
      }),
    );
  });
});
