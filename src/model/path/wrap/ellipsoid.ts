// WrapEllipsoid::wrapLine of OpenSim 4.6 (opensim-core OpenSim/Simulation/Wrap/WrapEllipsoid.cpp): one path
// segment p1-p2 over an ellipsoid with semi-axes `dimensions` along its frame's axes. Own code after
// OpenSim's steps, in its normalised coordinates (scaled by 3 / the sum of the semi-axes): the segment must
// cross the ellipsoid; a point c1 on it fixes the wrapping plane (the hybrid method blends "Frans'" most
// parallel axis with a 300-blade fan, midpoint takes the closest point to the chord's middle, axial the
// axis's); the quadrant flips c1 to its side; Newton-Levenberg iterations (calcTangentPoint) find the tangent
// points in that plane; the surface path is the plane's cut through the ellipsoid in 1 mm chords, at most
// 499, and its length is the sum of those chords, as OpenSim's is. The closest-point solvers are Eberly's
// (Graphics Gems IV), as OpenSim has them.
import { acos, cos, sin } from '../../math/libm.ts';
import { INSIDE_RADIUS, MANDATORY_WRAP, NO_WRAP, type WrapAction, type WrapResult } from './result.ts';
import { cross, dot, norm, sub, type V3, v3 } from './vec.ts';
import { dsign, equalWithinError, normalizeOrZero } from './wrapMath.ts';

// WrapEllipsoid.cpp's constants.
const ELLIPSOID_TINY = 0.00000001;
/** 100% fan below (must exceed cos 45 deg). */
const MU_BLEND_MIN = 0.7073;
/** 100% Frans above. */
const MU_BLEND_MAX = 0.9;
const NUM_FAN_SAMPLES = 300;
const SV_BOUNDARY_BLEND = 0.3;
/** CalcDistanceOnEllipsoid's chord length (m) and its bound on their number. */
const DESIRED_SEG_LENGTH = 0.001;
const MAX_PATH_SEGMENTS = 499;

export const HYBRID = 0;
export const MIDPOINT = 1;
export const AXIAL = 2;

export interface EllipsoidShape {
  /** Semi-axes (m). */
  dimensions: V3;
  wrapAxis: number;
  wrapSign: number;
}

const p1 = v3();
const p2 = v3();
const m = v3();
const a = v3();
const p1p2 = v3();
const p1m = v3();
const p2m = v3();
const f1 = v3();
const f2 = v3();
const p1c1 = v3();
const r1r2 = v3();
const vs = v3();
const t = v3();
const mu = v3();
const tSv = new Float64Array(9);
const tC1 = new Float64Array(9);
const vSum = v3();
const vBlade = v3();
const origC1 = v3();
const tc1 = v3();
const r1p1 = v3();
const r2p2 = v3();
const r1w1 = v3();
const r2w2 = v3();
const w = v3();
const flagged = { action: NO_WRAP as WrapAction, flag: false };

