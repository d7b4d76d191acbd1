// Geometry helpers of OpenSim 4.6's wrapping code, ported from OpenSim/Simulation/Wrap/WrapMath.cpp and
// WrapMath.h (opensim-core), with its constants from OpenSim/Common/SimmMacros.h. Same operations in the
// same order, so the doubles follow OpenSim's closely.
import { dot, norm, scale, sub, type V3, v3 } from './vec.ts';

/** SimTK::Eps (double machine epsilon). */
export const EPS = 2.220446049250313e-16;
/** SimmMacros.h ROUNDOFF_ERROR, used by EQUAL_WITHIN_ERROR. */
export const ROUNDOFF_ERROR = 0.0000000000002;
/** WrapMath.cpp LINE_EPSILON. */
const LINE_EPSILON = 0.00001;

/** SimmMacros.h DSIGN: +1 for a >= 0, else -1. */
export function dsign(a: number): number {
  return a >= 0 ? 1 : -1;
}

export function equalWithinError(a: number, b: number): boolean {
  return Math.abs(a - b) <= ROUNDOFF_ERROR;
}

/** WrapMath::NormalizeOrZero: out = a / |a| (by the reciprocal) or zero below SimTK::Eps; returns |a|. */
export function normalizeOrZero(out: V3, a: V3): number {
  const mag = norm(a);
  if (mag >= EPS) scale(out, a, 1.0 / mag);
  else {
    out[0] = 0;
    out[1] = 0;
    out[2] = 0;
  }
  return mag;
}

/**
 * normalizeOrZero without the magnitude: the same doubles in out, and a call that returns nothing boxes no
 * double (wrapCylinder is too large for V8 to inline its helpers into, and a double returned from a call it
 * does not inline is a new heap number).
 */
export function unitOrZero(out: V3, a: V3): void {
  const mag = norm(a);
  if (mag >= EPS) scale(out, a, 1.0 / mag);
  else {
    out[0] = 0;
    out[1] = 0;
    out[2] = 0;
  }
}

const t1 = v3();
const t2 = v3();
const t3 = v3();

/** WrapMath::CalcDistanceSquaredPointToLine. */
export function distanceSquaredPointToLine(point: V3, linePt: V3, line: V3): number {
  const p = sub(t1, linePt, point);
  const ln = norm(line);
  t2[0] = line[0]! / ln;
  t2[1] = line[1]! / ln;
  t2[2] = line[2]! / ln;
  const d = dot(p, t2);
  t3[0] = p[0]! - d * t2[0]!;
  t3[1] = p[1]! - d * t2[1]!;
  t3[2] = p[2]! - d * t2[2]!;
  return dot(t3, t3);
}

/**
 * WrapMath::GetClosestPointOnLineToPoint: the point of the line (linePt + t line) closest to pt into
 * `closest`; returns t (in units of |line|).
 */
export function closestPointOnLine(pt: V3, linePt: V3, line: V3, closest: V3): number {
  const a = sub(t1, pt, linePt);
  const mag = normalizeOrZero(a, a);
  const mag2 = normalizeOrZero(t2, line);
  const t = dot(a, t2) * mag;
  closest[0] = linePt[0]! + t * t2[0]!;
  closest[1] = linePt[1]! + t * t2[1]!;
  closest[2] = linePt[2]! + t * t2[2]!;
  return t / mag2;
}

/**
 * closestPointOnLine for a line direction that normalizeOrZero leaves as it is, bit for bit (a unit axis such
 * as (0, 0, 1)): the same doubles without normalizing the direction again (its magnitude 1 divides t exactly).
 */
export function closestPointOnUnitLine(pt: V3, linePt: V3, unitLine: V3, closest: V3): number {
  // sub, normalizeOrZero and dot written out on scalars: the same operations in the same order
  let ax = pt[0]! - linePt[0]!;
  let ay = pt[1]! - linePt[1]!;
  let az = pt[2]! - linePt[2]!;
  const mag = Math.sqrt(ax * ax + ay * ay + az * az);
  if (mag >= EPS) {
    const s = 1.0 / mag;
    ax *= s;
    ay *= s;
    az *= s;
  } else {
    ax = 0;
    ay = 0;
    az = 0;
  }
  const ux = unitLine[0]!;
  const uy = unitLine[1]!;
  const uz = unitLine[2]!;
  const t = (ax * ux + ay * uy + az * uz) * mag;
  const lx = linePt[0]!;
  const ly = linePt[1]!;
  const lz = linePt[2]!;
  closest[0] = lx + t * ux;
  closest[1] = ly + t * uy;
  closest[2] = lz + t * uz;
  return t;
}

