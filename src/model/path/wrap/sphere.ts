// WrapSphere::wrapLine of OpenSim 4.6 (opensim-core OpenSim/Simulation/Wrap/WrapSphere.cpp): one path
// segment p1-p2 over a sphere of radius r centred on its frame's origin. Own code after OpenSim's steps: the
// segment must cross the sphere; tangent point candidates in the plane of p1, p2 and the centre; the pair
// closest in angle, or for a quadrant the pair on its side; the great-circle arc between them. OpenSim's
// far-side arc is -(2 pi - angle) long (a negative length), and this keeps it so.
import { acos, asin, cos, sin } from '../../math/libm.ts';
import {
  INSIDE_RADIUS,
  MANDATORY_WRAP,
  NO_WRAP,
  WRAPPED,
  type WrapAction,
  type WrapResult,
} from './result.ts';
import { copy, cross, dot, norm, type V3, v3 } from './vec.ts';
import { closestPointOnLine, dsign, normalizeOrZero } from './wrapMath.ts';

/** WrapSphere.cpp: surface points every 0.002 m. */
const SURFACE_STEP = 0.002;
const DEG = Math.PI / 180;

export interface SphereShape {
  radius: number;
  wrapAxis: number;
  wrapSign: number;
}

const ORIGIN = new Float64Array(3);
const p1m = v3();
const p2m = v3();
const ri = v3();
const mp = v3();
const p1p2 = v3();
const np2 = v3();
const hp2 = v3();
const n = v3();
const y = v3();
const z = v3();
const r1a = v3();
const r1b = v3();
const r2a = v3();
const r2b = v3();
const r1am = v3();
const r1bm = v3();
const r2am = v3();
const r2bm = v3();
const mm = v3();
const wrapaxis = v3();
const sumMusc = v3();
const sumR = v3();
const r1n = v3();
const r2n = v3();
const axis = v3();
const rot = v3();

/**
 * The two tangent points from `p` (distance |pm| from the centre) in the plane of normal n: p + |pm| cos(a)
 * times the direction to the centre turned by +-a about n, a = asin(r / |pm|) (WrapSphere.cpp's ra * ~rrx).
 */
function candidates(radius: number, p: V3, pmNorm: number, ra: V3, rb: V3): void {
  for (let i = 0; i < 3; i++) y[i] = ORIGIN[i]! - p[i]!;
  normalizeOrZero(y, y);
  cross(z, n, y);
  const a = asin(radius / pmNorm);
  const c = cos(a);
  const s = sin(a);
  // column 1 of [n y z] * Rx(a)^T is c y - s z; of Rx(-a)^T, c y + s z
  const k = pmNorm * c;
  for (let i = 0; i < 3; i++) {
    ra[i] = p[i]! + (y[i]! * c + z[i]! * -s) * k;
    rb[i] = p[i]! + (y[i]! * c + z[i]! * s) * k;
  }
}

