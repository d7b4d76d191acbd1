import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { SimmSpline } from '../../../src/model/function/simmSpline.ts';
import { forwardKinematics } from '../../../src/model/kinematics/forward.ts';
import { inverse, transformPoint } from '../../../src/model/math/transform.ts';
import { coordinatesCrossing, musclesCrossing } from '../../../src/model/path/crossing.ts';
import {
  lengtheningSpeed,
  lengthGradient,
  momentArms,
  mtuLength,
  musclePath,
} from '../../../src/model/path/geometry.ts';
import type { Model } from '../../../src/model/schema.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();

function pointNames(muscle: string, q: Record<string, number>): string[] {
  return musclePath(model, muscle, forwardKinematics(model, q), q).map((p) => p.name);
}

/** Every coordinate uniform in its range (pelvis translations kept near standing). */
function arbitraryPose(m: Model) {
  return fc.record(
    Object.fromEntries(
      m.coordinates.map((c) => {
        const [lo, hi] =
          c.motionType === 'translational' ? [c.defaultValue - 0.2, c.defaultValue + 0.2] : c.range;
        return [c.name, fc.double({ min: lo, max: hi, noNaN: true })];
      }),
    ) as Record<string, fc.Arbitrary<number>>,
  );
}

describe('conditional path points', () => {
  // semimem_r-P2: on the tibia while knee_angle_r is in [-0.558505, 0.174533] (gait2392 .osim).
  it('are on while their coordinate is inside the range, ends included (OpenSim widens by 1e-5)', () => {
    expect(pointNames('semimem_r', { knee_angle_r: -0.3 })).toContain('semimem_r-P2');
    expect(pointNames('semimem_r', { knee_angle_r: -0.558505 })).toContain('semimem_r-P2');
    expect(pointNames('semimem_r', { knee_angle_r: 0.174533 })).toContain('semimem_r-P2');
    expect(pointNames('semimem_r', { knee_angle_r: -0.558505 - 0.9e-5 })).toContain('semimem_r-P2');
    expect(pointNames('semimem_r', { knee_angle_r: 0.174533 + 0.9e-5 })).toContain('semimem_r-P2');
  });

  it('are off outside the range, and the length then skips them', () => {
    expect(pointNames('semimem_r', { knee_angle_r: -0.558505 - 1.1e-5 })).not.toContain('semimem_r-P2');
    expect(pointNames('semimem_r', { knee_angle_r: -1.2 })).toEqual(['semimem_r-P1', 'semimem_r-P3']);
    const q = { knee_angle_r: -1.2 };
    const [a, b] = musclePath(model, 'semimem_r', forwardKinematics(model, q), q);
    const straight = Math.hypot(
      a!.location.x - b!.location.x,
      a!.location.y - b!.location.y,
      a!.location.z - b!.location.z,
    );
    expect(mtuLength(model, 'semimem_r', q)).toBeCloseTo(straight, 15);
  });

  it('switch the quadriceps wrap points in as the knee flexes past their range ends', () => {
    expect(pointNames('vas_lat_r', { knee_angle_r: -0.5 })).not.toContain('vas_lat_r-P3');
    expect(pointNames('vas_lat_r', { knee_angle_r: -1.3 })).toContain('vas_lat_r-P3');
    expect(pointNames('vas_lat_r', { knee_angle_r: -1.3 })).not.toContain('vas_lat_r-P4');
    expect(pointNames('vas_lat_r', { knee_angle_r: -2.0 })).toContain('vas_lat_r-P4');
  });
});

describe('moving path points', () => {
  it('sit where their splines put them in the tibia frame', () => {
    const point = model.muscles
      .find((m) => m.name === 'rect_fem_r')!
      .path.find((p) => p.name === 'rect_fem_r-P3')!;
    if (point.type !== 'moving') throw new Error('rect_fem_r-P3 should be a MovingPathPoint');
    const spline = (f: typeof point.x.function) => {
      if (f.type !== 'simmSpline') throw new Error('expected a spline');
      return new SimmSpline(f.x, f.y);
    };
    const [sx, sy, sz] = [spline(point.x.function), spline(point.y.function), spline(point.z.function)];
    for (const knee of [-2.0, -1.1, -0.2, 0, 0.1]) {
      const q = { knee_angle_r: knee, hip_flexion_r: 0.3 };
      const poses = forwardKinematics(model, q);
      const p3 = musclePath(model, 'rect_fem_r', poses, q).find((p) => p.name === 'rect_fem_r-P3')!;
      const inTibia = transformPoint(inverse(poses.tibia_r!), p3.location);
      expect(inTibia.x).toBeCloseTo(sx.value(knee), 14);
      expect(inTibia.y).toBeCloseTo(sy.value(knee), 14);
      expect(inTibia.z).toBeCloseTo(sz.value(knee), 14);
    }
  });
});