export function wrapEllipsoid(
  shape: EllipsoidShape,
  method: number,
  point1: V3,
  point2: V3,
  previous: WrapResult,
  result: WrapResult,
): { action: WrapAction; flag: boolean } {
  const dims = shape.dimensions;
  const wrapAxis = shape.wrapAxis;
  const wrapSign = shape.wrapSign;
  const r1 = result.r1;
  const r2 = result.r2;
  const c1 = result.c1;
  const sv = result.sv;
  // OpenSim copies the previous c1 and sv (r1, r2 come scaled by its NaN factor); c1 and sv are always set
  // again below unless a closest-point solve fails to converge.
  c1.set(previous.c1);
  sv.set(previous.sv);
  let fanWeight = Number.NEGATIVE_INFINITY;
  let farSideWrap = false;
  result.clearSurface();
  flagged.flag = true;

  const factor = 3.0 / (dims[0]! + dims[1]! + dims[2]!);
  result.factor = factor;
  for (let i = 0; i < 3; i++) {
    p1[i] = point1[i]! * factor;
    p2[i] = point2[i]! * factor;
    m[i] = 0 * factor;
    a[i] = dims[i]! * factor;
  }
  let p1e = -1.0;
  let p2e = -1.0;
  for (let i = 0; i < 3; i++) {
    const e1 = (p1[i]! - m[i]!) / a[i]!;
    const e2 = (p2[i]! - m[i]!) / a[i]!;
    p1e += e1 * e1;
    p2e += e2 * e2;
  }
  if (p1e < -0.0001 || p2e < -0.0001) return fail(INSIDE_RADIUS, result);

  sub(p1p2, p1, p2);
  sub(p1m, p1, m);
  normalizeOrZero(p1m, p1m);
  sub(p2m, p2, m);
  normalizeOrZero(p2m, p2m);
  const ppm = dot(p1m, p2m) - 1.0;
  if (Math.abs(ppm) < 0.0001) return fail(NO_WRAP, result);

  for (let i = 0; i < 3; i++) {
    f1[i] = p1p2[i]! / a[i]!;
    f2[i] = (p2[i]! - m[i]!) / a[i]!;
  }
  const aa = dot(f1, f1);
  const bb = 2.0 * dot(f1, f2);
  const cc = dot(f2, f2) - 1.0;
  const disc = bb * bb - 4.0 * aa * cc;
  if (disc < 0.0) return fail(NO_WRAP, result);
  const l1 = (-bb + Math.sqrt(disc)) / (2.0 * aa);
  const l2 = (-bb - Math.sqrt(disc)) / (2.0 * aa);
  if (!(0.0 < l1 && l1 < 1.0) || !(0.0 < l2 && l2 < 1.0)) return fail(NO_WRAP, result);

  // r1, r2: where p1-p2 enters and leaves the ellipsoid
  for (let i = 0; i < 3; i++) {
    r1[i] = p2[i]! + l1 * p1p2[i]!;
    r2[i] = p2[i]! + l2 * p1p2[i]!;
  }

  // ==== the wrapping plane ====
  sub(r1r2, r2, r1);
  normalizeOrZero(mu, p1p2);
  for (let i = 0; i < 3; i++) {
    mu[i] = Math.abs(mu[i]!);
    t[i] = (m[i]! - r1[i]!) / r1r2[i]!;
    for (let j = 0; j < 3; j++) tSv[3 * i + j] = r1[j]! + t[i]! * r1r2[j]!;
    closestPoint(dims, tSv[3 * i]!, tSv[3 * i + 1]!, tSv[3 * i + 2]!, tC1, 3 * i, i);
  }
  let bestMu = 0;
  for (let i = 1; i < 3; i++) if (mu[i]! > mu[bestMu]!) bestMu = i;

  if (method === HYBRID || method === AXIAL) {
    if (method === HYBRID && mu[bestMu]! > MU_BLEND_MIN) {
      // fade Frans' result out when its sv nears the ends of r1-r2 (outside the ellipsoid beyond them)
      let s = 1.0;
      const tb = t[bestMu]!;
      if (tb < 0.0 || tb > 1.0) s = 0.0;
      else if (tb < SV_BOUNDARY_BLEND) s = tb / SV_BOUNDARY_BLEND;
      else if (tb > 1.0 - SV_BOUNDARY_BLEND) s = (1.0 - tb) / SV_BOUNDARY_BLEND;
      if (s < 1.0) mu[bestMu] = MU_BLEND_MIN + s * (mu[bestMu]! - MU_BLEND_MIN);
    }
    if (method === AXIAL || mu[bestMu]! > MU_BLEND_MIN) {
      for (let i = 0; i < 3; i++) {
        c1[i] = tC1[3 * bestMu + i]!;
        sv[i] = tSv[3 * bestMu + i]!;
      }
    }
    if (method === HYBRID && mu[bestMu]! < MU_BLEND_MAX) {
      // the fan: average the sv->c1 blades along r1-r2
      vSum.fill(0);
      for (let i = 0; i < 3; i++) tSv[6 + i] = r1[i]! + 0.5 * r1r2[i]!;
      for (let i = 1; i < NUM_FAN_SAMPLES - 1; i++) {
        const tt = i / NUM_FAN_SAMPLES;
        for (let j = 0; j < 3; j++) tSv[j] = r1[j]! + tt * r1r2[j]!;
        closestPoint(dims, tSv[0]!, tSv[1]!, tSv[2]!, tC1, 0, -1);
        for (let k = 0; k < 3; k++) vBlade[k] = tC1[k]! - tSv[k]!;
        normalizeOrZero(vBlade, vBlade);
        for (let j = 0; j < 3; j++) vSum[j] = vSum[j]! + vBlade[j]!;
      }
      normalizeOrZero(vSum, vSum);
      for (let i = 0; i < 3; i++) tC1[i] = tSv[6 + i]! + vSum[i]!;
      if (mu[bestMu]! <= MU_BLEND_MIN) {
        closestPoint(dims, tC1[0]!, tC1[1]!, tC1[2]!, c1, 0, -1);
        for (let i = 0; i < 3; i++) sv[i] = tSv[6 + i]!;
        fanWeight = 1.0;
      } else {
        const tt = (mu[bestMu]! - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN);
        const oneMinusT = 1.0 - tt;
        closestPoint(dims, tC1[0]!, tC1[1]!, tC1[2]!, tC1, 3, -1);
        for (let i = 0; i < 3; i++) {
          tC1[6 + i] = tt * c1[i]! + oneMinusT * tC1[3 + i]!;
          sv[i] = tt * sv[i]! + oneMinusT * tSv[6 + i]!;
        }
        closestPoint(dims, tC1[6]!, tC1[7]!, tC1[8]!, c1, 0, -1);
        fanWeight = oneMinusT;
      }
    }
  } else {
    for (let i = 0; i < 3; i++) sv[i] = r1[i]! + 0.5 * (r2[i]! - r1[i]!);
    closestPoint(dims, sv[0]!, sv[1]!, sv[2]!, c1, 0, -1);
  }

  // start the tangent points at c1, so they stay on c1's side
  const useC1 = method === AXIAL ? t[bestMu]! > 0.0 && t[bestMu]! < 1.0 : true;
  if (useC1) {
    r1.set(c1);
    r2.set(c1);
  }

  // a quadrant flips c1 to its side
  if (wrapSign !== 0) {
    const dist = c1[wrapAxis]! - m[wrapAxis]!;
    if (dsign(dist) !== wrapSign) {
      origC1.set(c1);
      c1[wrapAxis] = -c1[wrapAxis]!;
      r1.set(c1);
      r2.set(c1);
      // OpenSim's test of an unset fan weight compares -inf with -inf within an error: NaN, never true
      if (equalWithinError(fanWeight, Number.NEGATIVE_INFINITY))
        fanWeight = 1.0 - (mu[bestMu]! - MU_BLEND_MIN) / (MU_BLEND_MAX - MU_BLEND_MIN);
      if (fanWeight > 1.0) fanWeight = 1.0;
      if (fanWeight > 0.0) {
        const bisection = (origC1[wrapAxis]! + c1[wrapAxis]!) / 2.0;
        c1[wrapAxis] = c1[wrapAxis]! + fanWeight * (bisection - c1[wrapAxis]!);
        tc1.set(c1);
        closestPoint(dims, tc1[0]!, tc1[1]!, tc1[2]!, c1, 0, -1);
      }
    }
  }

  // the plane through p1, p2 and c1
  sub(p1c1, p1, c1);
  cross(vs, p1p2, p1c1);
  normalizeOrZero(vs, vs);
  const vs4 = -dot(vs, c1);
  calcTangentPoint(p1e, r1, p1, vs, vs4);
  calcTangentPoint(p2e, r2, p2, vs, vs4);

  for (;;) {
    distanceOnEllipsoid(r1, r2, vs, vs4, farSideWrap, result);
    if (wrapSign === 0 || result.surfaceCount <= 2 || farSideWrap) break;
    // a wrong-way wrap (first or last surface chord doubling back) becomes a far-side wrap
    const s = result.surface;
    const k = 3 * (result.surfaceCount - 2);
    sub(r1p1, p1, r1);
    w[0] = s[3]!;
    w[1] = s[4]!;
    w[2] = s[5]!;
    sub(r1w1, w, r1);
    sub(r2p2, p2, r2);
    w[0] = s[k]!;
    w[1] = s[k + 1]!;
    w[2] = s[k + 2]!;
    sub(r2w2, w, r2);
    normalizeOrZero(r1p1, r1p1);
    normalizeOrZero(r1w1, r1w1);
    normalizeOrZero(r2p2, r2p2);
    normalizeOrZero(r2w2, r2w2);
    if (dot(r1p1, r1w1) > 0.0 || dot(r2p2, r2w2) > 0.0) farSideWrap = true;
    else break;
  }

  // back to the frame's units
  result.wrapPathLength /= factor;
  const inv = 1.0 / factor;
  const n = Math.min(result.surfaceCount, result.surface.length / 3) * 3;
  for (let i = 0; i < n; i++) result.surface[i] = result.surface[i]! * inv;
  for (let i = 0; i < 3; i++) {
    r1[i] = r1[i]! / factor;
    r2[i] = r2[i]! / factor;
  }
  flagged.action = MANDATORY_WRAP;
  return flagged;
}

