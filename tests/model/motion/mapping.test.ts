import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { coordinatesAt, mapMotion, rowAt, valueAt } from '../../../src/model/motion/mapping.ts';
import { MotionError, readMotion } from '../../../src/model/motion/read.ts';
import { buildRagdollSpec, ragdollCoordinates } from '../../../src/model/ragdoll/spec.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const spec = buildRagdollSpec(model);
const WALK = fileURLToPath(new URL('../../../public/motion/subject01_walk1_ik.mot', import.meta.url));
const walk = readMotion(readFileSync(WALK, 'utf8'), { fileName: 'subject01_walk1_ik.mot' });
const DEG = Math.PI / 180;

const sto = (labels: string[], rows: number[][]) =>
  readMotion(
    [
      'states',
      'version=1',
      'inDegrees=no',
      'endheader',
      ['time', ...labels].join('\t'),
      ...rows.map((r) => r.join('\t')),
    ].join('\n'),
  );

describe('mapMotion', () => {
  it('maps the walking trial: 19 coordinates played, subtalar and mtp reported as lacking, markers unused', () => {
    const m = mapMotion(walk, model, spec);
    expect(m.coordinates).toEqual(ragdollCoordinates(model, spec));
    expect(m.played).toEqual([
      'pelvis_tilt',
      'pelvis_list',
      'pelvis_rotation',
      'pelvis_tx',
      'pelvis_ty',
      'pelvis_tz',
      'hip_flexion_r',
      'hip_adduction_r',
      'hip_rotation_r',
      'knee_angle_r',
      'ankle_angle_r',
      'hip_flexion_l',
      'hip_adduction_l',
      'hip_rotation_l',
      'knee_angle_l',
      'ankle_angle_l',
      'lumbar_extension',
      'lumbar_bending',
      'lumbar_rotation',
    ]);
    expect(m.lacking).toEqual(['subtalar_angle_r', 'mtp_angle_r', 'subtalar_angle_l', 'mtp_angle_l']);
    expect(m.missing).toEqual([]);
    // 164 columns: 23 coordinates, 123 marker coordinates and 18 force-plate columns.
    expect(m.unused).toHaveLength(164 - 23);
    expect(m.unused[0]).toBe('R.ASIS_tx');
    expect(m.hasActivations).toBe(false);
    expect(m.warnings).toEqual([]);
    // Degrees to radians on rotations only; the pelvis translations stay in metres.
    const at = (c: string) => m.coordinates.indexOf(c);
    expect(m.scale[at('knee_angle_r')]).toBe(DEG);
    expect(m.scale[at('pelvis_ty')]).toBe(1);
    expect(m.source[at('knee_angle_r')]).toBe(walk.labels.indexOf('knee_angle_r'));
    // The ragdoll's own coordinates (neck, arms) are in no gait2392 file: held at 0.
    expect(m.source[at('elbow_flex_r')]).toBe(-1);
    expect(m.held[at('elbow_flex_r')]).toBe(0);
  });

  it('maps OpenSim 4 state names: values played, speeds unused, activations by muscle', () => {
    const m = mapMotion(
      sto(
        [
          '/jointset/knee_r/knee_angle_r/value',
          '/jointset/knee_r/knee_angle_r/speed',
          '/forceset/sar_r/activation',
          '/forceset/sar_r/fiber_length',
          '/forceset/nobody/activation',
        ],
        [
          [0, -1, 0, 0.2, 0.1, 0.5],
          [1, -2, 0, 0.4, 0.1, 0.5],
        ],
      ),
      model,
      spec,
    );
    expect(m.played).toEqual(['knee_angle_r']);
    expect(m.scale[m.coordinates.indexOf('knee_angle_r')]).toBe(1);
    expect(m.missing).toContain('hip_flexion_r');
    expect(m.missing).not.toContain('subtalar_angle_r');
    expect(m.hasActivations).toBe(true);
    const sar = model.muscles.findIndex((x) => x.name === 'sar_r');
    expect(m.activations[sar]).toBe(2);
    expect(Array.from(m.activations).filter((k) => k >= 0)).toEqual([2]);
    expect(m.unused).toEqual([
      '/jointset/knee_r/knee_angle_r/speed',
      '/forceset/sar_r/fiber_length',
      '/forceset/nobody/activation',
    ]);
  });

  it("plays the ragdoll's own coordinates (neck, arms) as rotations, as this app's own files hold them", () => {
    const m = readMotion(
      ['arms', 'version=1', 'inDegrees=yes', 'endheader', 'time\telbow_flex_r\tpelvis_ty', '0\t90\t0.9'].join(
        '\n',
      ),
    );
    const mapping = mapMotion(m, model, spec);
    expect(mapping.played).toEqual(['pelvis_ty', 'elbow_flex_r']);
    expect(mapping.unused).toEqual([]);
    const q = coordinatesAt(m, mapping, 0, new Float64Array(mapping.coordinates.length));
    expect(q[mapping.coordinates.indexOf('elbow_flex_r')]).toBe(90 * DEG);
    expect(q[mapping.coordinates.indexOf('pelvis_ty')]).toBe(0.9);
  });

  it('plays the first of a coordinate given twice, and says so', () => {
    const m = mapMotion(
      sto(['knee_angle_r', '/jointset/knee_r/knee_angle_r/value'], [[0, -1, -2]]),
      model,
      spec,
    );
    expect(m.source[m.coordinates.indexOf('knee_angle_r')]).toBe(0);
    expect(m.warnings).toEqual(['knee_angle_r is given twice (columns 2 and 3): the first is played']);
  });

  it('refuses a file with no coordinate of the body, and a gap (NaN) where a value is played', () => {
    expect(() => mapMotion(sto(['R.ASIS_tx', 'force'], [[0, 1, 2]]), model, spec)).toThrow(
      'no column is a coordinate of the body (expected names such as knee_angle_r or /jointset/knee_r/knee_angle_r/value; the file has R.ASIS_tx, force)',
    );
    const gap = sto(
      ['knee_angle_r', 'marker'],
      [
        [0, -1, Number.NaN],
        [1, Number.NaN, 0],
      ],
    );
    let caught: unknown;
    try {
      mapMotion(gap, model, spec);
    } catch (e) {
      caught = e;
    }
    expect(caught).toBeInstanceOf(MotionError);
    expect((caught as MotionError).message).toBe(
      'line 7, column 2: knee_angle_r is NaN, not a finite number',
    );
    // A gap in a column nobody plays is fine.
    expect(mapMotion(sto(['knee_angle_r', 'marker'], [[0, -1, Number.NaN]]), model, spec).played).toEqual([
      'knee_angle_r',
    ]);
  });
});

