// WrapTorus::wrapLine of OpenSim 4.6 (opensim-core OpenSim/Simulation/Wrap/WrapTorus.cpp): a torus about its
// frame's z (ring radius outer_radius, tube radius inner_radius). OpenSim finds the point of the ring's
// circle closest to the line p1-p2 by MINPACK's lmdif (OpenSim/Common/Lmdif.cpp: one unknown, one residual,
// ftol = xtol = 1e-4, OpenSim's fixed forward-difference step 1e-5), from both ends, keeps the better, and
// wraps over a cylinder of the tube's radius put there (its axis along the ring's tangent; as OpenSim builds
// that cylinder without a model its quadrant stays the default +x and its tangent points are refined). The
// torus answers "wrapped" whatever the cylinder found, as OpenSim's does. lmdif is ported here for its one-
// dimensional case, step for step (QR of a 1x1 Jacobian, the Levenberg-Marquardt parameter, the trust region).
import { wrapCylinder } from './cylinder.ts';
import { NO_WRAP, WRAPPED, type WrapAction, type WrapResult } from './result.ts';
import { type V3, v3 } from './vec.ts';
import { dsign, normalizeOrZero } from './wrapMath.ts';

/** WrapTorus.cpp CYL_LENGTH. */
const CYL_LENGTH = 10000.0;
/** Lmdif.cpp MACHEP and DWARF. */
const MACHEP = 1.2e-16;
const DWARF = 1.0e-38;

export interface TorusShape {
  innerRadius: number;
  outerRadius: number;
  wrapAxis: number;
  wrapSign: number;
}

// The line and ring of WrapTorus::calcCircleResids.
let cbP1x = 0;
let cbP1y = 0;
let cbP1z = 0;
let cbP2x = 0;
let cbP2y = 0;
let cbP2z = 0;
let cbR = 0;

/** WrapTorus::calcCircleResids: the derivative of the squared distance to the ring along the line at u. */
function circleResid(u: number): number {
  const mag = Math.sqrt(
    (cbP2x - cbP1x) * (cbP2x - cbP1x) + (cbP2y - cbP1y) * (cbP2y - cbP1y) + (cbP2z - cbP1z) * (cbP2z - cbP1z),
  );
  const nx = (cbP2x - cbP1x) / mag;
  const ny = (cbP2y - cbP1y) / mag;
  const nz = (cbP2z - cbP1z) / mag;
  const c2 = 2.0 * (cbP1x * nx + cbP1y * ny + cbP1z * nz);
  const c3 = cbP1x * nx + cbP1y * ny;
  const c4 = nx * nx + ny * ny;
  const c5 = cbP1x * cbP1x + cbP1y * cbP1y;
  return c2 + 2.0 * u - (2.0 * cbR * (2.0 * c4 * u + 2.0 * c3)) / Math.sqrt(u * u * c4 + 2.0 * c3 * u + c5);
}

/** lmdif_C for m = n = 1 with WrapTorus's settings (mode 1, factor 0.2, maxfev 500, gtol 0): the solution u. */
function lmdif1(): number {
  const ftol = 1e-4;
  const xtol = 1e-4;
  const factor = 0.2;
  const maxfev = 500;
  let x = 0.0;
  let fvec = circleResid(x);
  let nfev = 1;
  let fnorm = Math.abs(fvec);
  let par = 0.0;
  let iter = 1;
  let diag = 0;
  let delta = 0;
  let xnorm = 0;
  for (;;) {
    // the Jacobian by OpenSim's fixed forward difference
    const h = 1e-5;
    const fjac0 = (circleResid(x + h) - fvec) / h;
    // qrfac of the 1x1 matrix: R = -J, column norm |J|
    const acnorm = Math.abs(fjac0);
    const r = fjac0 === 0 ? -0 : -fjac0;
    const householder = fjac0 === 0 ? 0 : 2;
    if (iter === 1) {
      diag = acnorm === 0 ? 1 : acnorm;
      xnorm = Math.abs(diag * x);
      delta = factor * xnorm;
      if (Math.abs(delta) <= 1e-4) delta = factor;
    }
    // (Q transpose) fvec
    let qtf = fvec;
    if (householder !== 0) {
      const sum = householder * fvec;
      const temp = -sum / householder;
      qtf = fvec + householder * temp;
    }
    // the scaled gradient's norm
    let gnorm = 0.0;
    if (fnorm !== 0 && acnorm !== 0) gnorm = Math.max(gnorm, Math.abs((r * (qtf / fnorm)) / acnorm));
    if (gnorm <= 0) return x;
    diag = Math.max(diag, acnorm);

    for (;;) {
      par = lmpar1(r, diag, qtf, delta, par);
      const step = -lmparX;
      const x1 = x + step;
      const pnorm = Math.abs(diag * step);
      if (iter === 1) delta = Math.min(delta, pnorm);
      const f1 = circleResid(x1);
      nfev += 1;
      const fnorm1 = Math.abs(f1);
      let actred = -1.0;
      if (0.1 * fnorm1 < fnorm) {
        const t = fnorm1 / fnorm;
        actred = 1.0 - t * t;
      }
      const temp1 = Math.abs(0 + r * step) / fnorm;
      const temp2 = (Math.sqrt(par) * pnorm) / fnorm;
      const prered = temp1 * temp1 + (temp2 * temp2) / 0.5;
      const dirder = -(temp1 * temp1 + temp2 * temp2);
      let ratio = 0.0;
      if (prered !== 0) ratio = actred / prered;
      if (ratio <= 0.25) {
        let temp = actred >= 0 ? 0.5 : (0.5 * dirder) / (dirder + 0.5 * actred);
        if (0.1 * fnorm1 >= fnorm || temp < 0.1) temp = 0.1;
        delta = temp * Math.min(delta, pnorm / 0.1);
        par = par / temp;
      } else if (par === 0 || ratio >= 0.75) {
        delta = pnorm / 0.5;
        par = 0.5 * par;
      }
      if (ratio >= 1e-4) {
        x = x1;
        xnorm = Math.abs(diag * x);
        fvec = f1;
        fnorm = fnorm1;
        iter += 1;
      }
      let info = 0;
      if (Math.abs(actred) <= ftol && prered <= ftol && 0.5 * ratio <= 1) info = 1;
      if (delta <= xtol * xnorm) info = 2;
      if (info !== 0) return x;
      if (nfev >= maxfev) info = 5;
      if (Math.abs(actred) <= MACHEP && prered <= MACHEP && 0.5 * ratio <= 1) info = 6;
      if (delta <= MACHEP * xnorm) info = 7;
      if (gnorm <= MACHEP) info = 8;
      if (info !== 0) return x;
      if (ratio >= 1e-4) break;
    }
  }
}

