// The .sto writer: every state variable of gait2392 by its OpenSim 4 name, in getStateVariableNames() order,
// the coordinates the ragdoll lacks at their defaults, De Groote's normalized tendon force.
import { describe, expect, it } from 'vitest';
import type { MotionSamples } from '../../../src/model/motion/samples.ts';
import { fiberStateName, stateNames, writeSto } from '../../../src/model/motion/sto.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
const names = model.muscles.map((m) => m.name);
const nm = names.length;

/** Two samples of two coordinates (one the model lacks) and every muscle. */
const samples: MotionSamples = {
  coordinates: ['knee_angle_r', 'neck_bending'],
  muscles: names,
  count: 2,
  time: [0, 0.5],
  values: [-0.5, 0.1, -0.6, 0.2],
  speeds: [-1, 0.3, -0.2, 0.4],
  activations: Array.from({ length: 2 * nm }, (_, i) => 0.01 + i / (4 * nm)),
  fiberLengths: Array.from({ length: 2 * nm }, (_, i) => 0.05 + i * 1e-4),
  forces: Array.from({ length: 2 * nm }, (_, i) => 10 * i),
};

function table(text: string): { header: string[]; labels: string[]; rows: number[][] } {
  const lines = text.split('\n');
  const end = lines.indexOf('endheader');
  return {
    header: lines.slice(0, end + 1),
    labels: lines[end + 1]!.split('\t'),
    rows: lines.slice(end + 2, -1).map((l) => l.split('\t').map(Number)),
  };
}

describe('writeSto', () => {
  it("names gait2392's 230 state variables as OpenSim 4.6 lists them", () => {
    const list = stateNames(model, 'fiber_length');
    expect(list).toHaveLength(2 * model.coordinates.length + 2 * nm);
    expect(list).toHaveLength(230);
    expect(list.slice(0, 2)).toEqual([
      '/jointset/ground_pelvis/pelvis_tilt/value',
      '/jointset/ground_pelvis/pelvis_tilt/speed',
    ]);
    expect(list).toContain('/jointset/knee_r/knee_angle_r/value');
    expect(list).toContain('/jointset/subtalar_l/subtalar_angle_l/speed');
    expect(list.at(-2)).toBe(`/forceset/${names.at(-1)}/activation`);
    expect(list.indexOf('/forceset/sar_r/fiber_length')).toBe(list.indexOf('/forceset/sar_r/activation') + 1);
  });

  it('writes the Storage header with inDegrees=no, the samples where the model has them, the rest at defaults', () => {
    const t = table(writeSto('musclepose states', model, samples, 'fiber_length'));
    expect(t.header).toEqual([
      'musclepose states',
      'version=1',
      'nRows=2',
      'nColumns=231',
      'inDegrees=no',
      'endheader',
    ]);
    expect(t.labels).toEqual(['time', ...stateNames(model, 'fiber_length')]);
    expect(t.rows.map((r) => r.length)).toEqual([231, 231]);
    const col = (label: string) => t.labels.indexOf(label);
    expect(t.rows[1]![0]).toBe(0.5);
    expect(t.rows[1]![col('/jointset/knee_r/knee_angle_r/value')]).toBe(-0.6);
    expect(t.rows[1]![col('/jointset/knee_r/knee_angle_r/speed')]).toBe(-0.2);
    // Not in the samples: the model's default value (pelvis_ty 0.95 m), speed 0.
    expect(t.rows[1]![col('/jointset/ground_pelvis/pelvis_ty/value')]).toBe(0.95);
    expect(t.rows[1]![col('/jointset/mtp_r/mtp_angle_r/speed')]).toBe(0);
    // The ragdoll's neck is not a state of gait2392.
    expect(t.labels.some((l) => l.includes('neck'))).toBe(false);
    const m = names.indexOf('sar_r');
    expect(t.rows[1]![col('/forceset/sar_r/activation')]).toBe(samples.activations[nm + m]);
    expect(t.rows[1]![col('/forceset/sar_r/fiber_length')]).toBe(samples.fiberLengths[nm + m]);
  });

  it("writes De Groote's fiber state as the tendon force over F_max", () => {
    expect(fiberStateName('degroote')).toBe('normalized_tendon_force');
    expect(fiberStateName('millard')).toBe('fiber_length');
    expect(fiberStateName('thelen')).toBe('fiber_length');
    const t = table(writeSto('s', model, samples, 'normalized_tendon_force'));
    const m = names.indexOf('soleus_r');
    const fmax = model.muscles[m]!.maxIsometricForce;
    expect(t.rows[0]![t.labels.indexOf('/forceset/soleus_r/normalized_tendon_force')]).toBe(
      samples.forces[m]! / fmax,
    );
  });

  it('refuses samples without a muscle of the model', () => {
    expect(() =>
      writeSto(
        's',
        model,
        { ...samples, muscles: names.map((n) => (n === 'sar_r' ? 'x' : n)) },
        'fiber_length',
      ),
    ).toThrow('writeSto: the samples have no muscle sar_r of the model');
  });
});