/** The parameters IntersectLines found (s along p1->p2, t along p3->p4, both in units of the segments). */
export const lines = { s: 0, t: 0 };

/**
 * WrapMath::IntersectLines: the closest points of the lines p1->p2 (into pInt1) and p3->p4 (into pInt2);
 * their parameters in `lines`. Returns false (parameters NaN) for parallel lines.
 */
export function intersectLines(p1: V3, p2: V3, p3: V3, p4: V3, pInt1: V3, pInt2: V3): boolean {
  // sub, normalizeOrZero, cross, dot and det3 written out on scalars: the same operations in the same order
  const p1x = p1[0]!;
  const p1y = p1[1]!;
  const p1z = p1[2]!;
  const p3x = p3[0]!;
  const p3y = p3[1]!;
  const p3z = p3[2]!;
  let v1x = p2[0]! - p1x;
  let v1y = p2[1]! - p1y;
  let v1z = p2[2]! - p1z;
  const mag1 = Math.sqrt(v1x * v1x + v1y * v1y + v1z * v1z);
  if (mag1 >= EPS) {
    const k = 1.0 / mag1;
    v1x *= k;
    v1y *= k;
    v1z *= k;
  } else {
    v1x = 0;
    v1y = 0;
    v1z = 0;
  }
  let v2x = p4[0]! - p3x;
  let v2y = p4[1]! - p3y;
  let v2z = p4[2]! - p3z;
  const mag2 = Math.sqrt(v2x * v2x + v2y * v2y + v2z * v2z);
  if (mag2 >= EPS) {
    const k = 1.0 / mag2;
    v2x *= k;
    v2y *= k;
    v2z *= k;
  } else {
    v2x = 0;
    v2y = 0;
    v2z = 0;
  }
  const cx = v1y * v2z - v1z * v2y;
  const cy = v1z * v2x - v1x * v2z;
  const cz = v1x * v2y - v1y * v2x;
  const denom = cx * cx + cy * cy + cz * cz;
  if (equalWithinError(denom, 0.0)) {
    lines.s = Number.NaN;
    lines.t = Number.NaN;
    return false;
  }
  const m0 = p3x - p1x;
  const m1 = p3y - p1y;
  const m2 = p3z - p1z;
  let t = (m0 * (v1y * cz - v1z * cy) - m1 * (v1x * cz - v1z * cx) + m2 * (v1x * cy - v1y * cx)) / denom;
  pInt2[0] = p3x + t * v2x;
  pInt2[1] = p3y + t * v2y;
  pInt2[2] = p3z + t * v2z;
  let s = (m0 * (v2y * cz - v2z * cy) - m1 * (v2x * cz - v2z * cx) + m2 * (v2x * cy - v2y * cx)) / denom;
  pInt1[0] = p1x + s * v1x;
  pInt1[1] = p1y + s * v1y;
  pInt1[2] = p1z + s * v1z;
  s /= mag1;
  t /= mag2;
  lines.s = s;
  lines.t = t;
  return true;
}

/** WrapMath::IntersectLineSegPlane: where the segment pt1->pt2 meets the plane n.x + d = 0, into `inter`. */
export function intersectLineSegPlane(pt1: V3, pt2: V3, plane: V3, d: number, inter: V3): boolean {
  const vx = pt2[0]! - pt1[0]!;
  const vy = pt2[1]! - pt1[1]!;
  const vz = pt2[2]! - pt1[2]!;
  const dotprod = vx * plane[0]! + vy * plane[1]! + vz * plane[2]!;
  if (Math.abs(dotprod) < LINE_EPSILON) return false;
  const t = (-d - plane[0]! * pt1[0]! - plane[1]! * pt1[1]! - plane[2]! * pt1[2]!) / dotprod;
  if (t < -LINE_EPSILON || t > 1.0 + LINE_EPSILON) return false;
  inter[0] = pt1[0]! + t * vx;
  inter[1] = pt1[1]! + t * vy;
  inter[2] = pt1[2]! + t * vz;
  return true;
}
