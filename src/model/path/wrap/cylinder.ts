// WrapCylinder::wrapLine of OpenSim 4.6 (opensim-core OpenSim/Simulation/Wrap/WrapCylinder.cpp): one path
// segment p1-p2 over a cylinder of radius r along z, centred on the origin of its frame, length `length`.
// Ported operation by operation, own code: the tangent point candidates, the quadrant's choice of side, the
// apex plane that slides the tangent points along the axis, and _make_spiral_path (the helix between them,
// whose tangent points are refined to within 0.1 degree only when the path has more than one wrap or
// OpenSim draws it; headless OpenSim with one wrap keeps the first estimate, and so does this).
import { acos, atan2, sincosInto } from '../../math/libm.ts';
import {
  INSIDE_RADIUS,
  MANDATORY_WRAP,
  NO_WRAP,
  WRAPPED,
  type WrapAction,
  type WrapResult,
} from './result.ts';
import { add, copy, cross, nearer, norm, set, sub, type V3, v3, within } from './vec.ts';
import {
  closestPointOnLine,
  closestPointOnUnitLine,
  distanceSquaredPointToLine,
  dsign,
  EPS,
  intersectLineSegPlane,
  intersectLines,
  lines,
  normalizeOrZero,
  unitOrZero,
} from './wrapMath.ts';

/** WrapCylinder.cpp MAX_ITERATIONS of the tangency refinement. */
const MAX_ITERATIONS = 100;
/** WrapCylinder.cpp TANGENCY_THRESHOLD: 0.1 degree (its comment says 1). */
const TANGENCY_THRESHOLD = 0.1 * (Math.PI / 180);
/** WrapCylinder.cpp: surface points every 0.002 m. */
const SURFACE_STEP = 0.002;

const P0 = new Float64Array([0, 0, -1]);
const DN = new Float64Array([0, 0, 1]);

const pp = v3();
const vv = v3();
const uu = v3();
const r1a = v3();
const r1b = v3();
const r2a = v3();
const r2b = v3();
const apex = v3();
const sumMusc = v3();
const sumR = v3();
const r1am = v3();
const r1bm = v3();
const r2am = v3();
const r2bm = v3();
const p11 = v3();
const p22 = v3();
const r1p = v3();
const r2p = v3();
const axispt = v3();
const near12 = v3();
const near00 = v3();
const vert1 = v3();
const vert2 = v3();
const mpt = v3();
const apex1 = v3();
const apex2 = v3();
const l1 = v3();
const l2 = v3();
const planeNormal = v3();
const cylStart = v3();
const cylEnd = v3();

/**
 * A warm start of the tangency refinement (opt-in, not OpenSim's): per segment and choice of tangent points, the
 * axial positions where the last compute's refinement left r1 and r2 (its last pass's), the start of this one's
 * (OpenSim starts from the apex plane's estimate each time). The refinement stops at the first pair within 0.1
 * deg of tangency, so a warm start ends at another pair within it: not OpenSim's doubles, the same tolerance.
 * The caller sets `segment` before each wrap (which two path entries the segment joins, and in which pass) and
 * calls `turn` as a compute begins.
 */
export class CylinderWarmStart {
  segment = 0;
  /** Where the last compute's refinements ended (read) and this compute's (written). */
  private lastKeys = new Float64Array(WARM_SLOTS).fill(Number.NaN);
  private lastZ = new Float64Array(2 * WARM_SLOTS);
  private keys = new Float64Array(WARM_SLOTS).fill(Number.NaN);
  private z = new Float64Array(2 * WARM_SLOTS);
  private next = 0;

  /** A new compute: this compute's ends become the starts. */
  turn(): void {
    const keys = this.lastKeys;
    const z = this.lastZ;
    this.lastKeys = this.keys;
    this.lastZ = this.z;
    this.keys = keys;
    this.z = z;
    keys.fill(Number.NaN);
    this.next = 0;
  }

