import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { ModelError, parseAnyModel, parseModel } from '../../src/model/load.ts';
import { MuscleGroups } from '../../src/model/schema.ts';
import { loadRepoModel } from '../helpers/model.ts';

// biome-ignore lint/suspicious/noExplicitAny: the bad-input tests reach into the JSON to break it anywhere.
type Json = any;

const model = loadRepoModel();
const muscle = (name: string) => model.muscles.find((m) => m.name === name)!;
const points = model.muscles.flatMap((m) => m.path);

describe('public/muscles.json (gait2392)', () => {
  it('has the counts of the .osim', () => {
    expect(model.source).toEqual({ file: 'gait2392_thelen2003muscle.osim', modelName: '3DGaitModel2392' });
    expect(model.bodies).toHaveLength(12);
    expect(model.joints).toHaveLength(12);
    expect(model.coordinates).toHaveLength(23);
    expect(model.muscles).toHaveLength(92);
    const trunk = model.muscles.filter((m) => /^(ercspn|intobl|extobl)_/.test(m.name));
    const legs = model.muscles.filter((m) => !trunk.includes(m));
    expect(trunk.map((m) => m.name).sort()).toEqual(
      ['ercspn_l', 'ercspn_r', 'extobl_l', 'extobl_r', 'intobl_l', 'intobl_r'].sort(),
    );
    expect(legs).toHaveLength(86);
    expect(legs.filter((m) => m.side === 'r')).toHaveLength(43);
    expect(legs.filter((m) => m.side === 'l')).toHaveLength(43);
    expect(points).toHaveLength(322);
    expect(points.filter((p) => p.type === 'fixed')).toHaveLength(288);
    expect(points.filter((p) => p.type === 'conditional')).toHaveLength(26);
    expect(points.filter((p) => p.type === 'moving').map((p) => p.name)).toEqual([
      'rect_fem_r-P3',
      'vas_med_r-P5',
      'vas_int_r-P4',
      'vas_lat_r-P5',
      'rect_fem_l-P3',
      'vas_med_l-P5',
      'vas_int_l-P4',
      'vas_lat_l-P5',
    ]);
  });

  it('carries the credits and the CC BY 3.0 license', () => {
    expect(model.credits).toMatch(/^Delp S\.L\., Loan J\.P\./);
    expect(model.credits).toContain('Creative Commons (CCBY 3.0)');
    expect(model.publications).toContain('Delp, S.L., Loan, J.P., Hoy, M.G., Zajac, F.E.');
    expect(model.license).toBe('CC BY 3.0 (http://creativecommons.org/licenses/by/3.0/)');
  });

  it('has the values of the .osim, exactly', () => {
    expect(model.gravity).toEqual([0, -9.80665, 0]);
    const body = (n: string) => model.bodies.find((b) => b.name === n)!;
    expect(body('torso').mass).toBe(34.2366);
    expect(body('pelvis')).toEqual({
      name: 'pelvis',
      mass: 11.777,
      massCenter: [-0.0707, 0, 0],
      inertia: [0.1028, 0.0871, 0.0579, 0, 0, 0],
    });
    expect(model.bodies.reduce((s, b) => s + b.mass, 0)).toBeCloseTo(75.1646, 10);
    const g = muscle('glut_med1_r');
    expect([
      g.maxIsometricForce,
      g.optimalFiberLength,
      g.tendonSlackLength,
      g.pennationAngleAtOptimal,
    ]).toEqual([819, 0.0535, 0.078, 0.13962634]);
    expect(g.path).toEqual([
      { type: 'fixed', name: 'glut_med1_r-P1', body: 'pelvis', location: [-0.0408, 0.0304, 0.1209] },
      { type: 'fixed', name: 'glut_med1_r-P2', body: 'femur_r', location: [-0.0218, -0.0117, 0.0555] },
    ]);
    const knee = model.joints.find((j) => j.name === 'knee_r')!;
    expect([knee.parent, knee.child]).toEqual(['femur_r', 'tibia_r']);
    expect(knee.spatialTransform[3]).toEqual({
      name: 'translation1',
      axis: [1, 0, 0],
      coordinates: ['knee_angle_r'],
      function: {
        type: 'simmSpline',
        x: [
          -2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178,
          1.52146, 2.0944,
        ],
        y: [
          -0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574,
          -0.005435, -0.00525,
        ],
      },
    });
    expect(knee.spatialTransform[4]!.function).toEqual({
      type: 'simmSpline',
      x: [-2.0944, -1.22173, -0.523599, -0.349066, -0.174533, 0.159149, 2.0944],
      y: [-0.4226, -0.4082, -0.399, -0.3976, -0.3966, -0.395264, -0.396],
    });
    const kneeAngle = model.coordinates.find((c) => c.name === 'knee_angle_r')!;
    expect(kneeAngle).toEqual({
      name: 'knee_angle_r',
      joint: 'knee_r',
      motionType: 'rotational',
      defaultValue: 0,
      range: [-2.0943951, 0.17453293],
      clamped: false,
      locked: false,
    });
    const semimemP2 = muscle('semimem_r').path[1]!;
    expect(semimemP2).toEqual({
      type: 'conditional',
      name: 'semimem_r-P2',
      body: 'tibia_r',
      location: [-0.0348, -0.03519, -0.01891],
      coordinate: 'knee_angle_r',
      range: [-0.558505, 0.174533],
    });
  });

  it('makes pelvis_tx/ty/tz translational and every other coordinate rotational', () => {
    const translational = model.coordinates
      .filter((c) => c.motionType === 'translational')
      .map((c) => c.name);
    expect(translational).toEqual(['pelvis_tx', 'pelvis_ty', 'pelvis_tz']);
  });

  it('uses OpenSim 4.6 defaults for the properties the .osim leaves out', () => {
    for (const m of model.muscles) {
      expect(m.fvLinearExtrapThreshold).toBe(0.95); // OpenSim 4.6 Thelen2003Muscle default
      expect(m.maximumPennationAngle).toBe(Math.acos(0.1)); // OpenSim 4.6 Thelen2003Muscle default
      expect(m.minimumActivation).toBe(0.01); // OpenSim 4.6 Thelen2003Muscle default
    }
  });

  it('gives every muscle a label, a side from its name and its groups, primary first', () => {
    for (const m of model.muscles) {
      expect(m.label).toMatch(/^[A-Z][a-z]+( [a-z0-9]+)* \((R|L)\)$/);
      expect(m.label.endsWith(`(${m.side.toUpperCase()})`)).toBe(true);
      expect(m.name.endsWith(`_${m.side}`)).toBe(true);
      expect(m.groups.length).toBeGreaterThan(0);
      expect(new Set(m.groups).size).toBe(m.groups.length);
      for (const g of m.groups) expect(MuscleGroups).toContain(g);
    }
    expect(new Set(model.muscles.map((m) => m.label.replace(/ \([RL]\)$/, ''))).size).toBe(46);
    expect(muscle('sar_r').label).toBe('Sartorius (R)');
    expect(muscle('bifemlh_l').label).toBe('Biceps femoris long head (L)');
    expect(muscle('med_gas_r').label).toBe('Gastrocnemius medial head (R)');
    expect(muscle('glut_med1_r').groups).toEqual(['hip_abductor', 'hip_flexor', 'hip_internal_rotator']);
    expect(muscle('sar_r').groups).toEqual(['hip_flexor', 'hip_abductor', 'knee_flexor']);
    expect(muscle('semimem_r').groups).toEqual(['knee_flexor', 'hip_extensor', 'hip_adductor']);
    expect(muscle('vas_lat_l').groups).toEqual(['knee_extensor']);
    expect(muscle('ercspn_r').groups).toEqual(['back_extensor', 'back_lateral_bender', 'back_rotator']);
    expect(muscle('extobl_l').groups).toEqual(['back_flexor', 'back_rotator', 'back_lateral_bender']);
    // Left and right muscles are filed alike.
    for (const m of model.muscles.filter((x) => x.side === 'r')) {
      expect(muscle(m.name.replace(/_r$/, '_l')).groups[0]).toBe(m.groups[0]);
    }
  });
});

