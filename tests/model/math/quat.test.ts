import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import * as m3 from '../../../src/model/math/mat3.ts';
import * as quat from '../../../src/model/math/quat.ts';
import { compose, fromFrame, inverse, transformPoint } from '../../../src/model/math/transform.ts';
import { cross, dot, norm, normalize, vec3 } from '../../../src/model/math/vec3.ts';

const angle = fc.double({ min: -Math.PI, max: Math.PI, noNaN: true });
const axis = fc
  .tuple(
    fc.double({ min: -1, max: 1, noNaN: true }),
    fc.double({ min: -1, max: 1, noNaN: true }),
    fc.double({ min: -1, max: 1, noNaN: true }),
  )
  .filter(([x, y, z]) => Math.hypot(x, y, z) > 0.1)
  .map(([x, y, z]) => vec3(x, y, z));
const point = fc
  .tuple(
    fc.double({ min: -2, max: 2, noNaN: true }),
    fc.double({ min: -2, max: 2, noNaN: true }),
    fc.double({ min: -2, max: 2, noNaN: true }),
  )
  .map(([x, y, z]) => vec3(x, y, z));

function expectVec(
  a: { x: number; y: number; z: number },
  b: { x: number; y: number; z: number },
  digits = 12,
) {
  expect(a.x).toBeCloseTo(b.x, digits);
  expect(a.y).toBeCloseTo(b.y, digits);
  expect(a.z).toBeCloseTo(b.z, digits);
}

describe('vec3', () => {
  it('cross is orthogonal to its factors and follows the right hand', () => {
    expectVec(cross(vec3(1, 0, 0), vec3(0, 1, 0)), vec3(0, 0, 1));
    const c = cross(vec3(1, 2, 3), vec3(-2, 0.5, 1));
    expect(dot(c, vec3(1, 2, 3))).toBeCloseTo(0, 14);
    expect(norm(normalize(vec3(3, 4, 12)))).toBeCloseTo(1, 15);
    expect(() => normalize(vec3(0, 0, 0))).toThrow();
  });
});

describe('mat3 rotations', () => {
  it('fromAxisAngle turns x into y about z by a quarter turn, right-handed', () => {
    expectVec(m3.apply(m3.fromAxisAngle(vec3(0, 0, 2), Math.PI / 2), vec3(1, 0, 0)), vec3(0, 1, 0));
  });

  it('body-fixed X-Y-Z is Rx * Ry * Rz (the second turn is about the once-turned y)', () => {
    const R = m3.fromBodyFixedXYZ(Math.PI / 2, Math.PI / 2, 0);
    // Rx(90) carries y to z; the second turn is then about that new y (ground z): x goes to y.
    expectVec(
      m3.apply(R, vec3(1, 0, 0)),
      m3.apply(m3.fromAxisAngle(vec3(0, 0, 1), Math.PI / 2), vec3(1, 0, 0)),
    );
    expectVec(m3.apply(R, vec3(1, 0, 0)), vec3(0, 1, 0));
  });

  it('keeps the axis fixed and is orthonormal', () => {
    fc.assert(
      fc.property(axis, angle, (a, t) => {
        const R = m3.fromAxisAngle(a, t);
        expectVec(m3.apply(R, a), a);
        const I = m3.multiply(R, m3.transpose(R));
        m3.IDENTITY.forEach((v, i) => {
          expect(I[i]).toBeCloseTo(v, 13);
        });
      }),
      { seed: 1, numRuns: 100 },
    );
  });
});

describe('quaternions', () => {
  it('rotate as the matrix of the same axis and angle, and survive the matrix round trip', () => {
    fc.assert(
      fc.property(axis, angle, point, (a, t, p) => {
        const q = quat.fromAxisAngle(a, t);
        const R = m3.fromAxisAngle(a, t);
        expectVec(quat.rotate(q, p), m3.apply(R, p));
        quat.toMat3(q).forEach((v, i) => {
          expect(v).toBeCloseTo(R[i]!, 13);
        });
        expectVec(quat.rotate(quat.fromMat3(R), p), m3.apply(R, p));
      }),
      { seed: 2, numRuns: 200 },
    );
  });

  it('compose like matrices: (a * b) rotates by b first', () => {
    const a = quat.fromAxisAngle(vec3(0, 0, 1), 0.7);
    const b = quat.fromAxisAngle(vec3(1, 0, 0), -0.4);
    const p = vec3(0.3, -1, 2);
    expectVec(quat.rotate(quat.multiply(a, b), p), quat.rotate(a, quat.rotate(b, p)));
    expectVec(quat.rotate(quat.conjugate(a), quat.rotate(a, p)), p);
  });
});

describe('transforms', () => {
  it('compose, invert and read PhysicalOffsetFrames', () => {
    const f = fromFrame({ translation: [0.1, -0.2, 0.3], orientation: [0.2, -0.5, 1.1] });
    const g = fromFrame({ translation: [-1, 0, 2], orientation: [0, 0.3, 0] });
    const p = vec3(0.4, 0.5, -0.6);
    expectVec(transformPoint(compose(f, g), p), transformPoint(f, transformPoint(g, p)));
    expectVec(transformPoint(inverse(f), transformPoint(f, p)), p);
    // The translation is the frame origin in the body; the rotation is the body-fixed X-Y-Z sequence.
    expectVec(transformPoint(f, vec3(0, 0, 0)), vec3(0.1, -0.2, 0.3));
    expectVec(
      m3.apply(f.rotation, vec3(0, 0, 1)),
      m3.apply(m3.fromBodyFixedXYZ(0.2, -0.5, 1.1), vec3(0, 0, 1)),
    );
  });
});