  /** The last compute's slot of this key, or -1. */
  find(key: number): number {
    for (let k = 0; k < WARM_SLOTS; k++) if (this.lastKeys[k] === key) return k;
    return -1;
  }

  r1z(k: number): number {
    return this.lastZ[2 * k]!;
  }

  r2z(k: number): number {
    return this.lastZ[2 * k + 1]!;
  }

  store(key: number, r1z: number, r2z: number): void {
    let k = -1;
    for (let i = 0; i < WARM_SLOTS; i++) if (this.keys[i] === key) k = i;
    if (k < 0) {
      k = this.next;
      this.next = (k + 1) % WARM_SLOTS;
      this.keys[k] = key;
    }
    this.z[2 * k] = r1z;
    this.z[2 * k + 1] = r2z;
  }
}
/**
 * Segments remembered per wrap for the warm start: a wrap's passes (up to 8, wrappedPath.ts) try one or two
 * segments each, keyed by segment and pass.
 */
const WARM_SLOTS = 16;

/** The cylinder's parameters as wrapLine reads them. */
export interface CylinderShape {
  radius: number;
  length: number;
  /** Quadrant axis 0..2 and sign (+1, -1; 0: unconstrained). */
  wrapAxis: number;
  wrapSign: number;
}

/**
 * Wraps the segment p1-p2 (in the cylinder's frame) over it. Writes r1, r2, the surface length and points
 * into `result`; returns the WrapAction. `fine`: refine the tangent points (the path has several wraps, or
 * the cylinder is the torus's, which OpenSim builds without a model). `surface`: with `fine`, keep OpenSim's
 * surface points every 2 mm (the torus turns them into its own frame); without it the refined helix is kept
 * for drawing (helixTurn, helixRise) with its first point, and the points no result reads are not computed.
 */