function fail(action: WrapAction, result: WrapResult): { action: WrapAction; flag: boolean } {
  result.wrapPathLength = 0.0;
  flagged.flag = false;
  flagged.action = action;
  return flagged;
}

// ---- calcTangentPoint: r1 in the plane (vs, vs4), on the ellipsoid, with p1-r1 tangent to it ----

const nr1 = v3();
const p1r1 = v3();
const pm = v3();
const ee = new Float64Array(4);
const vv = new Float64Array(4);
const vt = new Float64Array(4);
const diag = new Float64Array(4);
const dedth = new Float64Array(16);
const dedth2 = new Float64Array(16);
const inv2 = new Float64Array(16);
const lu = new Float64Array(16);

function residuals(r: V3, p: V3, planeN: V3, vs4: number, d1: number): number {
  for (let i = 0; i < 3; i++) nr1[i] = (2.0 * (r[i]! - m[i]!)) / (a[i]! * a[i]!);
  ee[0] = dot(planeN, r) + vs4;
  ee[1] = -1.0;
  for (let i = 0; i < 3; i++) {
    const e = (r[i]! - m[i]!) / a[i]!;
    ee[1] = ee[1]! + e * e;
  }
  ee[2] = dot(nr1, r) + d1;
  ee[3] = dot(nr1, p) + d1;
  return ee[0]! * ee[0]! + ee[1]! * ee[1]! + ee[2]! * ee[2]! + ee[3]! * ee[3]!;
}

