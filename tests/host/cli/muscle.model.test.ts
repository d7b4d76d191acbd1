// `muscle --model PATH --states FILE`: every state computed with the class and properties the model file gives its
// muscle; against OpenSim 4.6's Millard, De Groote and Schutte fixtures through the command line, and bad files refused in
// one line naming the muscle and the property.
import { mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { replaceMusclesWithDeGroote } from '../../../src/model/muscle/degroote/convert.ts';
import { AXIS_NAMES } from '../../../src/model/schema.ts';
import { cli } from '../../helpers/cli.ts';
import { loadFixtureModel, loadRepoMillardModel, loadRepoModel } from '../../helpers/model.ts';
import { deGrooteFixture } from '../../opensim/degrooteFixture.ts';
import { millardFixture } from '../../opensim/millardFixture.ts';

const schutteFixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../../fixtures/opensim/schutte.json', import.meta.url)), 'utf8'),
) as {
  states: (Out & {
    model: string;
    group: string;
    muscle: string;
    activation: number;
    fiber_length: number;
    mtu_length: number;
  })[];
};

const MILLARD_FILE = fileURLToPath(new URL('../../../public/muscles-millard.json', import.meta.url));
const dir = mkdtempSync(join(tmpdir(), 'musclepose-cli-'));

interface Out {
  fiber_velocity: number;
  tendon_force: number;
  active_fiber_force: number;
  passive_fiber_force: number;
  pennation_angle: number;
}
type Want = { [K in keyof Out]?: number };

/** Worst errors of the CLI's outputs against OpenSim's: velocity / max(v_max L_opt, |v|), forces / F_max. */
function worst(
  out: Out[],
  want: Want[],
  muscles: {
    name: string;
    maxIsometricForce: number;
    optimalFiberLength: number;
    maxContractionVelocity: number;
  }[],
  names: string[],
) {
  const byName = new Map(muscles.map((m) => [m.name, m]));
  const w = { v: 0, f: 0, phi: 0 };
  out.forEach((got, i) => {
    const m = byName.get(names[i]!)!;
    const r = want[i]!;
    w.v = Math.max(
      w.v,
      Math.abs(got.fiber_velocity - r.fiber_velocity!) /
        Math.max(m.maxContractionVelocity * m.optimalFiberLength, Math.abs(r.fiber_velocity!)),
    );
    for (const k of ['tendon_force', 'active_fiber_force', 'passive_fiber_force'] as const) {
      w.f = Math.max(w.f, Math.abs(got[k] - r[k]!) / m.maxIsometricForce);
    }
    w.phi = Math.max(w.phi, Math.abs(got.pennation_angle - r.pennation_angle!));
  });
  return w;
}