export function wrapCylinder(
  shape: CylinderShape,
  p1: V3,
  p2: V3,
  result: WrapResult,
  fine: boolean,
  surface = true,
  warm: CylinderWarmStart | null = null,
): { action: WrapAction; flag: boolean } {
  const radius = shape.radius;
  const rSquared = radius * radius;
  const wrapAxis = shape.wrapAxis;
  const wrapSign = shape.wrapSign;
  const constrained = wrapSign !== 0;
  let returnCode: WrapAction = WRAPPED;
  let farSideWrap = false;
  let longWrap = false;
  out.flag = false;
  result.wrapPathLength = 0.0;
  result.clearSurface();

  if (!constrained) {
    // A segment wholly beyond the radius along x or along y (both linear along it) is farther than r from the
    // axis everywhere: neither end is inside and no point of it comes within r, so the tests below end in
    // NO_WRAP; the margin covers their rounding. Most segments of a path's range are these.
    const m = radius * (1 + 1e-9);
    const x1 = p1[0]!;
    const x2 = p2[0]!;
    const y1 = p1[1]!;
    const y2 = p2[1]!;
    if ((x1 > m && x2 > m) || (x1 < -m && x2 < -m) || (y1 > m && y2 > m) || (y1 < -m && y2 < -m)) {
      out.action = NO_WRAP;
      return out;
    }
  }

  if (
    distanceSquaredPointToLine(p1, P0, DN) < rSquared ||
    distanceSquaredPointToLine(p2, P0, DN) < rSquared
  ) {
    out.action = INSIDE_RADIUS;
    return out;
  }

  set(cylStart, 0, 0, -0.5 * shape.length);
  set(cylEnd, 0, 0, 0.5 * shape.length);
  intersectLines(p1, p2, cylStart, cylEnd, near12, near00);
  const t12 = lines.s;

  if (!constrained) {
    if (within(near12, near00, rSquared) && t12 > 0.0 && t12 < 1.0) returnCode = MANDATORY_WRAP;
    else {
      out.action = NO_WRAP;
      return out;
    }
  }

  // the quadrant's verdict first (it reads only the ends and the lines' closest points): a miss skips the
  // tangent points, which it would not read
  if (constrained) {
    const s1 = dsign(p1[wrapAxis]!);
    const s2 = dsign(p2[wrapAxis]!);
    if (s1 === wrapSign || s2 === wrapSign) {
      if (within(near12, near00, rSquared) && t12 > 0.0 && t12 < 1.0) returnCode = MANDATORY_WRAP;
      else if (s1 !== s2 && dsign(near12[wrapAxis]!) !== wrapSign) returnCode = WRAPPED;
      else {
        out.action = NO_WRAP;
        return out;
      }
    }
  }

  closestPointOnUnitLine(p1, P0, DN, p11);
  closestPointOnUnitLine(p2, P0, DN, p22);

  // tangent point candidates r1a, r1b from p1
  sub(vv, p1, p11);
  const p11Dist = normalizeOrZero(vv, vv);
  tangentCandidates(radius, rSquared, p11, p11Dist, r1a, r1b);
  sub(vv, p2, p22);
  const p22Dist = normalizeOrZero(vv, vv);
  tangentCandidates(radius, rSquared, p22, p22Dist, r2a, r2b);

  const r1 = result.r1;
  const r2 = result.r2;
  // which candidates became r1 and r2 (0: a a, 1: a b, 2: b a, 3: b b), for the warm start's key
  let choice: number;
  if (constrained) {
    sub(r1am, r1a, p11);
    sub(r1bm, r1b, p11);
    sub(r2am, r2a, p22);
    sub(r2bm, r2b, p22);
    // dot and norm written out on scalars (no doubles returned to box): the same operations in the same order
    const cosAlpha =
      (r1am[0]! * r2bm[0]! + r1am[1]! * r2bm[1]! + r1am[2]! * r2bm[2]!) /
      (Math.sqrt(r1am[0]! * r1am[0]! + r1am[1]! * r1am[1]! + r1am[2]! * r1am[2]!) *
        Math.sqrt(r2bm[0]! * r2bm[0]! + r2bm[1]! * r2bm[1]! + r2bm[2]! * r2bm[2]!));
    const cosBeta =
      (r1bm[0]! * r2am[0]! + r1bm[1]! * r2am[1]! + r1bm[2]! * r2am[2]!) /
      (Math.sqrt(r1bm[0]! * r1bm[0]! + r1bm[1]! * r1bm[1]! + r1bm[2]! * r1bm[2]!) *
        Math.sqrt(r2am[0]! * r2am[0]! + r2am[1]! * r2am[1]! + r2am[2]! * r2am[2]!));
    // alpha > beta, alpha = acos(cosAlpha), beta = acos(cosBeta): acos falls with a slope of at least 1 on
    // [-1, 1], so cosines more than 1e-12 apart order the angles beyond acos's ulp without evaluating it
    const alphaBeyond =
      Math.abs(cosAlpha) <= 1 && Math.abs(cosBeta) <= 1 && Math.abs(cosAlpha - cosBeta) > 1e-12
        ? cosAlpha < cosBeta
        : acos(cosAlpha) > acos(cosBeta);
    const a1On = dsign(r1a[wrapAxis]!) === wrapSign;
    const b1On = dsign(r1b[wrapAxis]!) === wrapSign;
    const a2On = dsign(r2a[wrapAxis]!) === wrapSign;
    const b2On = dsign(r2b[wrapAxis]!) === wrapSign;
    // 'ab': r1 = r1a, r2 = r2b; 'ba': r1 = r1b, r2 = r2a (WrapCylinder.cpp's four cases)
    let ab: boolean;
    if (a1On && b1On) {
      ab = !a2On;
      farSideWrap = ab ? alphaBeyond : !alphaBeyond;
    } else if (a1On && !b1On) {
      ab = true;
      farSideWrap = alphaBeyond;
    } else if (!a1On && b1On) {
      ab = false;
      farSideWrap = !alphaBeyond;
    } else if (a2On) {
      ab = false;
      farSideWrap = !alphaBeyond;
    } else if (b2On) {
      ab = true;
      farSideWrap = alphaBeyond;
    } else {
      ab = alphaBeyond;
      farSideWrap = true;
    }
    copy(r1, ab ? r1a : r1b);
    copy(r2, ab ? r2b : r2a);
    choice = ab ? 1 : 2;
    for (let i = 0; i < 3; i++) {
      sumMusc[i] = r1[i]! - p1[i]! + (r2[i]! - p2[i]!);
      sumR[i] = r1[i]! - p11[i]! + (r2[i]! - p22[i]!);
    }
    if (sumR[0]! * sumMusc[0]! + sumR[1]! * sumMusc[1]! + sumR[2]! * sumMusc[2]! < 0.0) longWrap = true;
  } else {
    sub(r1am, r1a, p11);
    sub(r1bm, r1b, p11);
    sub(r2am, r2a, p22);
    sub(r2bm, r2b, p22);
    unitOrZero(r1am, r1am);
    unitOrZero(r1bm, r1bm);
    unitOrZero(r2am, r2am);
    unitOrZero(r2bm, r2bm);
    // dot written out on scalars: the same operations in the same order
    const dot1 = r1am[0]! * r2am[0]! + r1am[1]! * r2am[1]! + r1am[2]! * r2am[2]!;
    const dot2 = r1am[0]! * r2bm[0]! + r1am[1]! * r2bm[1]! + r1am[2]! * r2bm[2]!;
    const dot3 = r1bm[0]! * r2am[0]! + r1bm[1]! * r2am[1]! + r1bm[2]! * r2am[2]!;
    const dot4 = r1bm[0]! * r2bm[0]! + r1bm[1]! * r2bm[1]! + r1bm[2]! * r2bm[2]!;
    if (dot1 > dot2 && dot1 > dot3 && dot1 > dot4) {
      copy(r1, r1a);
      copy(r2, r2a);
      choice = 0;
    } else if (dot2 > dot3 && dot2 > dot4) {
      copy(r1, r1a);
      copy(r2, r2b);
      choice = 1;
    } else if (dot3 > dot4) {
      copy(r1, r1b);
      copy(r2, r2a);
      choice = 2;
    } else {
      copy(r1, r1b);
      copy(r2, r2b);
      choice = 3;
    }
  }

  // bisect the angle between r1 and r2 for the apex edge of the cylinder
  sub(uu, r1, p11);
  sub(vv, r2, p22);
  add(vv, uu, vv);
  unitOrZero(vv, vv);

  // the apex point, by the ratio of the p1-p11 and p2-p22 distances
  const t = p11Dist / (p11Dist + p22Dist);
  for (let i = 0; i < 3; i++) mpt[i] = p1[i]! + t * (p2[i]! - p1[i]!);
  closestPointOnUnitLine(mpt, P0, DN, axispt);

  // normal of the plane through p1, p2, axispt
  sub(l1, p1, axispt);
  sub(l2, p2, axispt);
  unitOrZero(l1, l1);
  unitOrZero(l2, l2);
  unit(cross(planeNormal, l1, l2));
  unitOrZero(planeNormal, planeNormal);

  cross(vert1, DN, planeNormal);
  unitOrZero(vert1, vert1);
  cross(vert2, planeNormal, DN);
  unitOrZero(vert2, vert2);
  for (let i = 0; i < 3; i++) {
    apex1[i] = axispt[i]! + radius * vert1[i]!;
    apex2[i] = axispt[i]! + radius * vert2[i]!;
  }
  const oneNearer = nearer(mpt, apex1, mpt, apex2);
  if (farSideWrap) copy(apex, oneNearer ? apex2 : apex1);
  else copy(apex, oneNearer ? apex1 : apex2);

  // slide r1, r2 along their lines of tangency to the plane through p1, p2 and the apex
  sub(uu, p1, apex);
  sub(vv, p2, apex);
  unitOrZero(uu, uu);
  unitOrZero(vv, vv);
  unit(cross(planeNormal, uu, vv));
  const d = -p1[0]! * planeNormal[0]! - p1[1]! * planeNormal[1]! - p1[2]! * planeNormal[2]!;
  for (let i = 0; i < 3; i++) {
    r1a[i] = r1[i]! - 10.0 * DN[i]!;
    r2a[i] = r2[i]! - 10.0 * DN[i]!;
    r1b[i] = r1[i]! + 10.0 * DN[i]!;
    r2b[i] = r2[i]! + 10.0 * DN[i]!;
  }
  const r1Inter = intersectLineSegPlane(r1a, r1b, planeNormal, d, r1p);
  const r2Inter = intersectLineSegPlane(r2a, r2b, planeNormal, d, r2p);
  if (r1Inter) {
    // OpenSim passes p22 as the line's direction here; kept, it is the axis (or zero) either way.
    closestPointOnLine(r1p, p11, p22, r1a);
    if (nearer(r1a, p22, p11, p22)) copy(r1, r1p);
  }
  if (r2Inter) {
    closestPointOnLine(r2p, p11, p22, r2a);
    if (nearer(r2a, p11, p22, p11)) copy(r2, r2p);
  }

  // no wrap if both tangent points lie beyond the cylinder's ends
  const halfL = shape.length / 2.0;
  if ((r1[2]! < -halfL || r1[2]! > halfL) && (r2[2]! < -halfL || r2[2]! > halfL)) {
    out.action = NO_WRAP;
    return out;
  }

  // The warm start moves only where the refinement starts along the axis (the refinement moves nothing else).
  const refines = fine && warm !== null && !result.singleWrap;
  const key = refines ? 8 * warm.segment + 2 * choice + (longWrap ? 1 : 0) : 0;
  if (refines) {
    const k = warm.find(key);
    if (k >= 0) {
      r1[2] = warm.r1z(k);
      r2[2] = warm.r2z(k);
    }
  }
  makeSpiralPath(radius, p1, p2, longWrap, result, fine, surface);
  if (refines) warm.store(key, r1[2]!, r2[2]!);
  out.flag = true;
  out.action = returnCode;
  return out;
}

