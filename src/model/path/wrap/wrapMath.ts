// Geometry helpers of OpenSim 4.6's wrapping code, ported from OpenSim/Simulation/Wrap/WrapMath.cpp and
// WrapMath.h (opensim-core), with its constants from OpenSim/Common/SimmMacros.h. Same operations in the
// same order, so the doubles follow OpenSim's closely.
import { cross, dot, norm, scale, sub, type V3, v3 } from './vec.ts';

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
  const a = sub(t1, pt, linePt);
  const mag = normalizeOrZero(a, a);
  const t = dot(a, unitLine) * mag;
  closest[0] = linePt[0]! + t * unitLine[0]!;
  closest[1] = linePt[1]! + t * unitLine[1]!;
  closest[2] = linePt[2]! + t * unitLine[2]!;
  return t;
}

/** The parameters IntersectLines found (s along p1->p2, t along p3->p4, both in units of the segments). */
export const lines = { s: 0, t: 0 };

const vec1 = v3();
const vec2 = v3();
const crossProd = v3();

function det3(a0: number, a1: number, a2: number, b0: number, b1: number, b2: number, c: V3): number {
  return a0 * (b1 * c[2]! - b2 * c[1]!) - a1 * (b0 * c[2]! - b2 * c[0]!) + a2 * (b0 * c[1]! - b1 * c[0]!);
}

/**
 * WrapMath::IntersectLines: the closest points of the lines p1->p2 (into pInt1) and p3->p4 (into pInt2);
 * their parameters in `lines`. Returns false (parameters NaN) for parallel lines.
 */
export function intersectLines(p1: V3, p2: V3, p3: V3, p4: V3, pInt1: V3, pInt2: V3): boolean {
  const mag1 = normalizeOrZero(vec1, sub(vec1, p2, p1));
  const mag2 = normalizeOrZero(vec2, sub(vec2, p4, p3));
  cross(crossProd, vec1, vec2);
  const denom = dot(crossProd, crossProd);
  if (equalWithinError(denom, 0.0)) {
    lines.s = Number.NaN;
    lines.t = Number.NaN;
    return false;
  }
  const m0 = p3[0]! - p1[0]!;
  const m1 = p3[1]! - p1[1]!;
  const m2 = p3[2]! - p1[2]!;
  let t = det3(m0, m1, m2, vec1[0]!, vec1[1]!, vec1[2]!, crossProd) / denom;
  pInt2[0] = p3[0]! + t * vec2[0]!;
  pInt2[1] = p3[1]! + t * vec2[1]!;
  pInt2[2] = p3[2]! + t * vec2[2]!;
  let s = det3(m0, m1, m2, vec2[0]!, vec2[1]!, vec2[2]!, crossProd) / denom;
  pInt1[0] = p1[0]! + s * vec1[0]!;
  pInt1[1] = p1[1]! + s * vec1[1]!;
  pInt1[2] = p1[2]! + s * vec1[2]!;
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