/** lmpar's x (the step before its sign flip). */
let lmparX = 0;

/** lmpar for n = 1: the Levenberg-Marquardt parameter for the trust radius delta; the step in lmparX. */
function lmpar1(r: number, diag: number, qtb: number, delta: number, parIn: number): number {
  let par = parIn;
  const nsing = r === 0 ? 0 : 1;
  let x = nsing === 0 ? 0 : qtb / r;
  let iter = 0;
  let dxnorm = Math.abs(diag * x);
  let fp = dxnorm - delta;
  if (fp <= 0.1 * delta) {
    lmparX = x;
    return 0;
  }
  let parl = 0.0;
  if (nsing >= 1) {
    const w = (diag * ((diag * x) / dxnorm) - 0) / r;
    const temp = Math.abs(w);
    parl = fp / delta / temp / temp;
  }
  const gnorm = Math.abs((r * qtb) / diag);
  let paru = gnorm / delta;
  if (paru === 0) paru = DWARF / Math.min(delta, 0.1);
  par = Math.max(par, parl);
  par = Math.min(par, paru);
  if (par === 0) par = gnorm / dxnorm;
  for (;;) {
    iter += 1;
    if (par === 0) par = Math.max(DWARF, 0.001 * paru);
    const d = Math.sqrt(par) * diag;
    // qrsolv: eliminate d from [r; d] by a Givens rotation
    let rr = r;
    let wa = qtb;
    let sdiag = 0;
    if (d !== 0) {
      sdiag = d;
      let sin: number;
      let cos: number;
      if (Math.abs(rr) < Math.abs(sdiag)) {
        const cotan = rr / sdiag;
        sin = 0.5 / Math.sqrt(0.25 + 0.25 * cotan * cotan);
        cos = sin * cotan;
      } else {
        const tan = sdiag / rr;
        cos = 0.5 / Math.sqrt(0.25 + 0.25 * tan * tan);
        sin = cos * tan;
      }
      rr = cos * rr + sin * sdiag;
      wa = cos * wa + sin * 0;
    }
    sdiag = rr;
    x = sdiag === 0 ? 0 : (wa - 0) / sdiag;
    dxnorm = Math.abs(diag * x);
    const previousFp = fp;
    fp = dxnorm - delta;
    if (Math.abs(fp) <= 0.1 * delta || (parl === 0 && fp <= previousFp && previousFp < 0) || iter === 10)
      break;
    const w = (diag * ((diag * x) / dxnorm)) / sdiag;
    const temp = Math.abs(w);
    const parc = fp / delta / temp / temp;
    if (fp > 0) parl = Math.max(parl, par);
    if (fp < 0) paru = Math.min(paru, par);
    par = Math.max(parl, par + parc);
  }
  lmparX = x;
  return par;
}

const a1 = v3();
const a2 = v3();