const out: { action: WrapAction; flag: boolean } = { action: NO_WRAP, flag: false };

/** UnitVec3's constructor: divides by the norm. */
function unit(a: V3): V3 {
  const n = norm(a);
  a[0] = a[0]! / n;
  a[1] = a[1]! / n;
  a[2] = a[2]! / n;
  return a;
}

/** The two preliminary tangent points from a point at distance pDist from its axis point, direction vv. */
function tangentCandidates(radius: number, rSquared: number, pAxis: V3, pDist: number, ra: V3, rb: V3): void {
  const sinTheta = radius / pDist;
  let dist = radius * sinTheta;
  for (let i = 0; i < 3; i++) pp[i] = pAxis[i]! + dist * vv[i]!;
  dist = Math.sqrt(rSquared - dist * dist);
  cross(uu, DN, vv);
  for (let i = 0; i < 3; i++) {
    ra[i] = pp[i]! + dist * uu[i]!;
    rb[i] = pp[i]! - dist * uu[i]!;
  }
}

/** sincosInto's cos and sin. */
const cs = new Float64Array(2);
const s1a = v3();
const s2a = v3();
const wrapPt = v3();
const tempPt = v3();

/** CalcSpiralWrapPoint: r1 turned about the axis by sense t theta, moved t axialDist along it. */
function spiralPoint(r1: V3, sense: number, theta: number, axialDist: number, t: number, outPt: V3): void {
  const a = sense * t * theta;
  // cos(+-0) is 1 and sin(+-0) that zero (fdlibm's kernels): the point at t = 0 without calling them
  let c = 1;
  let s = a;
  if (a !== 0) {
    sincosInto(a, cs, 0);
    c = cs[0]!;
    s = cs[1]!;
  }
  outPt[0] = c * r1[0]! - s * r1[1]!;
  outPt[1] = s * r1[0]! + c * r1[1]!;
  outPt[2] = r1[2]! + t * axialDist;
}

