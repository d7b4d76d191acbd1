import { describe, expect, it } from 'vitest';
import type { MotionInfo } from '../../src/host/protocol.ts';
import { describeMotion } from '../../src/ui/timeline.ts';

const walk: MotionInfo = {
  name: 'subject01_walk1_ik.mot',
  start: 0.5,
  end: 4,
  rows: 211,
  inDegrees: true,
  degreesFrom: 'default',
  played: new Array(19).fill('c'),
  lacking: ['subtalar_angle_r', 'mtp_angle_r', 'subtalar_angle_l', 'mtp_angle_l'],
  missing: [],
  unused: 141,
  unusedSample: ['R.ASIS_tx', 'R.ASIS_ty'],
  activations: 'excitations',
  warnings: [],
};

describe('describeMotion', () => {
  it("says what a motion plays: span, unit and why, the muscles' source, what the body lacks, what is unused", () => {
    expect(describeMotion(walk)).toBe(
      'subject01_walk1_ik.mot: 0.500–4.000 s, 211 rows, 19 coordinates played (rotations in degrees, as OpenSim reads a file without an inDegrees line). ' +
        'Muscles: the current excitations, fibers at equilibrium at each pose. ' +
        'The body has no subtalar_angle_r, mtp_angle_r, subtalar_angle_l, mtp_angle_l: not played. ' +
        '141 other columns (speeds, markers, forces, ...) not used: R.ASIS_tx, R.ASIS_ty, ....',
    );
  });

  it("names the file's activations, the coordinates held, the warnings, and lists long lists short", () => {
    const text = describeMotion({
      ...walk,
      name: 'run.sto',
      inDegrees: false,
      degreesFrom: 'header',
      lacking: [],
      missing: ['a', 'b', 'c', 'd', 'e', 'f', 'g', 'h'],
      unused: 1,
      unusedSample: ['/jointset/knee_r/knee_angle_r/speed'],
      activations: 'file',
      warnings: ['the header says 5 rows, the file has 2: read 2'],
    });
    expect(text).toContain('(rotations in radians).');
    expect(text).toContain("Muscles: the file's activations (the excitations for muscles it lacks)");
    expect(text).toContain('Not in the file, held at their defaults: a, b, c, d, e, f and 2 more.');
    expect(text).toContain(
      '1 other column (speeds, markers, forces, ...) not used: /jointset/knee_r/knee_angle_r/speed.',
    );
    expect(text).not.toContain('has no');
    expect(text.endsWith('the header says 5 rows, the file has 2: read 2')).toBe(true);
  });
});
