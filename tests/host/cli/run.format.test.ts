// `run --format mot|sto|csv`: the run the JSON gives, written as an OpenSim coordinates file (degrees), states
// file (OpenSim 4 names, every gait2392 state) or CSV; refused formats and sizes.
import { describe, expect, it } from 'vitest';
import type { RunResult } from '../../../src/host/cli/run.ts';
import { stateNames } from '../../../src/model/motion/sto.ts';
import { cli, cliJson } from '../../helpers/cli.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const args = [
  'run',
  '--activations',
  '{"semimem_r": 0.5, "semiten_r": 0.5, "bifemlh_r": 0.5, "vas_int_l": 0.4}',
  '--duration',
  '0.3',
  '--preset',
  'opensim',
  '--sample-dt',
  '0.02',
];

/** A tab-separated OpenSim file's labels and rows (what the header says is checked by the caller). */
function table(text: string): { header: string[]; labels: string[]; rows: number[][] } {
  const lines = text.split('\n');
  const end = lines.indexOf('endheader');
  expect(end).toBeGreaterThan(0);
  expect(lines.at(-1)).toBe('');
  return {
    header: lines.slice(0, end),
    labels: lines[end + 1]!.split('\t'),
    rows: lines.slice(end + 2, -1).map((l) => l.split('\t').map(Number)),
  };
}

async function text(...extra: string[]): Promise<string> {
  const r = await cli(...args, ...extra);
  expect(r.stderr).toBe('');
  expect(r.code).toBe(0);
  return r.stdout;
}

describe('sim CLI: run --format', () => {
  it('mot: the JSON run, angles in degrees, translations in metres, equal to 1e-12', async () => {
    const json = await cliJson<RunResult>(...args);
    const mot = table(await text('--format', 'mot'));
    expect(mot.header).toContain('inDegrees=yes');
    expect(mot.header).toContain(`nRows=${json.rows.length}`);
    expect(mot.header).toContain(`nColumns=${json.columns.length}`);
    expect(mot.labels).toEqual(json.columns);
    expect(mot.rows).toHaveLength(json.rows.length);
    const translations = new Set(['pelvis_tx', 'pelvis_ty', 'pelvis_tz']);
    let worst = 0;
    json.rows.forEach((row, r) => {
      row.forEach((x, c) => {
        const v = mot.rows[r]![c]!;
        const back = c === 0 || translations.has(json.columns[c]!) ? v : (v * Math.PI) / 180;
        worst = Math.max(worst, Math.abs(back - x));
      });
    });
    expect(worst).toBeLessThan(1e-12);
    // The hamstrings flex the right knee: tens of degrees in the file.
    expect(mot.rows.at(-1)![mot.labels.indexOf('knee_angle_r')]).toBeLessThan(-20);
  });

  it("sto: every state of gait2392 by its OpenSim 4 name, the coordinates equal to the JSON's", async () => {
    const model = loadRepoModel();
    const json = await cliJson<RunResult>(...args);
    const sto = table(await text('--format', 'sto'));
    expect(sto.header).toEqual([
      'musclepose states',
      'version=1',
      `nRows=${json.rows.length}`,
      'nColumns=231',
      'inDegrees=no',
    ]);
    expect(sto.labels).toEqual(['time', ...stateNames(model, 'fiber_length')]);
    const col = (l: string) => sto.labels.indexOf(l);
    json.rows.forEach((row, r) => {
      expect(sto.rows[r]![0]).toBe(row[0]);
      for (const c of ['knee_angle_r', 'hip_flexion_l', 'lumbar_extension', 'pelvis_ty']) {
        const joint = model.coordinates.find((k) => k.name === c)!.joint;
        expect(sto.rows[r]![col(`/jointset/${joint}/${c}/value`)]).toBe(row[json.columns.indexOf(c)]);
      }
      // gait2392's subtalar and mtp joints, which the ragdoll lacks, at their defaults.
      expect(sto.rows[r]![col('/jointset/subtalar_r/subtalar_angle_r/value')]).toBe(0);
      expect(sto.rows[r]![col('/jointset/mtp_l/mtp_angle_l/speed')]).toBe(0);
    });
    // Activation rises towards the excitation; an unexcited muscle stays at its minimum.
    const last = sto.rows.at(-1)!;
    expect(last[col('/forceset/semimem_r/activation')]).toBeGreaterThan(0.4);
    expect(last[col('/forceset/sar_r/activation')]).toBeCloseTo(0.01, 6);
    // Speeds: the knee's matches its change over the last sample interval in sign and rough size.
    const v = col('/jointset/knee_r/knee_angle_r/value');
    const w = col('/jointset/knee_r/knee_angle_r/speed');
    const slope = (last[v]! - sto.rows.at(-2)![v]!) / 0.02;
    expect(Math.sign(last[w]!)).toBe(Math.sign(slope));
    expect(Math.abs(last[w]! - slope)).toBeLessThan(0.5 * Math.abs(slope));
  });

  it("sto with De Groote muscles: their second state is OpenSim's normalized_tendon_force", async () => {
    const sto = table(await text('--format', 'sto', '--muscle-model', 'degroote'));
    expect(sto.labels).toContain('/forceset/soleus_r/normalized_tendon_force');
    expect(sto.labels.some((l) => l.endsWith('/fiber_length'))).toBe(false);
    // Times F_max, the tendon force the same run's CSV gives.
    const [header, ...lines] = (await text('--format', 'csv', '--muscle-model', 'degroote'))
      .trimEnd()
      .split('\r\n');
    const force = Number(lines.at(-1)!.split(',')[header!.split(',').indexOf('semimem_r.tendon_force')]);
    const fmax = loadRepoModel().muscles.find((m) => m.name === 'semimem_r')!.maxIsometricForce;
    const f = sto.rows.at(-1)![sto.labels.indexOf('/forceset/semimem_r/normalized_tendon_force')]!;
    expect(force).toBeGreaterThan(1);
    expect(f * fmax).toBeCloseTo(force, 9);
  });

  it('csv: time, the coordinates as in the JSON, and every muscle', async () => {
    const json = await cliJson<RunResult>(...args);
    const [header, ...lines] = (await text('--format', 'csv')).trimEnd().split('\r\n');
    const columns = header!.split(',');
    expect(columns.slice(0, json.columns.length)).toEqual(json.columns);
    expect(columns).toHaveLength(json.columns.length + 3 * 92);
    expect(columns).toContain('sar_r.tendon_force');
    const rows = lines.map((l) => l.split(',').map(Number));
    expect(rows.map((r) => r.slice(0, json.columns.length))).toEqual(json.rows);
  });

  it('refuses an unknown format and a file too long to print, before running', async () => {
    expect((await cli('run', '--format', 'xml')).stderr).toBe(
      "error: --format must be one of json|mot|sto|csv, got 'xml'\n",
    );
    expect((await cli('run', '--format', 'sto', '--duration', '1000')).stderr).toBe(
      'error: --duration 1000 s at --sample-dt 0.01 s would be 100001 rows; the limit for --format sto is 67099 rows of 231 numbers (about 310 MB)\n',
    );
  });
});