/** x^100 by squaring (OpenSim: pow(pcos, 100)). */
function pow100(x: number): number {
  const x2 = x * x;
  const x4 = x2 * x2;
  const x8 = x4 * x4;
  const x16 = x8 * x8;
  const x32 = x16 * x16;
  const x64 = x32 * x32;
  return x64 * x32 * x4;
}

/** WrapEllipsoid::calcTangentPoint (maxit 50, inner loops 1000). */
function calcTangentPoint(pe: number, r: V3, p: V3, planeN: V3, vs4: number): void {
  if (Math.abs(pe) < 0.0001) {
    r.set(p);
    return;
  }
  let alpha = 0.01;
  for (let i = 0; i < 3; i++) nr1[i] = (2.0 * (r[i]! - m[i]!)) / (a[i]! * a[i]!);
  let d1 = -dot(nr1, r);
  let ssqo = residuals(r, p, planeN, vs4, d1);
  let ssq = ssqo;
  let nit = 0;
  while (ssq > ELLIPSOID_TINY && nit < 50) {
    nit++;
    for (let i = 0; i < 3; i++) {
      const a2 = a[i]! * a[i]!;
      dedth[4 * i] = planeN[i]!;
      dedth[4 * i + 1] = (2.0 * (r[i]! - m[i]!)) / a2;
      dedth[4 * i + 2] = (2.0 * (2.0 * r[i]! - m[i]!)) / a2;
      dedth[4 * i + 3] = (2.0 * p[i]!) / a2;
    }
    dedth[12] = 0.0;
    dedth[13] = 0.0;
    dedth[14] = 1.0;
    dedth[15] = 1.0;
    sub(p1r1, p, r);
    normalizeOrZero(p1r1, p1r1);
    sub(pm, p, m);
    normalizeOrZero(pm, pm);
    const pcos = dot(p1r1, pm);
    const dd = pcos > 0.1 ? 1.0 - pow100(pcos) : 1.0;
    for (let i = 0; i < 4; i++) {
      let s = 0.0;
      for (let j = 0; j < 4; j++) s -= dedth[4 * i + j]! * ee[j]!;
      vv[i] = s;
    }
    for (let i = 0; i < 4; i++)
      for (let j = 0; j < 4; j++) {
        let s = 0.0;
        for (let k = 0; k < 4; k++) s += dedth[4 * i + k]! * dedth[4 * j + k]!;
        dedth2[4 * i + j] = s;
      }
    for (let i = 0; i < 4; i++) diag[i] = dedth2[5 * i]!;

    let nit2 = 0;
    while (ssq >= ssqo && nit2 < 1000) {
      for (let i = 0; i < 4; i++) dedth2[5 * i] = diag[i]! * (1.0 + alpha);
      invert4(dedth2, inv2);
      for (let i = 0; i < 4; i++) {
        let s = 0.0;
        for (let j = 0; j < 4; j++) s += (dd * inv2[4 * i + j]! * vv[j]!) / 16.0;
        vt[i] = s;
      }
      for (let i = 0; i < 3; i++) r[i] = r[i]! + vt[i]!;
      d1 += vt[3]!;
      ssqo = ssq;
      ssq = residuals(r, p, planeN, vs4, d1);
      alpha *= 4.0;
      nit2++;
    }
    alpha /= 8.0;
    let fakt = 0.5;
    nit2 = 0;
    while (ssq <= ssqo && nit2 < 1000) {
      fakt *= 2.0;
      for (let i = 0; i < 3; i++) r[i] = r[i]! + vt[i]! * fakt;
      d1 += vt[3]! * fakt;
      ssqo = ssq;
      ssq = residuals(r, p, planeN, vs4, d1);
      nit2++;
    }
    for (let i = 0; i < 3; i++) r[i] = r[i]! - vt[i]! * fakt;
    d1 -= vt[3]! * fakt;
    ssq = residuals(r, p, planeN, vs4, d1);
    ssqo = ssq;
  }
}

