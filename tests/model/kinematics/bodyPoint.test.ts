// The point-on-a-body helpers the forces share: a force at a ground point onto one wrench, torque about the
// body origin, the ground taking none; and the point velocity v + w x r.
import { describe, expect, it } from 'vitest';
import { addForceAt, addForceWithArm, pointVelocityInto } from '../../../src/model/kinematics/bodyPoint.ts';

// Body 0 at the ground's origin, body 1 at (1, 2, 3) (identity orientations: the arm is in ground either way).
const poses = new Float64Array([0, 0, 0, 0, 0, 0, 1, 1, 2, 3, 0, 0, 0, 1]);

describe('addForceAt', () => {
  it('adds the force and its torque about the body origin, r x F, to that body only', () => {
    const w = new Float64Array(12).fill(1);
    // r = (1, 3, 3) - (1, 2, 3) = (0, 1, 0); F = (0, 0, 2): r x F = (2, 0, 0).
    addForceAt(w, poses, 1, 1, 3, 3, 0, 0, 2);
    expect([...w]).toEqual([1, 1, 1, 1, 1, 1, 1, 1, 3, 3, 1, 1]);
  });

  it('adds nothing for the ground (body -1)', () => {
    const w = new Float64Array(12);
    addForceAt(w, poses, -1, 5, 6, 7, 1, 2, 3);
    expect([...w]).toEqual(new Array(12).fill(0));
  });
});

describe('addForceWithArm', () => {
  it('takes the arm as given: (F, r x F)', () => {
    const w = new Float64Array(6);
    addForceWithArm(w, 0, 1, 0, 0, 0, 3, 0);
    expect([...w]).toEqual([0, 3, 0, 0, 0, 3]);
  });

  it('with -F takes exactly the negation of what F adds (the two-body forces rely on it)', () => {
    const a = new Float64Array(6);
    const b = new Float64Array(6);
    const r = [0.1234567, -0.7654321, 0.333];
    const f = [12.345, 0.0067, -987.6];
    addForceWithArm(a, 0, r[0]!, r[1]!, r[2]!, f[0]!, f[1]!, f[2]!);
    addForceWithArm(b, 0, r[0]!, r[1]!, r[2]!, -f[0]!, -f[1]!, -f[2]!);
    for (let k = 0; k < 6; k++) expect(b[k]).toBe(-a[k]!);
  });
});

describe('pointVelocityInto', () => {
  it('is the origin velocity plus w x (P - origin), at the offset asked', () => {
    const v = new Float64Array([0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 2]);
    const out = new Float64Array(6).fill(9);
    // r = (1, 3, 3) - (1, 2, 3) = (0, 1, 0); w = (0, 0, 2): w x r = (-2, 0, 0).
    pointVelocityInto(poses, v, 1, 1, 3, 3, out, 3);
    expect([...out]).toEqual([9, 9, 9, -1, 0, 0]);
  });

  it('is 0 for the ground', () => {
    const out = new Float64Array(3).fill(9);
    pointVelocityInto(poses, new Float64Array(6), -1, 1, 2, 3, out, 0);
    expect([...out]).toEqual([0, 0, 0]);
  });
});
