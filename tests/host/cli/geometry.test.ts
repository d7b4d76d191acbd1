// `geometry [--model PATH] --poses FILE|JSON`: the project's gait2392 by default, any .osim with --model; dependent
// coordinates follow their couplers and are refused in a pose; wrapped paths wrap; bad input in one line.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { cli, cliJson } from '../../helpers/cli.ts';

const SYNTHETIC = fileURLToPath(new URL('../../fixtures/opensim/geometry_synthetic.osim', import.meta.url));
const ARM26 = fileURLToPath(new URL('../../fixtures/opensim/models/arm26.json', import.meta.url));
const FIXTURE = fileURLToPath(new URL('../../fixtures/opensim/geometry_models.json', import.meta.url));

type Report = { muscles: Record<string, { length: number; moment_arms: Record<string, number> }> }[];

describe('geometry CLI', () => {
  it('reads an .osim: moment arms about independent coordinates only, a coupled one adding to its independent', async () => {
    const out = await cliJson<Report>('geometry', '--model', SYNTHETIC, '--poses', '[{"q_pin": 0.3}, {}]');
    expect(out).toHaveLength(2);
    const m = out[0]!.muscles.m_custom_gimbal!;
    // The muscle crosses only the coupled CustomJoint (q_c1, q_c2) and the gimbal: its arm is about q_pin.
    expect(Object.keys(m.moment_arms)).toEqual(['q_pin', 'q_g1', 'q_g2', 'q_g3']);
    expect(Math.abs(m.moment_arms.q_pin!)).toBeGreaterThan(1e-3);
    expect(out[0]!.muscles.m_pin_univ!.length).not.toBe(out[1]!.muscles.m_pin_univ!.length);
  });

  it('refuses a pose that sets a dependent coordinate, naming its coupler', async () => {
    const r = await cli('geometry', '--model', SYNTHETIC, '--poses', '[{"q_c1": 0.3}]');
    expect(r.code).toBe(2);
    expect(r.stderr).toBe(
      "error: --poses[0]: 'q_c1' is a dependent coordinate (coupler pin_to_c1 sets it as a function of 'q_pin')\n",
    );
  });

  it("wraps arm26's muscles as OpenSim does (BIClong and BRA wrap at the default pose)", async () => {
    const out = await cliJson<Report>('geometry', '--model', ARM26, '--poses', '[{}]');
    const fixture = JSON.parse(readFileSync(FIXTURE, 'utf8')) as {
      models: { model: string; poses: { muscles: Record<string, { length: number }> }[] }[];
    };
    const opensim = fixture.models.find((m) => m.model === 'arm26.osim')!.poses[0]!.muscles;
    for (const name of ['BIClong', 'BRA', 'TRIlong']) {
      expect(Math.abs(out[0]!.muscles[name]!.length - opensim[name]!.length), name).toBeLessThan(1e-14);
    }
  });

  it('refuses an unreadable model file and unknown coordinates in one line', async () => {
    const missing = await cli('geometry', '--model', '/nonexistent.osim', '--poses', '[{}]');
    expect(missing.stderr).toBe("error: --model: cannot read '/nonexistent.osim': ENOENT\n");
    const unknown = await cli('geometry', '--model', SYNTHETIC, '--poses', '[{"knee_angle_r": 0}]');
    expect(unknown.stderr).toBe("error: --poses[0]: unknown coordinate 'knee_angle_r'\n");
  });

  it('still runs gait2392 without --model', async () => {
    const out = await cliJson<Report>('geometry', '--poses', '[{"knee_angle_r": -1}]');
    expect(Object.keys(out[0]!.muscles)).toHaveLength(92);
  });
});
