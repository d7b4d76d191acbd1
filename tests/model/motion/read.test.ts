import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { MotionError, quantityOf, readMotion } from '../../../src/model/motion/read.ts';

const WALK = fileURLToPath(new URL('../../../public/motion/subject01_walk1_ik.mot', import.meta.url));

/** OpenSim 4's own header, as its STOFileAdapter writes a states file (tab separated, state names). */
const OPENSIM4 = [
  'states',
  'version=1',
  'nRows=3',
  'nColumns=4',
  'inDegrees=no',
  'endheader',
  'time\t/jointset/knee_r/knee_angle_r/value\t/jointset/knee_r/knee_angle_r/speed\t/forceset/sar_r/activation',
  '0\t-0.5\t0\t0.1',
  '0.01\t-0.52\t-2\t0.2',
  '0.02\t-0.54\t-2\t0.3',
  '',
].join('\n');

/** The older SIMM header: datarows/datacolumns, no inDegrees line, space separated. */
const SIMM = [
  'Coordinates',
  'datacolumns 3',
  'datarows 2',
  'range 0 1',
  'endheader',
  'time   knee_angle_r   pelvis_ty',
  '  0.0   -30.0   0.95',
  '  1.0   -60.0   0.90',
].join('\n');

function error(text: string, fileName?: string): MotionError {
  try {
    readMotion(text, { fileName });
  } catch (e) {
    if (e instanceof MotionError) return e;
    throw e;
  }
  throw new Error('readMotion accepted the text');
}