/** WrapCylinder::_make_spiral_path. */
function makeSpiralPath(
  radius: number,
  p1: V3,
  p2: V3,
  farSideWrap: boolean,
  result: WrapResult,
  fine: boolean,
  surface: boolean,
): void {
  const sense = farSideWrap ? -1.0 : 1.0;
  let iterations = 0;
  const r1 = result.r1;
  const r2 = result.r2;
  // a tangent point the last refinement left where it was keeps its axis point
  let moved1 = true;
  let moved2 = true;
  for (;;) {
    result.clearSurface();
    if (moved1) closestPointOnUnitLine(r1, P0, DN, s1a);
    if (moved2) closestPointOnUnitLine(r2, P0, DN, s2a);
    // sub, dot and cross written out on scalars: the same operations in the same order
    const n0 = DN[0]!;
    const n1 = DN[1]!;
    const n2 = DN[2]!;
    const axialDist = (s2a[0]! - s1a[0]!) * n0 + (s2a[1]! - s1a[1]!) * n1 + (s2a[2]! - s1a[2]!) * n2;
    const ux = r1[0]! - s1a[0]!;
    const uy = r1[1]! - s1a[1]!;
    const uz = r1[2]! - s1a[2]!;
    const vx = r2[0]! - s2a[0]!;
    const vy = r2[1]! - s2a[1]!;
    const vz = r2[2]! - s2a[2]!;
    const turn = (uy * vz - uz * vy) * n0 + (uz * vx - ux * vz) * n1 + (ux * vy - uy * vx) * n2;
    let theta = atan2(turn, ux * vx + uy * vy + uz * vz);
    if (farSideWrap) theta = 2.0 * Math.PI - theta;
    const x = radius * theta;
    const y = axialDist;
    result.wrapPathLength = Math.sqrt(x * x + y * y);

    result.helixTurn = Number.NaN;
    result.helixRise = Number.NaN;
    if (!fine) {
      // one chord from r1 to the helix's end (headless OpenSim with a single wrap); the helix kept for drawing
      result.helixTurn = sense * theta;
      result.helixRise = axialDist;
      spiralPoint(r1, sense, theta, axialDist, 0, wrapPt);
      result.appendSurface(wrapPt[0]!, wrapPt[1]!, wrapPt[2]!);
      spiralPoint(r1, sense, theta, axialDist, 1, wrapPt);
      result.appendSurface(wrapPt[0]!, wrapPt[1]!, wrapPt[2]!);
      return;
    }
    let numWrapSegments = Math.trunc(result.wrapPathLength / SURFACE_STEP);
    if (numWrapSegments < 1) numWrapSegments = 1;
    let restart = false;
    for (let i = 0; i < numWrapSegments; i++) {
      const t = i / numWrapSegments;
      // the first point is r1 turned by +-0 (drawing only); the others turn
      if (i === 0 && !surface) copy(wrapPt, r1);
      else spiralPoint(r1, sense, theta, axialDist, t, wrapPt);
      if (i === 1 && iterations < MAX_ITERATIONS && !result.singleWrap) {
        const adjusted1 = adjustTangentPoint(p1, r1, wrapPt);
        spiralPoint(r1, sense, theta, axialDist, 1.0 - t, tempPt);
        const adjusted2 = adjustTangentPoint(p2, r2, tempPt);
        if (adjusted1 || adjusted2) {
          moved1 = adjusted1;
          moved2 = adjusted2;
          iterations++;
          restart = true;
          break;
        }
      }
      // past the refinement the remaining points are drawing only: the helix stands for them
      if (i === 1 && !surface) break;
      result.appendSurface(wrapPt[0]!, wrapPt[1]!, wrapPt[2]!);
    }
    if (!restart) {
      if (!surface) {
        result.helixTurn = sense * theta;
        result.helixRise = axialDist;
      }
      return;
    }
  }
}