/** Inverse of a 4x4 matrix (row-major) by Gauss-Jordan elimination with partial pivoting. */
function invert4(src: Float64Array, dst: Float64Array): void {
  lu.set(src);
  dst.fill(0);
  dst[0] = 1;
  dst[5] = 1;
  dst[10] = 1;
  dst[15] = 1;
  for (let c = 0; c < 4; c++) {
    let piv = c;
    for (let r = c + 1; r < 4; r++) if (Math.abs(lu[4 * r + c]!) > Math.abs(lu[4 * piv + c]!)) piv = r;
    if (piv !== c)
      for (let k = 0; k < 4; k++) {
        let x = lu[4 * c + k]!;
        lu[4 * c + k] = lu[4 * piv + k]!;
        lu[4 * piv + k] = x;
        x = dst[4 * c + k]!;
        dst[4 * c + k] = dst[4 * piv + k]!;
        dst[4 * piv + k] = x;
      }
    const d = lu[5 * c]!;
    for (let k = 0; k < 4; k++) {
      lu[4 * c + k] = lu[4 * c + k]! / d;
      dst[4 * c + k] = dst[4 * c + k]! / d;
    }
    for (let r = 0; r < 4; r++) {
      if (r === c) continue;
      const f = lu[4 * r + c]!;
      if (f === 0) continue;
      for (let k = 0; k < 4; k++) {
        lu[4 * r + k] = lu[4 * r + k]! - f * lu[4 * c + k]!;
        dst[4 * r + k] = dst[4 * r + k]! - f * dst[4 * c + k]!;
      }
    }
  }
}

// ---- CalcDistanceOnEllipsoid: the plane's cut from r1 to r2 in chords of 1 mm ----

const dr = v3();
const ar1 = v3();
const ar2 = v3();
const vsy = v3();
const vsz = v3();
const a0 = v3();
const rr = v3();

