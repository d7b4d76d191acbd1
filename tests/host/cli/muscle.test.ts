import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { cli } from '../../helpers/cli.ts';
import { loadRepoModel } from '../../helpers/model.ts';

interface Fixture {
  states: { muscle: string; activation: number; fiber_length: number; mtu_length: number }[];
  results: { fiber_velocity: number; tendon_force: number; pennation_angle: number }[];
}
const fixture = JSON.parse(
  readFileSync(new URL('../../fixtures/opensim/thelen.json', import.meta.url), 'utf8'),
) as Fixture;

describe('sim CLI: muscle', () => {
  it('reproduces OpenSim 4.6 at every fixture state through the command line (opensim preset, plain rules)', async () => {
    const states = fixture.states.map(({ muscle, activation, fiber_length, mtu_length }) => ({
      muscle,
      activation,
      fiber_length,
      mtu_length,
    }));
    const r = await cli(
      'muscle',
      '--states',
      JSON.stringify(states),
      '--params',
      'opensim',
      '--rules',
      'opensim',
    );
    expect(r.code, r.stderr).toBe(0);
    const out = JSON.parse(r.stdout) as Fixture['results'];
    const model = loadRepoModel();
    const byName = new Map(model.muscles.map((m) => [m.name, m]));
    let worstV = 0;
    let worstF = 0;
    out.forEach((got, i) => {
      const want = fixture.results[i]!;
      const m = byName.get(states[i]!.muscle)!;
      const vScale = Math.max(m.maxContractionVelocity * m.optimalFiberLength, Math.abs(want.fiber_velocity));
      worstV = Math.max(worstV, Math.abs(got.fiber_velocity - want.fiber_velocity) / vScale);
      worstF = Math.max(worstF, Math.abs(got.tendon_force - want.tendon_force) / m.maxIsometricForce);
      expect(got.pennation_angle).toBeCloseTo(want.pennation_angle, 9);
    });
    expect(out).toHaveLength(fixture.states.length);
    expect(worstV, 'fiber velocity error / max(v_max L_opt, |v_OpenSim|)').toBeLessThan(0.01);
    expect(worstF, 'tendon force error / F_max').toBeLessThan(0.005);
  });

  it('without --rules, applies the rules the Simulation runs with the same preset', async () => {
    // An MTU beyond 150% of its rest length: section 4.1 says no force, plain Thelen2003Muscle pulls.
    const states = '[{"muscle": "soleus_r", "activation": 0.5, "fiber_length": 0.05, "mtu_length": 0.5}]';
    const force = async (...flags: string[]) => {
      const r = await cli('muscle', '--states', states, ...flags);
      expect(r.code, r.stderr).toBe(0);
      return (JSON.parse(r.stdout) as { tendon_force: number }[])[0]!.tendon_force;
    };
    expect(await force('--params', 'seed')).toBe(await force('--params', 'seed', '--rules', 'simulation'));
    expect(await force('--params', 'seed')).toBe(0);
    const opensim = await force('--params', 'opensim');
    expect(opensim).toBe(await force('--params', 'opensim', '--rules', 'opensim'));
    expect(opensim).toBeGreaterThan(0);
  });

  it('prints the five OpenSim quantities per state in SI units', async () => {
    const r = await cli(
      'muscle',
      '--states',
      '[{"muscle": "soleus_r", "activation": 0.5, "fiber_length": 0.05, "mtu_length": 0.31}]',
      '--params',
      'seed',
    );
    expect(r.code, r.stderr).toBe(0);
    const [s] = JSON.parse(r.stdout) as Record<string, number>[];
    expect(Object.keys(s!).sort()).toEqual([
      'active_fiber_force',
      'fiber_velocity',
      'passive_fiber_force',
      'pennation_angle',
      'tendon_force',
    ]);
    expect(s!.pennation_angle).toBe(0); // the seed preset has no pennation
    expect(s!.tendon_force).toBeGreaterThan(0);
  });

  it.each([
    [['--params', 'seed'], 'missing required flag --states'],
    [['--states', '[]', '--params', 'bogus'], '--params must be one of seed|opensim'],
    [
      [
        '--states',
        '[{"muscle": "nope", "activation": 0.5, "fiber_length": 0.1, "mtu_length": 0.3}]',
        '--params',
        'seed',
      ],
      'unknown muscle',
    ],
    [
      [
        '--states',
        '[{"muscle": "sar_r", "activation": 2, "fiber_length": 0.1, "mtu_length": 0.3}]',
        '--params',
        'seed',
      ],
      'activation must be',
    ],
    [
      [
        '--states',
        '[{"muscle": "sar_r", "activation": 1, "fiber_length": -1, "mtu_length": 0.3}]',
        '--params',
        'seed',
      ],
      'fiber_length must be',
    ],
    [
      ['--states', '[{"muscle": "sar_r", "activation": 1, "fiber_length": 0.1}]', '--params', 'seed'],
      'mtu_length must be',
    ],
    [
      [
        '--states',
        '[{"muscle": "sar_r", "activation": 1, "fiber_length": 0.1, "mtu_length": 0.5, "x": 1}]',
        '--params',
        'seed',
      ],
      "unknown field 'x'",
    ],
    [
      ['--states', `[${'0,'.repeat(1_000_000)}0]`, '--params', 'seed'],
      'error: --states has 1000001 states; the limit is 1000000 states (about 160 MB of JSON)',
    ],
  ])('rejects %j with a one-line reason', async (args, reason) => {
    const r = await cli('muscle', ...args);
    expect(r.code).toBe(2);
    expect(r.stdout).toBe('');
    expect(r.stderr).toContain(reason);
    expect(r.stderr.trim().split('\n')).toHaveLength(1);
  });

  it('says on stderr which states it computed at the minimum activation or fiber length, stdout clean', async () => {
    const states = [
      { muscle: 'soleus_r', activation: 0, fiber_length: 0.05, mtu_length: 0.31 },
      { muscle: 'soleus_r', activation: 0.5, fiber_length: 0.01, mtu_length: 0.31 },
      { muscle: 'soleus_r', activation: 0.5, fiber_length: 0.05, mtu_length: 0.31 },
    ];
    const r = await cli('muscle', '--states', JSON.stringify(states), '--params', 'seed');
    expect(r.code).toBe(0);
    expect(r.stderr).toBe(
      [
        "warning: --states[0].activation 0 is below soleus_r's minimum activation 0.01: computed at 0.01",
        "warning: --states[1].fiber_length 0.01 m is below soleus_r's minimum fiber length 0.025 m (simulation rules): computed at 0.025 m",
        '',
      ].join('\n'),
    );
    const out = JSON.parse(r.stdout) as { tendon_force: number }[];
    expect(out).toHaveLength(3);
    // Computed at the bound: the same as asking for the bound.
    const atBound = await cli(
      'muscle',
      '--states',
      JSON.stringify([{ ...states[0], activation: 0.01 }]),
      '--params',
      'seed',
    );
    expect(atBound.stderr).toBe('');
    expect(JSON.parse(atBound.stdout)).toEqual([out[0]]);
  });

  it('lists the first 20 warnings and counts the rest on one line', async () => {
    const states = Array.from({ length: 25 }, () => ({
      muscle: 'sar_r',
      activation: 0,
      fiber_length: 0.5,
      mtu_length: 0.6,
    }));
    const r = await cli('muscle', '--states', JSON.stringify(states), '--params', 'seed');
    expect(r.code).toBe(0);
    const lines = r.stderr.trim().split('\n');
    expect(lines).toHaveLength(21);
    expect(lines[19]).toMatch(/^warning: --states\[19\]\.activation 0 is below sar_r's minimum activation/);
    expect(lines[20]).toBe('warning: ... and 5 more (25 in all)');
    expect(JSON.parse(r.stdout)).toHaveLength(25);
  });
});
