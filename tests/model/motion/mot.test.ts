// The .mot writer: OpenSim's Storage header with inDegrees=yes, angles in degrees, translations in metres, every
// number read back as the double written.
import { describe, expect, it } from 'vitest';
import { checkName, motColumns, writeMot } from '../../../src/model/motion/mot.ts';
import { readMotion } from '../../../src/model/motion/read.ts';
import type { MotionSamples } from '../../../src/model/motion/samples.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();

const samples = (over: Partial<MotionSamples> = {}): MotionSamples => ({
  coordinates: ['pelvis_ty', 'knee_angle_r', 'elbow_flex_r'],
  muscles: ['sar_r'],
  count: 2,
  time: [0, 0.01],
  values: [0.95, 0, 0, 0.9500000001, -1.0471975511965976, 0.1],
  speeds: [0, 0, 0, 0, 0, 0],
  activations: [0.01, 0.02],
  fiberLengths: [0.5, 0.5],
  forces: [1, 2],
  ...over,
});

describe('writeMot', () => {
  it('writes the Storage header OpenSim writes, then time and the coordinates, angles in degrees', () => {
    const s = samples();
    const text = writeMot('musclepose coordinates', s, motColumns(s.coordinates, model.coordinates));
    const lines = text.split('\n');
    expect(lines.slice(0, 5)).toEqual([
      'musclepose coordinates',
      'version=1',
      'nRows=2',
      'nColumns=4',
      'inDegrees=yes',
    ]);
    const end = lines.indexOf('endheader');
    expect(end).toBeGreaterThan(4);
    expect(lines[end + 1]).toBe('time\tpelvis_ty\tknee_angle_r\telbow_flex_r');
    const rows = lines.slice(end + 2, -1).map((l) => l.split('\t').map(Number));
    expect(lines.at(-1)).toBe('');
    expect(rows).toHaveLength(2);
    // The translation in metres, the angles in degrees (-60 deg; the ragdoll's elbow too).
    expect(rows[1]![1]).toBe(0.9500000001);
    expect(rows[1]![2]).toBeCloseTo(-60, 12);
    expect((rows[1]![2]! * Math.PI) / 180).toBeCloseTo(-1.0471975511965976, 15);
    expect(rows[1]![3]).toBe(0.1 * (180 / Math.PI));
  });

  it('refuses columns that do not name the coordinates, non-finite values, and unequal lengths', () => {
    const s = samples();
    const cols = motColumns(s.coordinates, model.coordinates);
    expect(() => writeMot('m', s, cols.slice(1))).toThrow("the columns must name the samples' coordinates");
    expect(() => writeMot('m', samples({ values: [0.95, 0, 0, 0.95, Number.NaN, 0] }), cols)).toThrow(
      'knee_angle_r at sample 1 is NaN: the file can only hold finite numbers',
    );
    expect(() => writeMot('m', samples({ time: [0] }), cols)).toThrow(
      'samples: time holds 1 numbers, 2 samples need 2',
    );
    expect(() => writeMot('m', samples({ time: [0.01, 0.01] }), cols)).toThrow(
      'samples: time must increase, got 0.01 then 0.01 at sample 1',
    );
  });

  it('takes a name line OpenSim reads as a name only', () => {
    for (const bad of ['', 'a=b', 'version=1', 'endheader', '1 2 3', 'two\nlines', 'nRows 3']) {
      expect(() => checkName(bad)).toThrow('cannot be the name line of an OpenSim file');
    }
    expect(() => checkName('musclepose states')).not.toThrow();
  });

  it('marks only the translations as not rotational', () => {
    const cols = motColumns(['pelvis_tx', 'pelvis_tilt', 'neck_bending', 'pelvis_tz'], model.coordinates);
    expect(cols.map((c) => c.rotational)).toEqual([false, true, true, false]);
  });

  it("reads back through the project's motion reader: in degrees, every value as written", () => {
    const s = samples();
    const m = readMotion(
      writeMot('musclepose coordinates', s, motColumns(s.coordinates, model.coordinates)),
      {
        fileName: 'run.mot',
      },
    );
    expect(m.name).toBe('musclepose coordinates');
    expect(m.version).toBe(1);
    expect(m.inDegrees).toBe(true);
    expect(m.degreesFrom).toBe('header');
    expect(m.labels).toEqual(s.coordinates);
    expect(m.warnings).toEqual([]);
    expect(Array.from(m.time)).toEqual([0, 0.01]);
    expect(m.values[3]).toBe(0.9500000001);
    expect((m.values[4]! * Math.PI) / 180).toBeCloseTo(-1.0471975511965976, 15);
  });
});
