import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { modelInfo, readModelText } from '../../src/host/modelMode.ts';
import { modelSummary } from '../../src/ui/modelPanel.ts';
import { withMillardMuscles } from '../helpers/model.ts';

const ARM26 = readFileSync(new URL('../../e2e/fixtures/arm26/arm26.osim', import.meta.url), 'utf8');

describe('modelSummary', () => {
  it("names arm26's bodies, muscles, coordinates and its muscles' one class", () => {
    const info = modelInfo(readModelText(ARM26, 'arm26.osim'), 'arm26.osim', null, []);
    expect(modelSummary(info)).toBe('arm26.osim: 3 bodies, 6 muscles, 2 coordinates; Thelen2003Muscle');
  });

  it('says when a model mixes muscle classes, with each class counted', () => {
    // Two of arm26's Thelen muscles made Millard2012EquilibriumMuscles.
    const text = withMillardMuscles(ARM26, ['BIClong', 'BICshort']);
    const info = modelInfo(readModelText(text, 'mixed.osim'), 'mixed.osim', null, []);
    expect(info.muscleClasses).toEqual([
      { name: 'Thelen2003Muscle', count: 4 },
      { name: 'Millard2012EquilibriumMuscle', count: 2 },
    ]);
    expect(modelSummary(info)).toBe(
      'mixed.osim: 3 bodies, 6 muscles, 2 coordinates; mixed muscle classes: 4 Thelen2003Muscle, 2 Millard2012EquilibriumMuscle',
    );
  });
});