describe('parseModel on bad input', () => {
  const copy = () => structuredClone(model) as Json;
  const rejects = (json: unknown): ModelError => {
    try {
      parseModel(json);
    } catch (e) {
      expect(e).toBeInstanceOf(ModelError);
      return e as ModelError;
    }
    throw new Error('parseModel accepted a bad model');
  };
  const sarAt = model.muscles.findIndex((m) => m.name === 'sar_r');

  it('names the field and the muscle of a negative optimal fiber length', () => {
    const bad = copy();
    bad.muscles[sarAt].optimalFiberLength = -1;
    expect(rejects(bad).message).toContain(
      `muscles[${sarAt}] (sar_r).optimalFiberLength: Invalid value: Expected >0 but received -1`,
    );
  });

  it('names a missing field', () => {
    const bad = copy();
    delete bad.muscles[sarAt].tendonSlackLength;
    expect(rejects(bad).message).toMatch(
      new RegExp(`muscles\\[${sarAt}\\] \\(sar_r\\)\\.tendonSlackLength: `),
    );
  });

  it("names a body constraint's unknown body", () => {
    const bad = copy();
    bad.bodyConstraints = [
      { kind: 'point', name: 'toe', body1: 'toes_x', point1: [0, 0, 0], body2: 'ground', point2: [0, 0, 0] },
    ];
    let message = '';
    try {
      parseAnyModel(bad);
    } catch (e) {
      message = (e as Error).message;
    }
    expect(message).toContain('bodyConstraints[0] (toe).body1: unknown body "toes_x"');
  });

  it('names a path point on an unknown body', () => {
    const bad = copy();
    bad.muscles[sarAt].path[1].body = 'tibia_x';
    expect(rejects(bad).message).toContain(
      `muscles[${sarAt}] (sar_r).path[1] (sar_r-P2).body: unknown body "tibia_x"`,
    );
  });

  it('names a spline whose x and y lengths differ, in a joint and in a moving point', () => {
    const bad = copy();
    const kneeAt = model.joints.findIndex((j) => j.name === 'knee_r');
    bad.joints[kneeAt].spatialTransform[3].function.y.pop();
    expect(rejects(bad).message).toContain(
      `joints[${kneeAt}] (knee_r).spatialTransform[3] (translation1).function.y: spline has 12 x values but 11 y values`,
    );
    const bad2 = copy();
    const vasAt = model.muscles.findIndex((m) => m.name === 'vas_int_r');
    bad2.muscles[vasAt].path[3].y.function.y.push(0.1);
    expect(rejects(bad2).message).toContain(
      `muscles[${vasAt}] (vas_int_r).path[3] (vas_int_r-P4).y.function.y: spline has 17 x values but 18 y values`,
    );
  });

  it('checks the cross references: coordinates, joints, bodies, names', () => {
    const cases: [(m: Json) => void, string][] = [
      [(m) => (m.muscles[0].path[0].body = 'ground'), ''],
      [
        (m) => (m.muscles[sarAt].name = 'glut_med1_r'),
        `muscles[${sarAt}] (glut_med1_r).name: duplicate name`,
      ],
      [(m) => (m.joints[2].parent = 'femur'), 'joints[2] (knee_r).parent: unknown body "femur"'],
      [
        (m) => (m.joints[2].child = 'femur_r'),
        'joints[2] (knee_r).child: body "femur_r" is already the child',
      ],
      [(m) => (m.joints[2].spatialTransform[0].coordinates = ['knee']), 'unknown coordinate "knee"'],
      [
        (m) => (m.joints[2].spatialTransform[0].coordinates = []),
        'a linear axis needs exactly one coordinate',
      ],
      [(m) => (m.coordinates[9].joint = 'knee'), 'coordinates[9] (knee_angle_r).joint: unknown joint "knee"'],
      [
        (m) => (m.muscles[6].path[1].coordinate = 'knee'),
        '(semimem_r-P2).coordinate: unknown coordinate "knee"',
      ],
      [
        (m) => (m.muscles[29].path[3].z.coordinate = 'knee'),
        '(vas_int_r-P4).z.coordinate: unknown coordinate "knee"',
      ],
      [(m) => m.bodies.push({ ...m.bodies[0], name: 'loose' }), 'bodies[12] (loose): no joint has this body'],
      [
        (m) => {
          // pelvis -> femur_r and femur_r -> pelvis: a loop that never reaches ground.
          m.joints[0].parent = 'femur_r';
        },
        'bodies[0] (pelvis): its joint chain does not reach ground',
      ],
    ];
    expect(model.muscles[6]!.name).toBe('semimem_r');
    expect(model.muscles[29]!.name).toBe('vas_int_r');
    expect(model.joints[2]!.name).toBe('knee_r');
    for (const [mutate, message] of cases) {
      const bad = copy();
      mutate(bad);
      if (message === '') expect(parseModel(bad).muscles[0]!.path[0]!.body).toBe('ground');
      else expect(rejects(bad).message).toContain(message);
    }
  });

  it('lists at most 5 issues and counts the rest', () => {
    const bad = copy();
    for (const m of bad.muscles) m.af = 0;
    const e = rejects(bad);
    expect(e.issues).toHaveLength(92);
    expect(e.message.split('\n')).toHaveLength(6); // the first issue shares the heading's line
    expect(e.message).toContain('... and 87 more');
  });

  it('throws only ModelError, never a TypeError, whatever field is broken', () => {
    const broken = [undefined, null, -1, 0, Number.NaN, 'x', [], {}, true];
    const json = JSON.parse(JSON.stringify(model));
    // Every path to a value in the model, so a random one can be broken.
    const paths: (string | number)[][] = [];
    const walk = (v: unknown, p: (string | number)[]) => {
      paths.push(p);
      if (Array.isArray(v)) {
        for (const [i, x] of v.entries()) walk(x, [...p, i]);
      } else if (v && typeof v === 'object') for (const [k, x] of Object.entries(v)) walk(x, [...p, k]);
    };
    walk(json, []);
    fc.assert(
      fc.property(fc.integer({ min: 0, max: paths.length - 1 }), fc.constantFrom(...broken), (pi, value) => {
        const p = paths[pi]!;
        const bad = structuredClone(json);
        if (p.length === 0) return expectOnlyModelError(value);
        let at = bad;
        for (const k of p.slice(0, -1)) at = at[k];
        at[p[p.length - 1]!] = value;
        expectOnlyModelError(bad);
      }),
      { seed: 2392, numRuns: 300 },
    );
  });
});

function expectOnlyModelError(json: unknown): void {
  try {
    parseModel(json);
  } catch (e) {
    if (!(e instanceof ModelError)) throw e;
  }
}
