// OpenSim 4.6 reads our states file back (scripts/reference/sto_roundtrip.py): the fixture holds what
// StatesTrajectory.createFromStatesStorage read from the CLI's .sto for gait2392, with its default flags (no
// missing or extra columns allowed), and gait2392's state variable names. Our writer must name exactly those
// states and write what OpenSim read. The values are of the simulation as it was when the fixture was made: a
// change to the physics changes them, and the fixture is then regenerated with the script.
import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { stateNames } from '../../src/model/motion/sto.ts';
import { cli } from '../helpers/cli.ts';
import { loadRepoModel } from '../helpers/model.ts';

interface Fixture {
  cli_args: string[];
  state_variable_names: string[];
  n_states: number;
  times: number[];
  worst_read_minus_file: number;
  mot: {
    in_degrees: boolean;
    rows: number;
    values_compared: number;
    worst_radians_minus_sto: number;
    analyze_tool: { ran: boolean; rows: number; values_compared: number; worst_kinematics_minus_sto: number };
  };
  samples: {
    index: number;
    time: number;
    coordinates: Record<string, number>;
    speeds: Record<string, number>;
    muscles: Record<string, { activation: number; fiber_length: number; tendon_force: number }>;
  }[];
}

const fixture = JSON.parse(
  readFileSync(new URL('../fixtures/opensim/sto_roundtrip.json', import.meta.url), 'utf8'),
) as Fixture;
const model = loadRepoModel();

async function output(args: readonly string[]): Promise<string> {
  const r = await cli(...args);
  expect(r.stderr).toBe('');
  expect(r.code).toBe(0);
  return r.stdout;
}

describe('our .sto read back by OpenSim 4.6 into a StatesTrajectory', () => {
  it("names gait2392's state variables as the model lists them, in its order", () => {
    expect(fixture.state_variable_names).toHaveLength(230);
    expect(stateNames(model, 'fiber_length')).toEqual(fixture.state_variable_names);
  });

  it('holds what OpenSim read from it: every state and time, the coordinates and the muscle states', async () => {
    expect(fixture.worst_read_minus_file).toBe(0);
    const lines = (await output(fixture.cli_args)).split('\n');
    const end = lines.indexOf('endheader');
    const labels = lines[end + 1]!.split('\t');
    const rows = lines.slice(end + 2, -1).map((l) => l.split('\t').map(Number));
    expect(rows).toHaveLength(fixture.n_states);
    expect(rows.map((r) => r[0])).toEqual(fixture.times);
    const at = (row: number[], label: string) => {
      const i = labels.indexOf(label);
      expect(i, label).toBeGreaterThan(0);
      return row[i]!;
    };
    let worst = 0;
    for (const s of fixture.samples) {
      const row = rows[s.index]!;
      expect(row[0]).toBe(s.time);
      for (const c of model.coordinates) {
        const path = `/jointset/${c.joint}/${c.name}`;
        worst = Math.max(worst, Math.abs(at(row, `${path}/value`) - s.coordinates[c.name]!));
        worst = Math.max(worst, Math.abs(at(row, `${path}/speed`) - s.speeds[c.name]!));
      }
      for (const [name, m] of Object.entries(s.muscles)) {
        worst = Math.max(worst, Math.abs(at(row, `/forceset/${name}/activation`) - m.activation));
        worst = Math.max(worst, Math.abs(at(row, `/forceset/${name}/fiber_length`) - m.fiber_length));
      }
    }
    // Written in full precision and read as written: no difference at all.
    expect(worst).toBe(0);
  });

  it("gives at t = 0 the tendon forces OpenSim computes from the file's states, to 1e-4 of each", async () => {
    const args = fixture.cli_args.map((a) => (a === 'sto' ? 'csv' : a));
    const [header, first] = (await output(args)).split('\r\n');
    const columns = header!.split(',');
    const values = first!.split(',').map(Number);
    const s = fixture.samples.find((x) => x.index === 0)!;
    for (const [name, m] of Object.entries(s.muscles)) {
      const ours = values[columns.indexOf(`${name}.tendon_force`)]!;
      // Measured: at most 7.2e-5 of the force (sar_r at 1.5 N; vas_int_l 2.2e-5 at 413 N): the same fiber length on our path lengths and OpenSim's.
      expect(Math.abs(ours - m.tendon_force), name).toBeLessThan(1e-4 * m.tendon_force);
    }
  });

  it("reads the same run's .mot in degrees: converted to radians, gait2392's coordinates equal the .sto's", () => {
    // Storage(file).isInDegrees() and SimbodyEngine.convertDegreesToRadians, as OpenSim's tools read a motion.
    expect(fixture.mot.in_degrees).toBe(true);
    expect(fixture.mot.rows).toBe(fixture.n_states);
    // 19 of gait2392's 23 coordinates are the ragdoll's (no subtalar or mtp joints), at every row.
    expect(fixture.mot.values_compared).toBe(19 * fixture.n_states);
    // Measured: 1.1e-16 rad (degrees and back).
    expect(fixture.mot.worst_radians_minus_sto).toBeLessThan(1e-15);
  });

  it("runs through OpenSim's AnalyzeTool: a Kinematics analysis over the .mot reports the .sto's coordinates", () => {
    // setStatesFromMotion(state, Storage(.mot), inDegrees = true), as the GUI's Analyze tool: the ragdoll's neck and
    // arm columns are not gait2392's and go unused; its subtalar and mtp, not in the file, stay at 0 as in the .sto.
    const a = fixture.mot.analyze_tool;
    expect(a.ran).toBe(true);
    expect(a.rows).toBe(fixture.n_states);
    expect(a.values_compared).toBe(23 * fixture.n_states);
    // Measured: 5.0e-9 rad, the analysis's 8 printed decimals.
    expect(a.worst_kinematics_minus_sto).toBeLessThan(6e-9);
  });
});