const p1a = v3();
const w1a = v3();
const p1w1Int = v3();
const p1aw1aInt = v3();

/**
 * Whether |acos(a) - acos(b)| > TANGENCY_THRESHOLD is certain without evaluating acos: |d acos / dx| >= 1 on
 * [-1, 1], so the angles lie at least |a - b| apart, and libm's acos (within an ulp, about 4e-16 near pi) cannot
 * close a margin of 1e-12. Outside [-1, 1] acos is NaN and the comparison false, so those are left to it.
 */
function certainlyApart(a: number, b: number): boolean {
  return Math.abs(a) <= 1 && Math.abs(b) <= 1 && Math.abs(a - b) > TANGENCY_THRESHOLD + 1e-12;
}

/**
 * Whether |acos(a) - acos(b)| <= TANGENCY_THRESHOLD is certain without evaluating acos: by the mean value
 * theorem the angles lie |a - b| / sqrt(1 - x^2) apart for some x between a and b, so at most
 * |a - b| / sqrt(1 - m^2) with m = max(|a|, |b|). Kept away from m = 1 (where 1 - m^2 loses its digits) and
 * with margins that libm's acos (within an ulp) and this sqrt's rounding cannot close.
 */
function certainlyClose(a: number, b: number): boolean {
  const m = Math.max(Math.abs(a), Math.abs(b));
  const room = 1 - m * m;
  return room > 1e-6 && Math.abs(a - b) < (TANGENCY_THRESHOLD - 1e-12) * Math.sqrt(room) * (1 - 1e-9);
}