export function wrapSphere(shape: SphereShape, p1: V3, p2: V3, result: WrapResult): WrapAction {
  const radius = shape.radius;
  const wrapAxis = shape.wrapAxis;
  const wrapSign = shape.wrapSign;
  let returnCode: WrapAction = WRAPPED;
  let farSideWrap = false;
  result.clearSurface();
  for (let i = 0; i < 3; i++) {
    p1m[i] = p1[i]! - ORIGIN[i]!;
    p2m[i] = p2[i]! - ORIGIN[i]!;
    ri[i] = p1[i]! - p2[i]!;
    mp[i] = ORIGIN[i]! - p2[i]!;
    p1p2[i] = p1[i]! - p2[i]!;
  }
  const p1mNorm = norm(p1m);
  const p2mNorm = norm(p2m);
  if (p1mNorm < radius || p2mNorm < radius) return INSIDE_RADIUS;

  const a = dot(ri, ri);
  const b = -2.0 * dot(mp, ri);
  const c = dot(mp, mp) - radius * radius;
  const disc = b * b - 4.0 * a * c;
  if (disc < 0.0) {
    result.wrapPathLength = 0.0;
    return NO_WRAP;
  }
  const l1 = (-b + Math.sqrt(disc)) / (2.0 * a);
  const l2 = (-b - Math.sqrt(disc)) / (2.0 * a);
  if (!(0.0 < l1 && l1 < 1.0) || !(0.0 < l2 && l2 < 1.0) || l1 < l2) {
    result.wrapPathLength = 0.0;
    return NO_WRAP;
  }

  normalizeOrZero(p1p2, p1p2);
  normalizeOrZero(np2, p2m);
  cross(hp2, p1p2, np2);

  const r1 = result.r1;
  const r2 = result.r2;
  if (norm(hp2) >= 0.00001) {
    normalizeOrZero(n, hp2);
    candidates(radius, p1, p1mNorm, r1a, r1b);
    candidates(radius, p2, p2mNorm, r2a, r2b);
    normalizeOrZero(r1am, r1a);
    normalizeOrZero(r1bm, r1b);
    normalizeOrZero(r2am, r2a);
    normalizeOrZero(r2bm, r2b);
    const j1 = dot(r1am, r2am);
    const j2 = dot(r1am, r2bm);
    const j3 = dot(r1bm, r2am);
    const j4 = dot(r1bm, r2bm);
    // r11, r22: the candidates not chosen (the flip below takes them)
    let r11: V3;
    let r22: V3;
    if (j1 > j2 && j1 > j3 && j1 > j4) {
      copy(r1, r1a);
      copy(r2, r2a);
      r11 = r1b;
      r22 = r2b;
    } else if (j2 > j3 && j2 > j4) {
      copy(r1, r1a);
      copy(r2, r2b);
      r11 = r1b;
      r22 = r2a;
    } else if (j3 > j4) {
      copy(r1, r1b);
      copy(r2, r2a);
      r11 = r1a;
      r22 = r2b;
    } else {
      copy(r1, r1b);
      copy(r2, r2b);
      r11 = r1a;
      r22 = r2a;
    }

    if (wrapSign !== 0) {
      const s1 = dsign(p1[wrapAxis]!);
      const s2 = dsign(p2[wrapAxis]!);
      if (s1 === wrapSign || s2 === wrapSign) {
        let tt = closestPointOnLine(ORIGIN, p1, p1p2, mm);
        tt = -tt; // p1p2 points from p2 to p1
        let d2 = 0;
        for (let i = 0; i < 3; i++) {
          const e = ORIGIN[i]! - mm[i]!;
          d2 += e * e;
        }
        if (d2 < radius * radius && tt > 0.0 && tt < 1.0) returnCode = MANDATORY_WRAP;
        else if (s1 !== s2 && dsign(mm[wrapAxis]!) !== wrapSign) returnCode = WRAPPED;
        else return NO_WRAP;
      }
      if (s1 !== wrapSign || s2 !== wrapSign) {
        for (let i = 0; i < 3; i++) wrapaxis[i] = i === wrapAxis ? wrapSign : 0.0;
        for (let i = 0; i < 3; i++) sumMusc[i] = ORIGIN[i]! - p1[i]! + (ORIGIN[i]! - p2[i]!);
        normalizeOrZero(sumMusc, sumMusc);
        if (dot(r1am, sumMusc) > dot(r1bm, sumMusc)) {
          copy(r1, r1a);
          r11 = r1b;
        } else {
          copy(r1, r1b);
          r11 = r1a;
        }
        if (dot(r2am, sumMusc) > dot(r2bm, sumMusc)) {
          copy(r2, r2a);
          r22 = r2b;
        } else {
          copy(r2, r2b);
          r22 = r2a;
        }
        for (let i = 0; i < 3; i++) sumMusc[i] = r1[i]! - p1[i]! + (r2[i]! - p2[i]!);
        normalizeOrZero(sumMusc, sumMusc);
        if (dot(sumMusc, wrapaxis) < 0.0) {
          copy(r1, r11);
          copy(r2, r22);
        }
        for (let i = 0; i < 3; i++) {
          sumMusc[i] = r1[i]! - p1[i]! + (r2[i]! - p2[i]!);
          sumR[i] = r1[i]! - ORIGIN[i]! + (r2[i]! - ORIGIN[i]!);
        }
        if (dot(sumR, sumMusc) < 0.0) farSideWrap = true;
      }
    }
  } else {
    // OpenSim falls through to its arc with the previous wrap's r1, r2, which it has scaled by a NaN
    // factor: the arc is NaN long and never the best wrap.
    r1.fill(Number.NaN);
    r2.fill(Number.NaN);
  }

  // the arc from r1 to r2
  normalizeOrZero(r1n, r1);
  normalizeOrZero(r2n, r2);
  let angle = acos(dot(r1n, r2n));
  if (farSideWrap) angle = -(2 * Math.PI - angle);
  result.wrapPathLength = radius * angle;
  cross(axis, r1n, r2n);
  normalizeOrZero(axis, axis);
  let numWrapSegments = Math.trunc(result.wrapPathLength / SURFACE_STEP);
  if (numWrapSegments < 1) numWrapSegments = 1;
  result.appendSurface(r1[0]!, r1[1]!, r1[2]!);
  // OpenSim's interior points (display only): r1 turned about the axis by angle (i+1)/(N-1) in degrees
  for (let i = 0; i < numWrapSegments - 2; i++) {
    const wangle = ((angle * (i + 1)) / (numWrapSegments - 1)) * DEG;
    rotateTransposed(axis, wangle, r1, rot);
    result.appendSurface(rot[0]!, rot[1]!, rot[2]!);
  }
  result.appendSurface(r2[0]!, r2[1]!, r2[2]!);
  return returnCode;
}

/** ~R * v for R the rotation by `angle` about the unit `axis` (Rodrigues), i.e. v turned by -angle. */
function rotateTransposed(ax: V3, angle: number, v: V3, outV: V3): void {
  const c = cos(-angle);
  const s = sin(-angle);
  const k = ax[0]! * v[0]! + ax[1]! * v[1]! + ax[2]! * v[2]!;
  const cx = ax[1]! * v[2]! - ax[2]! * v[1]!;
  const cy = ax[2]! * v[0]! - ax[0]! * v[2]!;
  const cz = ax[0]! * v[1]! - ax[1]! * v[0]!;
  outV[0] = v[0]! * c + cx * s + ax[0]! * k * (1 - c);
  outV[1] = v[1]! * c + cy * s + ax[1]! * k * (1 - c);
  outV[2] = v[2]! * c + cz * s + ax[2]! * k * (1 - c);
}
