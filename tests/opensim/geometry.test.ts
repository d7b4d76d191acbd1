// MTU lengths, moment arms and path points of all 86 leg muscles against OpenSim 4.6
// (tests/fixtures/opensim/geometry.json, written by scripts/reference/geometry.py), within the ranges and 0.2 rad
// past them (where OpenSim's MovingPathPoints stop at their coordinate's range: point.ts). The issue asked for
// 0.5 mm and 1 mm; the worst reached is under 1e-15 m, so the bounds are 1e-14 m.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { forwardKinematics } from '../../src/model/kinematics/forward.ts';
import { coordinatesCrossing } from '../../src/model/path/crossing.ts';
import { musclePath } from '../../src/model/path/geometry.ts';
import { poseReport } from '../../src/model/path/report.ts';
import { loadRepoModel } from '../helpers/model.ts';

interface FixtureMuscle {
  length: number;
  moment_arms: Record<string, number>;
  points: [number, number, number][];
}
interface Fixture {
  poses: { label: string; coordinates: Record<string, number>; muscles: Record<string, FixtureMuscle> }[];
}

const fixture = JSON.parse(
  readFileSync(fileURLToPath(new URL('../fixtures/opensim/geometry.json', import.meta.url)), 'utf8'),
) as Fixture;
const model = loadRepoModel();
const TRUNK = /^(ercspn|intobl|extobl)_/;
const legMuscles = model.muscles.filter((m) => !TRUNK.test(m.name));
const NAMED = ['hip_flexion', 'hip_adduction', 'hip_rotation', 'knee_angle', 'ankle_angle'];

const LENGTH_TOLERANCE = 1e-14;
const MOMENT_ARM_TOLERANCE = 1e-14;

interface Worst {
  error: number;
  where: string;
}

function compare(): { length: Worst; momentArm: Worst; point: Worst; count: number } {
  const worst = {
    length: { error: 0, where: '' },
    momentArm: { error: 0, where: '' },
    point: { error: 0, where: '' },
    count: 0,
  };
  for (const pose of fixture.poses) {
    const poses = forwardKinematics(model, pose.coordinates);
    // What the `geometry` CLI prints for this pose.
    const report = poseReport(model, pose.coordinates);
    for (const m of legMuscles) {
      const ref = pose.muscles[m.name];
      if (!ref) throw new Error(`fixture pose ${pose.label} lacks ${m.name}`);
      const e = Math.abs(report.muscles[m.name]!.length - ref.length);
      if (e > worst.length.error) worst.length = { error: e, where: `${m.name} at ${pose.label}` };
      const arms = report.muscles[m.name]!.moment_arms;
      for (const base of NAMED) {
        const c = `${base}_${m.side}`;
        const expected = ref.moment_arms[c];
        if (expected === undefined) throw new Error(`fixture lacks ${m.name} ${c}`);
        const ea = Math.abs((arms[c] ?? 0) - expected);
        worst.count++;
        if (ea > worst.momentArm.error)
          worst.momentArm = { error: ea, where: `${m.name} ${c} at ${pose.label}` };
      }
      const path = musclePath(model, m, poses, pose.coordinates);
      if (path.length !== ref.points.length) {
        worst.point = { error: Number.POSITIVE_INFINITY, where: `${m.name} point count at ${pose.label}` };
        continue;
      }
      path.forEach((p, i) => {
        const [x, y, z] = ref.points[i]!;
        const ep = Math.hypot(p.location.x - x, p.location.y - y, p.location.z - z);
        if (ep > worst.point.error)
          worst.point = { error: ep, where: `${m.name} point ${i} at ${pose.label}` };
      });
    }
  }
  return worst;
}

/** Every muscle (trunk ones too) at every coordinate the fixture records for it (7 leg or 3 lumbar ones). */
function compareAllRecorded(): Worst {
  let worst: Worst = { error: 0, where: '' };
  for (const pose of fixture.poses) {
    const report = poseReport(model, pose.coordinates);
    for (const m of model.muscles) {
      const ref = pose.muscles[m.name]!;
      const arms = report.muscles[m.name]!.moment_arms;
      for (const [c, expected] of Object.entries(ref.moment_arms)) {
        const e = Math.abs((arms[c] ?? 0) - expected);
        if (e > worst.error) worst = { error: e, where: `${m.name} ${c} at ${pose.label}` };
      }
    }
  }
  return worst;
}

const worst = compare();
const worstAll = compareAllRecorded();
const mm = (x: number) => `${(x * 1e3).toPrecision(3)} mm`;

describe(`gait2392 paths vs OpenSim 4.6: ${legMuscles.length} leg muscles x ${fixture.poses.length} poses`, () => {
  it('covers the 86 leg muscles at >= 30 poses', () => {
    expect(legMuscles).toHaveLength(86);
    expect(fixture.poses.length).toBeGreaterThanOrEqual(30);
  });

  it(`MTU length: worst ${mm(worst.length.error)} (${worst.length.where}) <= 1e-14 m`, () => {
    expect(worst.length.error, worst.length.where).toBeLessThanOrEqual(LENGTH_TOLERANCE);
  });

  it(`moment arms (${worst.count} values, 5 coordinates per muscle): worst ${mm(worst.momentArm.error)} (${worst.momentArm.where}) <= 1e-14 m`, () => {
    expect(worst.momentArm.error, worst.momentArm.where).toBeLessThanOrEqual(MOMENT_ARM_TOLERANCE);
  });

  it(`active path points in ground: same count, worst ${mm(worst.point.error)} (${worst.point.where})`, () => {
    expect(worst.point.error, worst.point.where).toBeLessThanOrEqual(LENGTH_TOLERANCE);
  });

  it(`all 92 muscles at every recorded coordinate (subtalar, mtp, lumbar too): worst ${mm(worstAll.error)} (${worstAll.where})`, () => {
    expect(worstAll.error, worstAll.where).toBeLessThanOrEqual(MOMENT_ARM_TOLERANCE);
  });

  it('crossing coordinates are exactly the recorded ones with a nonzero moment arm at some pose', () => {
    for (const m of model.muscles) {
      const recorded = Object.keys(fixture.poses[0]!.muscles[m.name]!.moment_arms);
      const nonzero = recorded.filter((c) =>
        fixture.poses.some((p) => Math.abs(p.muscles[m.name]!.moment_arms[c]!) > 1e-9),
      );
      const crossing = coordinatesCrossing(model, m).filter((c) => recorded.includes(c));
      expect(crossing, m.name).toEqual(nonzero);
    }
  });
});