describe('sim CLI: muscle --model', () => {
  it('Millard (public/muscles-millard.json) reproduces OpenSim 4.6 at every fixture state', async () => {
    const states = millardFixture.states.map(({ muscle, activation, fiber_length, mtu_length }) => ({
      muscle,
      activation,
      fiber_length,
      mtu_length,
    }));
    const r = await cli('muscle', '--model', MILLARD_FILE, '--states', JSON.stringify(states));
    expect(r.code, r.stderr).toBe(0);
    const out = JSON.parse(r.stdout) as Out[];
    expect(out).toHaveLength(states.length);
    const w = worst(
      out,
      millardFixture.results,
      loadRepoMillardModel().muscles,
      states.map((s) => s.muscle),
    );
    // The issue's bounds are 1% and 0.5%; reached: 9e-13 (velocity), 2.4e-13 F_max, 1e-16 rad.
    expect(w.v).toBeLessThan(1e-11);
    expect(w.f).toBeLessThan(1e-11);
    expect(w.phi).toBeLessThan(1e-14);
  });

  it("De Groote (the Thelen model converted) reproduces OpenSim 4.6's explicit states from their fiber lengths", async () => {
    const file = join(dir, 'degroote.json');
    writeFileSync(file, JSON.stringify(replaceMusclesWithDeGroote(loadRepoModel())));
    const picked = deGrooteFixture.states
      .map((s, i) => ({ s, r: deGrooteFixture.results[i]!, g: deGrooteFixture.groups[i]! }))
      .filter((x) => x.g !== 'implicit');
    const states = picked.map(({ s, r }) => ({
      muscle: s.muscle,
      activation: s.activation,
      fiber_length: r.fiber_length!,
      mtu_length: s.mtu_length,
    }));
    const r = await cli('muscle', '--model', file, '--states', JSON.stringify(states));
    expect(r.code, r.stderr).toBe(0);
    const out = JSON.parse(r.stdout) as Out[];
    const w = worst(
      out,
      picked.map((x) => x.r) as Want[],
      loadRepoModel().muscles,
      states.map((s) => s.muscle),
    );
    // The tendon force recomputed from the fiber length (the CLI's input) rather than taken from OpenSim's state:
    // the velocity through the sinh amplifies that round trip (reached 1.2e-10 of the scale; forces 8e-14 F_max).
    expect(w.v).toBeLessThan(1e-9);
    expect(w.f).toBeLessThan(1e-12);
  });

  it('Schutte1993Muscle_Deprecated (BothLegs, futureTaskSpace) reproduces OpenSim 4.6 at its fixture states', async () => {
    // The CLI's MTU speed is 0, which only the fibers at 90 deg pennation read (at_width): those are left out, and
    // so are the unpennated fibers computeIsometricForce left at length 0 (an MTU shorter than the slack tendon),
    // which the CLI refuses.
    for (const model of ['BothLegs', 'futureTaskSpace']) {
      const picked = schutteFixture.states.filter(
        (s) => s.model === model && s.group !== 'at_width' && s.fiber_length > 0,
      );
      expect(picked.length).toBeGreaterThan(100);
      const states = picked.map(({ muscle, activation, fiber_length, mtu_length }) => ({
        muscle,
        activation,
        fiber_length,
        mtu_length,
      }));
      const file = fileURLToPath(new URL(`../../fixtures/opensim/models/${model}.json`, import.meta.url));
      const r = await cli('muscle', '--model', file, '--states', JSON.stringify(states));
      expect(r.code, r.stderr).toBe(0);
      expect(r.stderr).toBe('');
      const out = JSON.parse(r.stdout) as Out[];
      expect(out).toHaveLength(states.length);
      const w = worst(
        out,
        picked,
        loadFixtureModel(model).muscles,
        states.map((s) => s.muscle),
      );
      // As tests/opensim/schutte.test.ts: 1.6e-15 (velocity), 1.2e-14 F_max, 2.2e-16 rad.
      expect(w.v).toBeLessThan(1e-14);
      expect(w.f).toBeLessThan(5e-14);
      expect(w.phi).toBeLessThan(1e-15);
    }
  });

  it('the Thelen model file computes as --params opensim does', async () => {
    const states = JSON.stringify([
      { muscle: 'vas_int_r', activation: 0.4, fiber_length: 0.09, mtu_length: 0.23 },
    ]);
    const a = await cli(
      'muscle',
      '--model',
      fileURLToPath(new URL('../../../public/muscles.json', import.meta.url)),
      '--states',
      states,
    );
    const b = await cli('muscle', '--params', 'opensim', '--states', states);
    expect(a.stdout).toBe(b.stdout);
  });

  const tiny = (muscle: string) => `<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="40000"><Model name="Tiny"><gravity>0 -9.80665 0</gravity><credits>x</credits>
  <BodySet><objects><Body name="pelvis"><mass>1</mass><mass_center>0 0 0</mass_center><inertia>1 1 1 0 0 0</inertia></Body></objects></BodySet>
  <JointSet><objects><CustomJoint name="ground_pelvis"><socket_parent_frame>ground_offset</socket_parent_frame><socket_child_frame>pelvis_offset</socket_child_frame>
    <coordinates><Coordinate name="pelvis_tilt"><default_value>0</default_value><range>-1 1</range><clamped>false</clamped><locked>false</locked></Coordinate></coordinates>
    <frames><PhysicalOffsetFrame name="ground_offset"><socket_parent>/ground</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame>
      <PhysicalOffsetFrame name="pelvis_offset"><socket_parent>/bodyset/pelvis</socket_parent><translation>0 0 0</translation><orientation>0 0 0</orientation></PhysicalOffsetFrame></frames>
    <SpatialTransform>${AXIS_NAMES.map(
      (n, i) =>
        `<TransformAxis name="${n}"><coordinates>${i === 0 ? 'pelvis_tilt' : ''}</coordinates><axis>0 0 1</axis>${i === 0 ? '<LinearFunction><coefficients>1 0</coefficients></LinearFunction>' : '<Constant><value>0</value></Constant>'}</TransformAxis>`,
    ).join('')}</SpatialTransform>
  </CustomJoint></objects></JointSet>
  <ForceSet><objects>${muscle}</objects></ForceSet>
</Model></OpenSimDocument>`;
  const path = `<GeometryPath><PathPointSet><objects>
  <PathPoint name="P1"><socket_parent_frame>/bodyset/pelvis</socket_parent_frame><location>0 0 0</location></PathPoint>
  <PathPoint name="P2"><socket_parent_frame>/bodyset/pelvis</socket_parent_frame><location>0 -0.3 0</location></PathPoint>
  </objects></PathPointSet></GeometryPath>`;

  it.each([
    [
      'an unknown muscle class',
      `<Delp1990Muscle_Deprecated name="vas_r">${path}</Delp1990Muscle_Deprecated>`,
      /^error: --model .*bad\.osim: .*Delp1990Muscle_Deprecated\[vas_r\]: Delp1990Muscle_Deprecated 'vas_r' is not supported\n$/,
    ],
    [
      'a missing property',
      `<Millard2012EquilibriumMuscle name="sar_r">${path}<max_isometric_force>156</max_isometric_force><optimal_fiber_length>0.52</optimal_fiber_length></Millard2012EquilibriumMuscle>`,
      /^error: --model .*bad\.osim: .*Millard2012EquilibriumMuscle\[sar_r\]: missing <tendon_slack_length>\n$/,
    ],
  ])(
    'refuses an .osim with %s in one line naming the muscle and the property',
    async (_what, muscle, line) => {
      const file = join(dir, 'bad.osim');
      writeFileSync(file, tiny(muscle));
      const r = await cli('muscle', '--model', file, '--states', '[]');
      expect(r.code).toBe(2);
      expect(r.stdout).toBe('');
      expect(r.stderr).toMatch(line);
    },
  );

  it('refuses --params or --rules with --model, a missing file, and a fiber narrower than its width', async () => {
    const one = JSON.stringify([
      { muscle: 'soleus_r', activation: 0.5, fiber_length: 0.001, mtu_length: 0.3 },
    ]);
    for (const [args, reason] of [
      [['--model', MILLARD_FILE, '--params', 'seed', '--states', '[]'], '--params is for the project'],
      [['--model', join(dir, 'none.osim'), '--states', '[]'], "--model: cannot read '"],
      [['--states', '[]'], 'missing required flag --params (or --model PATH.osim)'],
    ] as const) {
      const r = await cli('muscle', ...args);
      expect(r.code).toBe(2);
      expect(r.stderr).toContain(reason);
      expect(r.stderr.trim().split('\n')).toHaveLength(1);
    }
    const file = join(dir, 'degroote.json');
    writeFileSync(file, JSON.stringify(replaceMusclesWithDeGroote(loadRepoModel())));
    const r = await cli('muscle', '--model', file, '--states', one);
    expect(r.code).toBe(2);
    expect(r.stderr).toContain(
      "--states[0].fiber_length 0.001 m is shorter than soleus_r's fixed fiber width",
    );
  });

  it('says on stderr which states it computed at a bound', async () => {
    const states = JSON.stringify([
      { muscle: 'sar_r', activation: 0.001, fiber_length: 0.5, mtu_length: 0.6 },
      { muscle: 'sar_r', activation: 0.5, fiber_length: 0.001, mtu_length: 0.6 },
    ]);
    const r = await cli('muscle', '--model', MILLARD_FILE, '--states', states);
    expect(r.code).toBe(0);
    expect(r.stderr).toContain(
      "warning: --states[0].activation 0.001 is outside sar_r's activation range: computed at 0.01",
    );
    expect(r.stderr).toContain(
      "warning: --states[1].fiber_length 0.001 m is below sar_r's minimum fiber length",
    );
    const file = join(dir, 'degroote.json');
    writeFileSync(file, JSON.stringify(replaceMusclesWithDeGroote(loadRepoModel())));
    const slack = await cli(
      'muscle',
      '--model',
      file,
      '--states',
      JSON.stringify([{ muscle: 'sar_r', activation: 0.5, fiber_length: 0.4, mtu_length: 0.4 }]),
    );
    expect(slack.code).toBe(0);
    expect(slack.stderr).toContain("sar_r's tendon is slack at fiber_length 0.4 m");
  });
});