function distanceOnEllipsoid(
  r1: V3,
  r2: V3,
  planeN: V3,
  vs4: number,
  farSide: boolean,
  result: WrapResult,
): void {
  const factor = result.factor;
  sub(dr, r1, r2);
  const len = norm(dr) / factor;
  result.clearSurface();
  if (len < DESIRED_SEG_LENGTH) {
    result.appendSurface(r1[0]!, r1[1]!, r1[2]!);
    result.appendSurface(r2[0]!, r2[1]!, r2[2]!);
    result.wrapPathLength = len * factor;
    return;
  }
  let numPathSegments = Math.trunc(len / DESIRED_SEG_LENGTH);
  if (numPathSegments <= 0) {
    result.wrapPathLength = len;
    return;
  }
  if (numPathSegments > MAX_PATH_SEGMENTS) numPathSegments = MAX_PATH_SEGMENTS;
  const numInteriorPts = numPathSegments - 1;

  let imax = 0;
  for (let i = 1; i < 3; i++) if (Math.abs(planeN[i]!) > Math.abs(planeN[imax]!)) imax = i;
  // u = the unit vector of axis imax: vs.u = vs[imax]
  const muA = (-dot(planeN, m) - vs4) / planeN[imax]!;
  for (let i = 0; i < 3; i++) a0[i] = m[i]! + muA * (i === imax ? 1.0 : 0.0);
  sub(ar1, r1, a0);
  normalizeOrZero(ar1, ar1);
  sub(ar2, r2, a0);
  normalizeOrZero(ar2, ar2);
  const phi0 = acos(dot(ar1, ar2));
  const dphi = farSide ? -(2 * Math.PI - phi0) / numPathSegments : phi0 / numPathSegments;
  cross(vsz, ar1, ar2);
  normalizeOrZero(vsz, vsz);
  cross(vsy, vsz, ar1);

  let px = r1[0]!;
  let py = r1[1]!;
  let pz = r1[2]!;
  result.appendSurface(px, py, pz);
  let length = 0.0;
  for (let i = 0; i < numInteriorPts; i++) {
    const phi = (i + 1) * dphi;
    const c = cos(phi);
    const s = sin(phi);
    for (let j = 0; j < 3; j++) rr[j] = ar1[j]! * c + vsy[j]! * s + vsz[j]! * 0;
    let fa = 0;
    let fb = 0;
    let fc = 0;
    for (let j = 0; j < 3; j++) {
      const g1 = rr[j]! / a[j]!;
      const g2 = (a0[j]! - m[j]!) / a[j]!;
      fa += g1 * g1;
      fb += g1 * g2;
      fc += g2 * g2;
    }
    fb *= 2.0;
    fc -= 1.0;
    const mu3 = (-fb + Math.sqrt(fb * fb - 4.0 * fa * fc)) / (2.0 * fa);
    const qx = a0[0]! + mu3 * rr[0]!;
    const qy = a0[1]! + mu3 * rr[1]!;
    const qz = a0[2]! + mu3 * rr[2]!;
    result.appendSurface(qx, qy, qz);
    length += Math.sqrt((qx - px) * (qx - px) + (qy - py) * (qy - py) + (qz - pz) * (qz - pz));
    px = qx;
    py = qy;
    pz = qz;
  }
  result.appendSurface(r2[0]!, r2[1]!, r2[2]!);
  const ex = r2[0]! - px;
  const ey = r2[1]! - py;
  const ez = r2[2]! - pz;
  length += Math.sqrt(ex * ex + ey * ey + ez * ez);
  result.wrapPathLength = length;
}

// ---- Eberly's closest point on the ellipsoid (WrapEllipsoid::findClosestPoint, closestPointToEllipse) ----

const ce = { x: 0, y: 0 };

/**
 * The point of the ellipsoid (semi-axes a, normalised) closest to (u, v, w), into out[o..o+2]; left as it
 * was when the general case's 64 Newton steps do not converge (as OpenSim leaves it). `axis` >= 0 solves in
 * that coordinate plane; -1 picks the plane the point lies in (the narrowest section), if any. `dims` only
 * orders the sections.
 */
