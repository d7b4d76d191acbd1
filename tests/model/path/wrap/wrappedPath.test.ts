import { describe, expect, it } from 'vitest';
import type { PathWrap, WrapObject, WrapQuadrant } from '../../../../src/model/path/wrap/types.ts';
import { WrappedPath } from '../../../../src/model/path/wrap/wrappedPath.ts';

const R = 0.03;
const IDENTITY_POSES = new Float64Array([
  1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0,
]);
const frame = { body: 'ground', active: true, translation: [0, 0, 0], xyzBodyRotation: [0, 0, 0] } as const;
const wrapOf = (name: string): PathWrap => ({ wrapObject: name, method: 'hybrid', range: [-1, -1] });

function cylinder(quadrant: WrapQuadrant = 'all', active = true): WrapObject {
  return {
    kind: 'cylinder',
    name: 'c',
    ...frame,
    translation: [0, 0, 0],
    xyzBodyRotation: [0, 0, 0],
    quadrant,
    active,
    radius: R,
    length: 0.2,
  };
}

/** The planar wrap of two points in z = 0 around a circle of radius R about the origin, on the side of `side`. */
function planarLength(p1: [number, number], p2: [number, number], below: boolean): number {
  const d1 = Math.hypot(...p1);
  const d2 = Math.hypot(...p2);
  const a1 = Math.atan2(p1[1], p1[0]);
  const a2 = Math.atan2(p2[1], p2[0]);
  // tangent points: p1 on the left, p2 on the right; below turns through -pi/2, above through +pi/2
  const t1 = below ? a1 + Math.acos(R / d1) : a1 - Math.acos(R / d1) + 2 * Math.PI;
  const t2 = below ? a2 - Math.acos(R / d2) : a2 + Math.acos(R / d2);
  const arc = below ? t2 - t1 : t1 - t2;
  return Math.sqrt(d1 * d1 - R * R) + Math.sqrt(d2 * d2 - R * R) + R * arc;
}

const P1: [number, number] = [-0.1, -0.01];
const P2: [number, number] = [0.12, -0.015];
const points = new Float64Array([P1[0], P1[1], 0, P2[0], P2[1], 0]);