describe('interpolation', () => {
  it('is linear between rows, exact on them, and clamped to the file span', () => {
    const m = sto(
      ['knee_angle_r'],
      [
        [0, 0],
        [0.5, -1],
        [2, -4],
      ],
    );
    expect(rowAt(m.time, 0.5)).toEqual({ row: 1, weight: 0 });
    expect(valueAt(m, 0, 0.25)).toBe(-0.5);
    expect(valueAt(m, 0, 0.5)).toBe(-1);
    expect(valueAt(m, 0, 1.25)).toBe(-2.5);
    expect(valueAt(m, 0, 2)).toBe(-4);
    expect(valueAt(m, 0, -3)).toBe(0);
    expect(valueAt(m, 0, 9)).toBe(-4);
    const one = sto(['knee_angle_r'], [[1, -0.3]]);
    expect(valueAt(one, 0, 0)).toBe(-0.3);
    expect(valueAt(one, 0, 5)).toBe(-0.3);
  });

  it('gives the ragdoll coordinates in SI at a time: the walk at 1.0 s between its rows', () => {
    const mapping = mapMotion(walk, model, spec);
    const q = coordinatesAt(walk, mapping, 1.0, new Float64Array(mapping.coordinates.length));
    const k = walk.labels.indexOf('knee_angle_r');
    const r = walk.time.findIndex((t) => t > 1.0) - 1;
    const w = (1.0 - walk.time[r]!) / (walk.time[r + 1]! - walk.time[r]!);
    const width = walk.labels.length;
    const expected =
      walk.values[r * width + k]! + w * (walk.values[(r + 1) * width + k]! - walk.values[r * width + k]!);
    expect(q[mapping.coordinates.indexOf('knee_angle_r')]).toBeCloseTo(expected * DEG, 15);
    expect(q[mapping.coordinates.indexOf('pelvis_tx')]).toBeCloseTo(
      valueAt(walk, walk.labels.indexOf('pelvis_tx'), 1.0),
      15,
    );
  });
});