describe('readMotion', () => {
  it('reads OpenSim 4 headers: version, inDegrees=no, tab separated, state names decoded', () => {
    const m = readMotion(OPENSIM4, { fileName: 'run.sto' });
    expect(m.name).toBe('states');
    expect(m.version).toBe(1);
    expect(m.inDegrees).toBe(false);
    expect(m.degreesFrom).toBe('header');
    expect(m.labels).toEqual([
      '/jointset/knee_r/knee_angle_r/value',
      '/jointset/knee_r/knee_angle_r/speed',
      '/forceset/sar_r/activation',
    ]);
    expect(m.quantities).toEqual([
      { kind: 'value', coordinate: 'knee_angle_r' },
      { kind: 'speed', coordinate: 'knee_angle_r' },
      { kind: 'force', force: 'sar_r', state: 'activation' },
    ]);
    expect(Array.from(m.time)).toEqual([0, 0.01, 0.02]);
    expect(Array.from(m.values)).toEqual([-0.5, 0, 0.1, -0.52, -2, 0.2, -0.54, -2, 0.3]);
    expect(Array.from(m.rowLines)).toEqual([8, 9, 10]);
    expect(m.warnings).toEqual([]);
  });

  it('takes inDegrees=yes as degrees', () => {
    expect(readMotion(OPENSIM4.replace('inDegrees=no', 'inDegrees=yes')).inDegrees).toBe(true);
  });

  it('reads the SIMM header without an inDegrees line as degrees, space separated', () => {
    const m = readMotion(SIMM, { fileName: 'walk.mot' });
    expect(m.version).toBe(0);
    expect(m.inDegrees).toBe(true);
    expect(m.degreesFrom).toBe('default');
    expect(m.labels).toEqual(['knee_angle_r', 'pelvis_ty']);
    expect(m.quantities[0]).toEqual({ kind: 'value', coordinate: 'knee_angle_r' });
    expect(Array.from(m.values)).toEqual([-30, 0.95, -60, 0.9]);
    expect(m.warnings).toEqual([]);
  });

  it('without an inDegrees line: an old .sto and a version 1 file are in radians, as OpenSim reads them', () => {
    expect(readMotion(SIMM, { fileName: 'walk.STO' }).inDegrees).toBe(false);
    expect(readMotion(SIMM).inDegrees).toBe(true);
    const v1 = OPENSIM4.replace('inDegrees=no\n', '');
    expect(readMotion(v1, { fileName: 'x.mot' }).inDegrees).toBe(false);
    expect(readMotion(v1, { fileName: 'x.mot' }).degreesFrom).toBe('default');
  });

  it('reads Windows line ends and a trailing tab on the labels line', () => {
    const m = readMotion(OPENSIM4.replace('/activation', '/activation\t').replace(/\n/g, '\r\n'));
    expect(m.labels).toHaveLength(3);
    expect(m.time).toHaveLength(3);
  });

  it('reads NaN cells (a gap in the data; mapping.ts refuses them where they would be played)', () => {
    const m = readMotion(SIMM.replace('0.90', 'NaN'));
    expect(m.values[3]).toBeNaN();
  });

  it('reads the OpenSim walking trial: 211 rows of 165 columns, 0.5 to 4 s, degrees from the SIMM rule', () => {
    const m = readMotion(readFileSync(WALK, 'utf8'), { fileName: 'subject01_walk1_ik.mot' });
    expect(m.name).toBe('first trial');
    expect(m.version).toBe(0);
    expect(m.inDegrees).toBe(true);
    expect(m.degreesFrom).toBe('default');
    expect(m.time).toHaveLength(211);
    expect(m.labels).toHaveLength(164);
    expect(m.labels.slice(0, 23)).toEqual([
      'pelvis_tx',
      'pelvis_ty',
      'pelvis_tz',
      'pelvis_tilt',
      'pelvis_list',
      'pelvis_rotation',
      'hip_flexion_r',
      'hip_adduction_r',
      'hip_rotation_r',
      'knee_angle_r',
      'ankle_angle_r',
      'subtalar_angle_r',
      'mtp_angle_r',
      'hip_flexion_l',
      'hip_adduction_l',
      'hip_rotation_l',
      'knee_angle_l',
      'ankle_angle_l',
      'subtalar_angle_l',
      'mtp_angle_l',
      'lumbar_extension',
      'lumbar_bending',
      'lumbar_rotation',
    ]);
    expect(m.labels[24]).toBe('R.ASIS_ty');
    expect(m.time[0]).toBe(0.5);
    expect(m.time[1]).toBe(0.517);
    expect(m.time[210]).toBe(4);
    // Row 1 as the file writes it: pelvis_tx, hip_flexion_r, knee_angle_r; the last row's knee_angle_r.
    const w = m.labels.length;
    expect(m.values[0]).toBe(0.5897903832585103);
    expect(m.values[6]).toBe(19.252966588662975);
    expect(m.values[9]).toBe(-19.885529110456648);
    expect(m.values[210 * w + 9]).toBe(-69.07217989753914);
    expect(m.rowLines[0]).toBe(13);
    expect(m.warnings).toEqual([]);
  });

  it('says where a file is malformed: line and column', () => {
    expect(error('time\tx\n0\t1\n').message).toBe(
      'no "endheader" line: not an OpenSim motion or storage file (.mot, .sto)',
    );
    const bad = error(SIMM.replace('-60.0', '-6O.0'));
    expect([bad.line, bad.column]).toEqual([8, 2]);
    expect(bad.message).toBe('line 8, column 2: "-6O.0" is not a number (knee_angle_r)');
    const short = error(SIMM.replace('  1.0   -60.0   0.90', '  1.0   -60.0'));
    expect(short.message).toBe(
      'line 8, column 3: 2 values on this row, the labels line (line 6) has 3 columns',
    );
    const back = error(SIMM.replace('  1.0 ', '  0.0 '));
    expect(back.message).toBe(
      "line 8, column 1: time 0.0 s does not come after the row before's 0 s (times must increase)",
    );
    expect(error(SIMM.replace('time ', 'frame ')).message).toBe(
      'line 6, column 1: the first column must be "time", got "frame"',
    );
    expect(error(OPENSIM4.replace('inDegrees=no', 'inDegrees=maybe')).message).toBe(
      'line 5: inDegrees must be yes or no, got "maybe"',
    );
    expect(error(OPENSIM4.replace('nRows=3', 'nRows=three')).message).toBe(
      'line 3: nRows must be a whole number, got "three"',
    );
    expect(error(SIMM.split('\n').slice(0, 6).join('\n')).message).toBe(
      'line 6: no data rows after the column labels',
    );
    expect(error(SIMM.replace('time   knee_angle_r', 'time\t\tknee_angle_r')).column).toBe(2);
    expect(error('x\nendheader\n\n').message).toBe('line 2: no column labels after "endheader"');
  });

  it('warns when the header counts disagree with the data (OpenSim warns too) and reads what is there', () => {
    const m = readMotion(SIMM.replace('datarows 2', 'datarows 5').replace('datacolumns 3', 'datacolumns 4'));
    expect(m.warnings).toEqual([
      'the header says 4 columns, the labels line has 3: read 3',
      'the header says 5 rows, the file has 2: read 2',
    ]);
  });
});

describe('quantityOf', () => {
  it('decodes OpenSim 4 state names and keeps plain labels as coordinate names', () => {
    expect(quantityOf('/jointset/hip_r/hip_flexion_r/value')).toEqual({
      kind: 'value',
      coordinate: 'hip_flexion_r',
    });
    expect(quantityOf('/jointset/hip_r/hip_flexion_r/speed')).toEqual({
      kind: 'speed',
      coordinate: 'hip_flexion_r',
    });
    expect(quantityOf('/forceset/soleus_r/fiber_length')).toEqual({
      kind: 'force',
      force: 'soleus_r',
      state: 'fiber_length',
    });
    expect(quantityOf('knee_angle_l')).toEqual({ kind: 'value', coordinate: 'knee_angle_l' });
    expect(quantityOf('/bodyset/pelvis/x')).toEqual({ kind: 'other' });
    expect(quantityOf('/jointset//knee_angle_r/value')).toEqual({ kind: 'other' });
  });
});