/** WrapTorus::findClosestPoint: the ring point nearest the line, into `out`; false if no side qualifies. */
function closestRingPoint(
  radius: number,
  p1: V3,
  p2: V3,
  wrapSign: number,
  wrapAxis: number,
  out: V3,
): boolean {
  cbP1x = p1[0]!;
  cbP1y = p1[1]!;
  cbP1z = p1[2]!;
  cbP2x = p2[0]!;
  cbP2y = p2[1]!;
  cbP2z = p2[2]!;
  cbR = radius;
  let u = lmdif1();
  const dx = p2[0]! - p1[0]!;
  const dy = p2[1]! - p1[1]!;
  const dz = p2[2]! - p1[2]!;
  let mag = Math.sqrt(dx * dx + dy * dy + dz * dz);
  a1[0] = p1[0]! + u * (dx / mag);
  a1[1] = p1[1]! + u * (dy / mag);
  a1[2] = p1[2]! + u * (dz / mag);
  const d1 = ringDistance(a1, radius);

  cbP1x = p2[0]!;
  cbP1y = p2[1]!;
  cbP1z = p2[2]!;
  cbP2x = p1[0]!;
  cbP2y = p1[1]!;
  cbP2z = p1[2]!;
  u = lmdif1();
  mag = Math.sqrt(dx * dx + dy * dy + dz * dz);
  a2[0] = p2[0]! + u * ((p1[0]! - p2[0]!) / mag);
  a2[1] = p2[1]! + u * ((p1[1]! - p2[1]!) / mag);
  a2[2] = p2[2]! + u * ((p1[2]! - p2[2]!) / mag);
  const d2 = ringDistance(a2, radius);

  let better: V3;
  if (wrapSign !== 0) {
    const on1 = dsign(a1[wrapAxis]!) === wrapSign;
    const on2 = dsign(a2[wrapAxis]!) === wrapSign;
    if (on1 && on2) better = d1 < d2 ? a1 : a2;
    else if (on1) better = a1;
    else if (on2) better = a2;
    else return false;
  } else better = d1 < d2 ? a1 : a2;
  mag = Math.sqrt(better[0]! * better[0]! + better[1]! * better[1]!);
  out[0] = (better[0]! * radius) / mag;
  out[1] = (better[1]! * radius) / mag;
  out[2] = 0.0;
  return true;
}

function ringDistance(p: V3, radius: number): number {
  const x = p[0]!;
  const y = p[1]!;
  const z = p[2]!;
  return Math.sqrt(x * x + y * y + z * z + radius * radius - 2.0 * radius * Math.sqrt(x * x + y * y));
}

const closest = v3();
const cylX = v3();
const rot = new Float64Array(9);
const shift = v3();
const q1 = v3();
const q2 = v3();
const cylinder = { radius: 0, length: CYL_LENGTH, wrapAxis: 0, wrapSign: 1 };

/** Torus frame -> the cylinder's: R p + shift (R's rows the cylinder's axes in the torus frame). */
function toCylinder(p: V3, out: V3): void {
  const x = p[0]!;
  const y = p[1]!;
  const z = p[2]!;
  out[0] = rot[0]! * x + rot[1]! * y + rot[2]! * z + shift[0]!;
  out[1] = rot[3]! * x + rot[4]! * y + rot[5]! * z + shift[1]!;
  out[2] = rot[6]! * x + rot[7]! * y + rot[8]! * z + shift[2]!;
}

function fromCylinder(p: Float64Array, o: number): void {
  const x = p[o]! - shift[0]!;
  const y = p[o + 1]! - shift[1]!;
  const z = p[o + 2]! - shift[2]!;
  p[o] = rot[0]! * x + rot[3]! * y + rot[6]! * z;
  p[o + 1] = rot[1]! * x + rot[4]! * y + rot[7]! * z;
  p[o + 2] = rot[2]! * x + rot[5]! * y + rot[8]! * z;
}

export function wrapTorus(shape: TorusShape, p1: V3, p2: V3, result: WrapResult): WrapAction {
  if (!closestRingPoint(shape.outerRadius, p1, p2, shape.wrapSign, shape.wrapAxis, closest)) return NO_WRAP;
  cylinder.radius = shape.innerRadius;
  closest[0] = -closest[0]!;
  closest[1] = -closest[1]!;
  closest[2] = -closest[2]!;
  normalizeOrZero(cylX, closest);
  // rows: x = -closest direction, y = (0, 0, -1), z = x cross y
  rot[0] = cylX[0]!;
  rot[1] = cylX[1]!;
  rot[2] = cylX[2]!;
  rot[3] = 0.0;
  rot[4] = 0.0;
  rot[5] = -1.0;
  rot[6] = cylX[1]! * -1.0 - cylX[2]! * 0.0;
  rot[7] = cylX[2]! * 0.0 - cylX[0]! * -1.0;
  rot[8] = cylX[0]! * 0.0 - cylX[1]! * 0.0;
  shift.fill(0);
  toCylinder(closest, q1);
  shift.set(q1);
  toCylinder(p1, q1);
  toCylinder(p2, q2);
  const r = wrapCylinder(cylinder, q1, q2, result, true);
  if (r.flag && r.action > 0) {
    fromCylinder(result.r1, 0);
    fromCylinder(result.r2, 0);
    const n = Math.min(result.surfaceCount, result.surface.length / 3);
    for (let i = 0; i < n; i++) fromCylinder(result.surface, 3 * i);
  }
  return WRAPPED;
}