describe('WrappedPath', () => {
  it("wraps a segment in the plane of a cylinder's cross-section along the circle (quadrant all: the short side)", () => {
    const wp = new WrappedPath([{ pathWrap: wrapOf('c'), object: cylinder(), body: 0 }], [0, 1]);
    expect(wp.compute(points, null, IDENTITY_POSES)).toBeCloseTo(planarLength(P1, P2, true), 15);
    expect(Array.from(wp.current.subarray(0, wp.currentLength))).toEqual([0, -1, -2, 1]);
  });

  it('a quadrant sends the path round its side, even the long way', () => {
    const over = new WrappedPath([{ pathWrap: wrapOf('c'), object: cylinder('+y'), body: 0 }], [0, 1]);
    expect(over.compute(points, null, IDENTITY_POSES)).toBeCloseTo(planarLength(P1, P2, false), 15);
    const under = new WrappedPath([{ pathWrap: wrapOf('c'), object: cylinder('-y'), body: 0 }], [0, 1]);
    expect(under.compute(points, null, IDENTITY_POSES)).toBeCloseTo(planarLength(P1, P2, true), 15);
  });

  it('a sphere wraps the same plane along its great circle', () => {
    const sphere: WrapObject = {
      kind: 'sphere',
      name: 's',
      ...frame,
      translation: [0, 0, 0],
      xyzBodyRotation: [0, 0, 0],
      quadrant: 'all',
      radius: R,
    };
    const wp = new WrappedPath([{ pathWrap: wrapOf('s'), object: sphere, body: 0 }], [0, 1]);
    expect(wp.compute(points, null, IDENTITY_POSES)).toBeCloseTo(planarLength(P1, P2, true), 15);
  });

  it('an ellipsoid with equal semi-axes is that sphere, to its 1 mm chords', () => {
    const ellipsoid: WrapObject = {
      kind: 'ellipsoid',
      name: 'e',
      ...frame,
      translation: [0, 0, 0],
      xyzBodyRotation: [0, 0, 0],
      quadrant: 'all',
      dimensions: [R, R, R],
    };
    const wp = new WrappedPath([{ pathWrap: wrapOf('e'), object: ellipsoid, body: 0 }], [0, 1]);
    const l = wp.compute(points, null, IDENTITY_POSES);
    expect(l).toBeLessThan(planarLength(P1, P2, true));
    expect(l).toBeGreaterThan(planarLength(P1, P2, true) - 2e-6);
  });

  it('a segment that misses, an inactive wrap object and a range without the crossing segment stay straight', () => {
    const straight = Math.hypot(P2[0] - P1[0], P2[1] - P1[1]);
    const off = new WrappedPath([{ pathWrap: wrapOf('c'), object: cylinder('all', false), body: 0 }], [0, 1]);
    expect(off.compute(points, null, IDENTITY_POSES)).toBeCloseTo(straight, 15);
    const far = new Float64Array([P1[0], 0.05, 0, P2[0], 0.05, 0]);
    const miss = new WrappedPath([{ pathWrap: wrapOf('c'), object: cylinder(), body: 0 }], [0, 1]);
    expect(miss.compute(far, null, IDENTITY_POSES)).toBe(P2[0] - P1[0]);
    // three points; the wrap may use segment 2-3 only, and only segment 1-2 crosses the cylinder
    const three = new Float64Array([P1[0], P1[1], 0, P2[0], P2[1], 0, 0.12, 0.1, 0]);
    const ranged = new WrappedPath(
      [{ pathWrap: { ...wrapOf('c'), range: [2, 3] }, object: cylinder(), body: 0 }],
      [0, 0, 0],
    );
    expect(ranged.compute(three, null, IDENTITY_POSES)).toBeCloseTo(straight + Math.hypot(0, 0.115), 15);
    const whole = new WrappedPath([{ pathWrap: wrapOf('c'), object: cylinder(), body: 0 }], [0, 0, 0]);
    expect(whole.compute(three, null, IDENTITY_POSES)).toBeCloseTo(planarLength(P1, P2, true) + 0.115, 15);
  });

  it('skips inactive points', () => {
    const three = new Float64Array([P1[0], P1[1], 0, 0, 1, 0, P2[0], P2[1], 0]);
    const wp = new WrappedPath([{ pathWrap: wrapOf('c'), object: cylinder(), body: 0 }], [0, 0, 1]);
    expect(wp.compute(three, [true, false, true], IDENTITY_POSES)).toBeCloseTo(
      planarLength(P1, P2, true),
      15,
    );
  });

  it("gives unit forces where the path passes to another body, tangent points on the wrap object's body", () => {
    const wp = new WrappedPath([{ pathWrap: wrapOf('c'), object: cylinder(), body: 0 }], [1, 1]);
    wp.compute(points, null, IDENTITY_POSES);
    // point 1 (body 1) -> tangent points (body 0) -> point 2 (body 1): forces at all four
    expect(wp.forces()).toBe(4);
    expect(Array.from(wp.forceBody.subarray(0, 4))).toEqual([1, 0, 0, 1]);
    const f = wp.forceVector;
    expect(Math.hypot(f[0]!, f[1]!, f[2]!)).toBeCloseTo(1, 15);
    let net = 0;
    for (let i = 0; i < 3; i++) net += Math.abs(f[i]! + f[3 + i]! + f[6 + i]! + f[9 + i]!);
    expect(net).toBeLessThan(1e-15);
  });

  it.each([
    ['a headless cylinder wrap, unrefined', false],
    ['a refined cylinder wrap of a path with two wraps', true],
  ])('draws %s along the helix it measured, from r1 to r2 on the surface', (_, twoWraps) => {
    const lifted = new Float64Array([P1[0], P1[1], -0.02, P2[0], P2[1], 0.03]);
    // a second cylinder far off the path: the first then refines its tangent points (several wraps)
    const far: WrapObject = { ...cylinder(), name: 'd', translation: [1, 1, 1] };
    const wp = new WrappedPath(
      [
        { pathWrap: wrapOf('c'), object: cylinder(), body: 0 },
        ...(twoWraps ? [{ pathWrap: wrapOf('d'), object: far, body: 0 }] : []),
      ],
      [0, 1],
    );
    wp.compute(lifted, null, IDENTITY_POSES);
    const out = new Float64Array(3 * 100);
    const n = wp.surfacePoints(0, out);
    const r1 = wp.entryLocation(-1, new Float64Array(3));
    const r2 = wp.entryLocation(-2, new Float64Array(3));
    let polyline = 0;
    for (let k = 0; k < n; k++) {
      expect(Math.hypot(out[3 * k]!, out[3 * k + 1]!)).toBeCloseTo(R, 15);
      if (k > 0)
        polyline += Math.hypot(
          out[3 * k]! - out[3 * k - 3]!,
          out[3 * k + 1]! - out[3 * k - 2]!,
          out[3 * k + 2]! - out[3 * k - 1]!,
        );
    }
    for (let i = 0; i < 3; i++) {
      expect(out[i]).toBe(r1[i]);
      expect(out[3 * (n - 1) + i]).toBeCloseTo(r2[i]!, 15);
    }
    // chords of a helix turning dphi each fall short of it by at most dphi^2 / 24 of its length (dphi <= arc / R)
    const helix =
      wp.length -
      Math.hypot(r1[0]! - P1[0], r1[1]! - P1[1], r1[2]! + 0.02) -
      Math.hypot(r2[0]! - P2[0], r2[1]! - P2[1], r2[2]! - 0.03);
    expect(n).toBe(Math.ceil(helix / 0.002) + 1);
    expect(polyline).toBeLessThan(helix);
    const dphi = helix / R / (n - 1);
    expect(polyline).toBeGreaterThan(helix * (1 - (dphi * dphi) / 24));
    expect(wp.surfacePoints(0, new Float64Array(6))).toBe(2);
  });

  it("draws a sphere's far side the long way round, as OpenSim measures it (a negative arc length)", () => {
    const sphere: WrapObject = {
      kind: 'sphere',
      name: 's',
      ...frame,
      translation: [0, 0, 0],
      xyzBodyRotation: [0, 0, 0],
      quadrant: '+y',
      radius: R,
    };
    const d = 0.0226;
    const wp = new WrappedPath([{ pathWrap: wrapOf('s'), object: sphere, body: 0 }], [0, 1]);
    wp.compute(new Float64Array([-d, -d, 0, d, -d, 0.001]), null, IDENTITY_POSES);
    const arc = wp.wraps[0]!.wrapLength;
    expect(arc).toBeLessThan(-R * Math.PI);
    const out = new Float64Array(3 * 200);
    const n = wp.surfacePoints(0, out);
    expect(n).toBe(Math.ceil(-arc / 0.002) + 1);
    let polyline = 0;
    let over = 0;
    for (let k = 0; k < n; k++) {
      expect(Math.hypot(out[3 * k]!, out[3 * k + 1]!, out[3 * k + 2]!)).toBeCloseTo(R, 15);
      if (out[3 * k + 1]! > 0) over++;
      if (k > 0)
        polyline += Math.hypot(
          out[3 * k]! - out[3 * k - 3]!,
          out[3 * k + 1]! - out[3 * k - 2]!,
          out[3 * k + 2]! - out[3 * k - 1]!,
        );
    }
    expect(over / n).toBeGreaterThan(0.5);
    const dphi = -arc / R / (n - 1);
    expect(polyline).toBeLessThan(-arc);
    expect(polyline).toBeGreaterThan(-arc * (1 - (dphi * dphi) / 24));
  });
});