function closestPoint(
  dims: V3,
  u: number,
  v: number,
  wv: number,
  out: Float64Array,
  o: number,
  axis: number,
): void {
  const ax = a[0]!;
  const bx = a[1]!;
  const cx = a[2]!;
  let special = axis;
  if (special < 0) {
    let minSum = Number.POSITIVE_INFINITY;
    for (let i = 0; i < 3; i++) {
      const q = i === 0 ? u : i === 1 ? v : wv;
      if (equalWithinError(0.0, q)) {
        let sum = 0;
        for (let j = 0; j < 3; j++) if (j !== i) sum += dims[j]!;
        if (minSum > sum) {
          special = i;
          minSum = sum;
        }
      }
    }
  }
  if (special === 0) {
    out[o] = u;
    closestPointToEllipse(bx, cx, v, wv);
    out[o + 1] = ce.x;
    out[o + 2] = ce.y;
    return;
  }
  if (special === 1) {
    out[o + 1] = v;
    closestPointToEllipse(cx, ax, wv, u);
    out[o + 2] = ce.x;
    out[o] = ce.y;
    return;
  }
  if (special === 2) {
    out[o + 2] = wv;
    closestPointToEllipse(ax, bx, u, v);
    out[o] = ce.x;
    out[o + 1] = ce.y;
    return;
  }
  const a2 = ax * ax;
  const b2 = bx * bx;
  const c2 = cx * cx;
  const a2u2 = a2 * (u * u);
  const b2v2 = b2 * (v * v);
  const c2w2 = c2 * (wv * wv);
  let tt: number;
  if ((u / ax) * (u / ax) + (v / bx) * (v / bx) + (wv / cx) * (wv / cx) < 1.0) tt = 0.0;
  else {
    let max = ax;
    if (bx > max) max = bx;
    if (cx > max) max = cx;
    tt = max * Math.sqrt(u * u + v * v + wv * wv);
  }
  for (let i = 0; i < 64; i++) {
    const P = tt + a2;
    const P2 = P * P;
    const Q = tt + b2;
    const Q2 = Q * Q;
    const R = tt + c2;
    const R2 = R * R;
    const f = P2 * Q2 * R2 - a2u2 * Q2 * R2 - b2v2 * P2 * R2 - c2w2 * P2 * Q2;
    if (Math.abs(f) < 1e-9) {
      out[o] = (a2 * u) / P;
      out[o + 1] = (b2 * v) / Q;
      out[o + 2] = (c2 * wv) / R;
      return;
    }
    const PQ = P * Q;
    const PR = P * R;
    const QR = Q * R;
    const PQR = P * Q * R;
    const fp = 2.0 * (PQR * (QR + PR + PQ) - a2u2 * QR * (Q + R) - b2v2 * PR * (P + R) - c2w2 * PQ * (P + Q));
    tt -= f / fp;
  }
}

/** The point of the ellipse (x/a)^2 + (y/b)^2 = 1 closest to (u, v), into `ce`. */
function closestPointToEllipse(ea: number, eb: number, u: number, v: number): void {
  const a2 = ea * ea;
  const b2 = eb * eb;
  const a2u2 = a2 * (u * u);
  const b2v2 = b2 * (v * v);
  const nearX = equalWithinError(0.0, u);
  const nearY = equalWithinError(0.0, v);
  if (nearX && nearY) {
    if (ea < eb) {
      ce.x = u < 0.0 ? -ea : ea;
      ce.y = v;
    } else {
      ce.x = u;
      ce.y = v < 0.0 ? -eb : eb;
    }
    return;
  }
  if (nearX) {
    if (ea >= eb || Math.abs(v) >= eb - a2 / eb) {
      ce.x = u;
      ce.y = v >= 0 ? eb : -eb;
    } else {
      ce.y = (b2 * v) / (b2 - a2);
      const ydb = ce.y / eb;
      ce.x = ea * Math.sqrt(Math.abs(1 - ydb * ydb));
    }
    return;
  }
  if (nearY) {
    if (eb >= ea || Math.abs(u) >= ea - b2 / ea) {
      ce.x = u >= 0 ? ea : -ea;
      ce.y = v;
    } else {
      ce.x = (a2 * u) / (a2 - b2);
      const xda = ce.x / ea;
      ce.y = eb * Math.sqrt(Math.abs(1 - xda * xda));
    }
    return;
  }
  let tt: number;
  if ((u / ea) * (u / ea) + (v / eb) * (v / eb) < 1.0) tt = 0.0;
  else tt = Math.max(eb, ea) * Math.sqrt(u * u + v * v);
  let P = 0;
  let Q = 0;
  for (let i = 0; i < 64; i++) {
    P = tt + a2;
    const P2 = P * P;
    Q = tt + b2;
    const Q2 = Q * Q;
    const f = P2 * Q2 - a2u2 * Q2 - b2v2 * P2;
    if (Math.abs(f) < 1e-9) break;
    const fp = 2.0 * (P * Q * (P + Q) - a2u2 * Q - b2v2 * P);
    tt -= f / fp;
  }
  ce.x = (a2 * u) / P;
  ce.y = (b2 * v) / Q;
}
