// A StationDefinedFrame's axes and rotation (src/model/osim/stationFrame.ts); its agreement with OpenSim 4.6 on
// whole models is tests/opensim/frames.test.ts.
import { describe, expect, it } from 'vitest';
import { stationDefinedFrame, stationFrameAxes } from '../../../src/model/osim/stationFrame.ts';

const det = (r: readonly number[]) =>
  r[0]! * (r[4]! * r[8]! - r[5]! * r[7]!) -
  r[1]! * (r[3]! * r[8]! - r[5]! * r[6]!) +
  r[2]! * (r[3]! * r[7]! - r[4]! * r[6]!);

describe('stationDefinedFrame', () => {
  const a = { x: 0.05, y: -0.2, z: 0.03 };
  const b = { x: -0.04, y: -0.25, z: 0.06 };
  const c = { x: 0.11, y: -0.21, z: -0.05 };
  const o = { x: 0.3, y: 0.1, z: -0.2 };

  it('is a rotation (orthonormal, right-handed) for all 24 pairs of signed axes, ab along its axis', () => {
    let pairs = 0;
    for (const s1 of ['+', '-'])
      for (const a1 of 'xyz')
        for (const s2 of ['+', '-'])
          for (const a2 of 'xyz') {
            if (a1 === a2) continue;
            pairs++;
            const t = stationDefinedFrame('f', a, b, c, o, `${s1}${a1}`, `${s2}${a2}`);
            const r = t.rotation;
            expect(Math.abs(det(r) - 1)).toBeLessThan(1e-15);
            for (let i = 0; i < 3; i++)
              for (let j = 0; j < 3; j++) {
                const dotIJ = r[i]! * r[j]! + r[3 + i]! * r[3 + j]! + r[6 + i]! * r[6 + j]!;
                expect(Math.abs(dotIJ - (i === j ? 1 : 0))).toBeLessThan(1e-15);
              }
            // Column `a1` of R is +-(B - A)/|B - A|.
            const k = 'xyz'.indexOf(a1);
            const l = Math.hypot(b.x - a.x, b.y - a.y, b.z - a.z);
            const sign = s1 === '-' ? -1 : 1;
            expect(r[k]! * sign).toBeCloseTo((b.x - a.x) / l, 15);
            expect(r[3 + k]! * sign).toBeCloseTo((b.y - a.y) / l, 15);
            expect(r[6 + k]! * sign).toBeCloseTo((b.z - a.z) / l, 15);
            expect(t.translation).toEqual(o);
          }
    expect(pairs).toBe(24);
  });

  it("falls back as OpenSim 4.6 does: +x for ab_axis, the next axis for ab_x_ac_axis (or one on ab_axis's)", () => {
    expect(stationFrameAxes('', '')).toEqual(stationFrameAxes('+x', '+y'));
    expect(stationFrameAxes('q', 'w')).toEqual(stationFrameAxes('+x', '+y'));
    expect(stationFrameAxes('-z', 'w')).toEqual(stationFrameAxes('-z', '+x'));
    expect(stationFrameAxes('y', '-y')).toEqual(stationFrameAxes('y', '+z'));
    expect(stationFrameAxes('Z', 'X')).toEqual(stationFrameAxes('+z', '+x'));
    // The third axis: the cross product of the first two.
    expect(stationFrameAxes('+x', '+z')[2]).toEqual({ axis: 1, sign: -1 });
    expect(stationFrameAxes('-y', '+x')[2]).toEqual({ axis: 2, sign: 1 });
  });

  it('refuses coinciding points and three points on a line', () => {
    expect(() => stationDefinedFrame('here', a, a, c, o, '+x', '+y')).toThrow('here: point_b is at point_a');
    expect(() => stationDefinedFrame('here', a, b, b, o, '+x', '+y')).toThrow('here: point_c is at point_b');
    const onLine = { x: 2 * b.x - a.x, y: 2 * b.y - a.y, z: 2 * b.z - a.z };
    expect(() => stationDefinedFrame('here', a, b, onLine, o, '+x', '+y')).toThrow('lie on one line');
  });
});
