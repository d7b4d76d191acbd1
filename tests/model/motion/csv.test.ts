// The CSV writer: RFC 4180 quoting and line ends, numbers read back as written; every sampled quantity by name.
import { describe, expect, it } from 'vitest';
import { MUSCLE_CSV_COLUMNS, samplesCsv, writeCsv } from '../../../src/model/motion/csv.ts';

describe('writeCsv', () => {
  it('quotes names with commas or quotes, ends lines with CRLF, and writes numbers exactly', () => {
    const text = writeCsv(
      ['time', 'a,b', 'say "x"'],
      [
        [0, 0.1 + 0.2, -0],
        [1e-7, 1e21, 2],
      ],
    );
    expect(text).toBe('time,"a,b","say ""x"""\r\n0,0.30000000000000004,0\r\n1e-7,1e+21,2\r\n');
    expect(() => writeCsv(['a'], [[1, 2]])).toThrow('writeCsv: row 0 has 2 numbers for 1 columns');
    expect(() => writeCsv(['a'], [[Number.POSITIVE_INFINITY]])).toThrow('a in row 0 is Infinity');
  });
});

describe('samplesCsv', () => {
  it('writes time, the coordinates and each muscle activation, fiber length and tendon force', () => {
    const text = samplesCsv({
      coordinates: ['knee_angle_r', 'pelvis_ty'],
      muscles: ['sar_r', 'soleus_l'],
      count: 2,
      time: [0, 0.01],
      values: [-1, 0.95, -1.1, 0.94],
      speeds: [0, 0, 0, 0],
      activations: [0.1, 0.2, 0.3, 0.4],
      fiberLengths: [0.5, 0.03, 0.51, 0.031],
      forces: [10, 200, 11, 210],
    });
    const [header, ...rows] = text.trimEnd().split('\r\n');
    expect(MUSCLE_CSV_COLUMNS).toEqual(['activation', 'fiber_length', 'tendon_force']);
    expect(header).toBe(
      'time,knee_angle_r,pelvis_ty,sar_r.activation,sar_r.fiber_length,sar_r.tendon_force,soleus_l.activation,soleus_l.fiber_length,soleus_l.tendon_force',
    );
    expect(rows).toEqual(['0,-1,0.95,0.1,0.5,10,0.2,0.03,200', '0.01,-1.1,0.94,0.3,0.51,11,0.4,0.031,210']);
  });
});