describe('moment arms', () => {
  it('equal -dL/dq by central difference away from conditional switches and range bounds', () => {
    const h = 1e-6;
    let compared = 0;
    const ranges = new Map(model.coordinates.map((c) => [c.name, c.range]));
    fc.assert(
      fc.property(arbitraryPose(model), (q) => {
        for (const m of model.muscles) {
          const arms = momentArms(model, m, q);
          for (const [c, r] of Object.entries(arms)) {
            const plus = { ...q, [c]: q[c]! + h };
            const minus = { ...q, [c]: q[c]! - h };
            // Moving points stop at their coordinate's range bound (OpenSim's rule, point.ts): a kink there.
            const [lo, hi] = ranges.get(c)!;
            if (minus[c]! < lo || plus[c]! > hi) continue;
            const names = pointNames(m.name, q).join();
            if (pointNames(m.name, plus).join() !== names || pointNames(m.name, minus).join() !== names)
              continue;
            const fd = -(mtuLength(model, m, plus) - mtuLength(model, m, minus)) / (2 * h);
            expect(Math.abs(r - fd), `${m.name} about ${c}`).toBeLessThan(1e-8);
            compared++;
          }
        }
      }),
      { seed: 2392, numRuns: 6 },
    );
    expect(compared).toBeGreaterThan(1000);
  });

  it('are reported for exactly the crossing coordinates, and dL/dq is zero for the others', () => {
    const q = { hip_flexion_r: 0.5, knee_angle_r: -0.8, ankle_angle_r: 0.1 };
    for (const m of model.muscles) {
      const crossing = coordinatesCrossing(model, m);
      expect(Object.keys(momentArms(model, m, q))).toEqual(crossing);
      const others = model.coordinates.map((c) => c.name).filter((c) => !crossing.includes(c));
      for (const [c, g] of Object.entries(lengthGradient(model, m, q, others))) {
        expect(Math.abs(g), `${m.name} d/d${c}`).toBeLessThan(1e-14);
      }
    }
  });
});

describe('lengthening speed', () => {
  it('is dL/dt along a coordinate trajectory (central difference in time)', () => {
    const q = {
      hip_flexion_r: 0.4,
      hip_adduction_r: -0.1,
      knee_angle_r: -0.9,
      ankle_angle_r: 0.2,
      pelvis_tilt: 0.1,
    };
    const qdot = {
      hip_flexion_r: 1.5,
      hip_adduction_r: 0.4,
      knee_angle_r: -2,
      ankle_angle_r: 1,
      pelvis_tilt: -0.5,
    };
    const at = (t: number) =>
      Object.fromEntries(Object.entries(q).map(([c, v]) => [c, v + t * qdot[c as keyof typeof qdot]]));
    const h = 1e-6;
    for (const m of ['sar_r', 'rect_fem_r', 'vas_int_r', 'med_gas_r', 'glut_max2_r', 'soleus_r']) {
      const fd = (mtuLength(model, m, at(h)) - mtuLength(model, m, at(-h))) / (2 * h);
      expect(lengtheningSpeed(model, m, q, qdot), m).toBeCloseTo(fd, 7);
    }
    expect(lengtheningSpeed(model, 'soleus_r', q, {})).toBe(0);
  });
});

describe('crossing coordinates', () => {
  it('follow the bodies a path spans, plus moving and conditional point coordinates', () => {
    expect(coordinatesCrossing(model, 'sar_r')).toEqual([
      'hip_flexion_r',
      'hip_adduction_r',
      'hip_rotation_r',
      'knee_angle_r',
    ]);
    expect(coordinatesCrossing(model, 'soleus_r')).toEqual(['ankle_angle_r', 'subtalar_angle_r']);
    expect(coordinatesCrossing(model, 'vas_lat_l')).toEqual(['knee_angle_l']);
    expect(coordinatesCrossing(model, 'ercspn_r')).toEqual([
      'lumbar_extension',
      'lumbar_bending',
      'lumbar_rotation',
    ]);
    const knee = musclesCrossing(model, 'knee_angle_r');
    expect(knee).toContain('vas_med_r');
    expect(knee).toContain('med_gas_r');
    expect(knee).not.toContain('soleus_r');
    expect(knee.every((m) => m.endsWith('_r'))).toBe(true);
    expect(musclesCrossing(model, 'pelvis_tx')).toEqual([]);
    expect(() => musclesCrossing(model, 'nope')).toThrow(/unknown coordinate/);
  });
});