/** WrapCylinder::_adjust_tangent_point: slides r1 along the axis until p1-r1 is tangent to within 0.1 deg. */
function adjustTangentPoint(pt1: V3, r1: V3, w1: V3): boolean {
  // sub, normalizeOrZero and dot written out on scalars: the same operations in the same order
  let px = r1[0]! - pt1[0]!;
  let py = r1[1]! - pt1[1]!;
  let pz = r1[2]! - pt1[2]!;
  const pm = Math.sqrt(px * px + py * py + pz * pz);
  if (pm >= EPS) {
    const k = 1.0 / pm;
    px *= k;
    py *= k;
    pz *= k;
  } else {
    px = 0;
    py = 0;
    pz = 0;
  }
  let wx = w1[0]! - r1[0]!;
  let wy = w1[1]! - r1[1]!;
  let wz = w1[2]! - r1[2]!;
  const wm = Math.sqrt(wx * wx + wy * wy + wz * wz);
  if (wm >= EPS) {
    const k = 1.0 / wm;
    wx *= k;
    wy *= k;
    wz *= k;
  } else {
    wx = 0;
    wy = 0;
    wz = 0;
  }
  const ca = px * DN[0]! + py * DN[1]! + pz * DN[2]!;
  const cw = wx * DN[0]! + wy * DN[1]! + wz * DN[2]!;
  if (
    certainlyApart(ca, cw) ||
    (!certainlyClose(ca, cw) && Math.abs(acos(ca) - acos(cw)) > TANGENCY_THRESHOLD)
  ) {
    closestPointOnUnitLine(pt1, r1, DN, p1a);
    closestPointOnUnitLine(w1, r1, DN, w1a);
    intersectLines(pt1, w1, p1a, w1a, p1w1Int, p1aw1aInt);
    for (let i = 0; i < 3; i++) r1[i] = r1[i]! + 1.5 * (p1aw1aInt[i]! - r1[i]!);
    return true;
  }
  return false;
}
