import { describe, expect, it } from 'vitest';
import { coordinatesCrossing } from '../../../src/model/path/crossing.ts';
import { momentArms, mtuLength } from '../../../src/model/path/geometry.ts';
import { geometryReport } from '../../../src/model/path/report.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();

describe('geometryReport (the geometry CLI output)', () => {
  const poses: Record<string, number>[] = [{}, { knee_angle_r: -1.5, hip_flexion_l: 0.8 }];
  const report = geometryReport(model, poses);

  it('has one entry per pose, every muscle, and every crossing coordinate', () => {
    expect(report).toHaveLength(2);
    for (const entry of report) {
      expect(Object.keys(entry.muscles)).toEqual(model.muscles.map((m) => m.name));
      for (const m of model.muscles) {
        expect(Object.keys(entry.muscles[m.name]!.moment_arms)).toEqual(coordinatesCrossing(model, m));
      }
    }
  });

  it('agrees with the single-muscle functions and survives JSON', () => {
    const q = poses[1]!;
    for (const name of ['rect_fem_r', 'iliacus_l', 'ercspn_l']) {
      expect(report[1]!.muscles[name]!.length).toBe(mtuLength(model, name, q));
      expect(report[1]!.muscles[name]!.moment_arms).toEqual(momentArms(model, name, q));
    }
    expect(JSON.parse(JSON.stringify(report))).toEqual(report);
    // Flexing the right knee stretches the right vasti; the left hip moves the left vasti only rigidly.
    expect(report[1]!.muscles.vas_lat_r!.length).toBeGreaterThan(report[0]!.muscles.vas_lat_r!.length + 0.03);
    expect(report[1]!.muscles.vas_lat_l!.length).toBeCloseTo(report[0]!.muscles.vas_lat_l!.length, 14);
  });
});
