import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import { modelInfo, readModelText } from '../../src/host/modelMode.ts';
import type { ModelInfo } from '../../src/host/protocol.ts';
import {
  coordinateLabel,
  DEFAULT_PLOTTED,
  defaultPlotted,
  LEFT_DASH,
  OKABE_ITO,
  PLOT_COLOURS,
  plotSeries,
  splitSide,
} from '../../src/ui/plotCoordinates.ts';
import { loadFixtureModel } from '../helpers/model.ts';

const ARM26 = readFileSync(new URL('../../e2e/fixtures/arm26/arm26.osim', import.meta.url), 'utf8');
const fixture = (name: string) => modelInfo(loadFixtureModel(name), `${name}.osim`, 'fixed', []);

describe('coordinate labels', () => {
  it('finds the side at the end, the start or before a last word', () => {
    expect(splitSide('hip_flexion_r')).toEqual({ base: 'hip_flexion', side: 'r' });
    expect(splitSide('r_shoulder_elev')).toEqual({ base: 'shoulder_elev', side: 'r' });
    expect(splitSide('knee_angle_l_beta')).toEqual({ base: 'knee_angle_beta', side: 'l' });
    expect(splitSide('pelvis_tx')).toEqual({ base: 'pelvis_tx', side: null });
    expect(splitSide('block_tz')).toEqual({ base: 'block_tz', side: null });
  });

  it('reads as words with the side last', () => {
    expect(coordinateLabel('r_shoulder_elev')).toBe('Shoulder elev R');
    expect(coordinateLabel('r_elbow_flex')).toBe('Elbow flex R');
    expect(coordinateLabel('hip_flexion_l')).toBe('Hip flexion L');
    expect(coordinateLabel('knee_angle_r_beta')).toBe('Knee angle beta R');
    expect(coordinateLabel('pelvis_tx')).toBe('Pelvis tx');
    expect(coordinateLabel('x')).toBe('X');
  });
});

describe('defaultPlotted', () => {
  it("plots arm26's shoulder and elbow", () => {
    const info = modelInfo(readModelText(ARM26, 'arm26.osim'), 'arm26.osim', null, []);
    expect(defaultPlotted(info)).toEqual(['r_shoulder_elev', 'r_elbow_flex']);
  });

  it("plots gait2354's hip flexion, knee and ankle on both sides, as gait2392's strip does", () => {
    expect(defaultPlotted(fixture('gait2354_simbody'))).toEqual([
      'hip_flexion_r',
      'hip_flexion_l',
      'knee_angle_r',
      'knee_angle_l',
      'ankle_angle_r',
      'ankle_angle_l',
    ]);
  });

  it("skips the patellae's coupled coordinates of Rajagopal's walking model (33 coordinates)", () => {
    const info = fixture('subject_walk_scaled');
    expect(info.coordinates).toHaveLength(33);
    const plotted = defaultPlotted(info);
    expect(plotted).toHaveLength(DEFAULT_PLOTTED);
    expect(plotted).toEqual([
      'hip_flexion_r',
      'hip_flexion_l',
      'knee_angle_r',
      'knee_angle_l',
      'ankle_angle_r',
      'ankle_angle_l',
    ]);
  });

  it("plots the tug of war's one translation", () => {
    expect(defaultPlotted(fixture('Tug_of_War'))).toEqual(['block_tz']);
  });

  it('leaves out locked coordinates; with no muscles, the free coordinates up to the default count', () => {
    const coordinate = (name: string, locked = false) => ({
      name,
      joint: name,
      motionType: 'rotational' as const,
      range: [-1, 1] as const,
      locked,
      dependent: false,
    });
    const info: ModelInfo = {
      name: 'm.osim',
      muscles: [],
      coordinates: ['a', 'b', 'c', 'd', 'e', 'f', 'g', 'h'].map((n) => coordinate(n, n === 'b')),
      bodies: [],
      actuators: [],
      muscleClasses: [],
      contactShapes: [],
      floats: false,
      pelvis: null,
      warnings: [],
    };
    expect(defaultPlotted(info)).toEqual(['a', 'c', 'd', 'e', 'f', 'g']);
  });
});

describe('plotSeries', () => {
  const coordinates = [
    { name: 'pelvis_ty', motionType: 'translational' as const },
    { name: 'hip_flexion_r', motionType: 'rotational' as const },
    { name: 'knee_angle_r', motionType: 'rotational' as const },
    { name: 'hip_flexion_l', motionType: 'rotational' as const },
    { name: 'knee_angle_l', motionType: 'rotational' as const },
  ];

  it('puts the two sides of a coordinate together, right first, one colour a pair, the left dashed', () => {
    const lines = plotSeries(coordinates, ['knee_angle_l', 'hip_flexion_l', 'hip_flexion_r', 'pelvis_ty']);
    expect(lines.map((l) => [l.name, l.label, l.colour, l.dash, l.unit])).toEqual([
      ['pelvis_ty', 'Pelvis ty', OKABE_ITO.orange, undefined, 'm'],
      ['hip_flexion_r', 'Hip flexion R', OKABE_ITO.skyBlue, undefined, 'deg'],
      ['hip_flexion_l', 'Hip flexion L', OKABE_ITO.skyBlue, LEFT_DASH, 'deg'],
      ['knee_angle_l', 'Knee angle L', OKABE_ITO.reddishPurple, LEFT_DASH, 'deg'],
    ]);
  });

  it('leaves out names the model lacks', () => {
    expect(plotSeries(coordinates, ['nope', 'knee_angle_r']).map((l) => l.name)).toEqual(['knee_angle_r']);
  });

  it('no two lines alike: past the seven colours the lines are dotted', () => {
    const many = Array.from({ length: 9 }, (_, i) => ({ name: `q${i}`, motionType: 'rotational' as const }));
    const lines = plotSeries(
      many,
      many.map((c) => c.name),
    );
    expect(new Set(lines.map((l) => `${l.colour} ${JSON.stringify(l.dash)}`)).size).toBe(9);
    expect(lines[7]!.colour).toBe(PLOT_COLOURS[0]);
  });
});
