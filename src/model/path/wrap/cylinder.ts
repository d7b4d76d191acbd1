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
import { copy, nearer, set, type V3, v3, within } from './vec.ts';
import {
  closestPointOnLine,
  closestPointOnUnitLine,
  distanceSquaredPointToLine,
  dsign,
  EPS,
  intersectLineSegPlane,
  intersectLines,
  lines,
} from './wrapMath.ts';

/** WrapCylinder.cpp MAX_ITERATIONS of the tangency refinement. */
const MAX_ITERATIONS = 100;
/** WrapCylinder.cpp TANGENCY_THRESHOLD: 0.1 degree (its comment says 1). */
const TANGENCY_THRESHOLD = 0.1 * (Math.PI / 180);
/** WrapCylinder.cpp: surface points every 0.002 m. */
const SURFACE_STEP = 0.002;

const P0 = new Float64Array([0, 0, -1]);
const DN = new Float64Array([0, 0, 1]);

const r1a = v3();
const r1b = v3();
const r2a = v3();
const r2b = v3();
const p11 = v3();
const p22 = v3();
const r1p = v3();
const r2p = v3();
const axispt = v3();
const near12 = v3();
const near00 = v3();
const mpt = v3();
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

  // From here to the tangent points' slide along the axis, OpenSim's vector operations (WrapMath's
  // NormalizeOrZero, UnitVec3's division by the norm, cross and dot products, differences, squared distances)
  // are written out on scalars: the same operations in the same order, without the stores and loads of scratch
  // vectors between them (bit for bit on 400 000 random segments over every quadrant and on subject_walk_scaled's
  // run; about 14% of its wrapped paths' time).
  const n0 = DN[0]!;
  const n1 = DN[1]!;
  const n2 = DN[2]!;
  const p1x = p1[0]!;
  const p1y = p1[1]!;
  const p1z = p1[2]!;
  const p2x = p2[0]!;
  const p2y = p2[1]!;
  const p2z = p2[2]!;
  const c1x = p11[0]!;
  const c1y = p11[1]!;
  const c1z = p11[2]!;
  const c2x = p22[0]!;
  const c2y = p22[1]!;
  const c2z = p22[2]!;

  // tangent point candidates r1a, r1b from p1: vv = p1 - p11 normalized (or zero), its norm p11Dist
  let v1x = p1x - c1x;
  let v1y = p1y - c1y;
  let v1z = p1z - c1z;
  const p11Dist = Math.sqrt(v1x * v1x + v1y * v1y + v1z * v1z);
  if (p11Dist >= EPS) {
    const k = 1.0 / p11Dist;
    v1x = v1x * k;
    v1y = v1y * k;
    v1z = v1z * k;
  } else {
    v1x = 0;
    v1y = 0;
    v1z = 0;
  }
  let d1 = radius * (radius / p11Dist);
  const q1x = c1x + d1 * v1x;
  const q1y = c1y + d1 * v1y;
  const q1z = c1z + d1 * v1z;
  d1 = Math.sqrt(rSquared - d1 * d1);
  // uu = DN x vv
  const u1x = n1 * v1z - n2 * v1y;
  const u1y = n2 * v1x - n0 * v1z;
  const u1z = n0 * v1y - n1 * v1x;
  const r1ax = q1x + d1 * u1x;
  const r1ay = q1y + d1 * u1y;
  const r1az = q1z + d1 * u1z;
  const r1bx = q1x - d1 * u1x;
  const r1by = q1y - d1 * u1y;
  const r1bz = q1z - d1 * u1z;
  // and r2a, r2b from p2
  let v2x = p2x - c2x;
  let v2y = p2y - c2y;
  let v2z = p2z - c2z;
  const p22Dist = Math.sqrt(v2x * v2x + v2y * v2y + v2z * v2z);
  if (p22Dist >= EPS) {
    const k = 1.0 / p22Dist;
    v2x = v2x * k;
    v2y = v2y * k;
    v2z = v2z * k;
  } else {
    v2x = 0;
    v2y = 0;
    v2z = 0;
  }
  let d2 = radius * (radius / p22Dist);
  const q2x = c2x + d2 * v2x;
  const q2y = c2y + d2 * v2y;
  const q2z = c2z + d2 * v2z;
  d2 = Math.sqrt(rSquared - d2 * d2);
  const u2x = n1 * v2z - n2 * v2y;
  const u2y = n2 * v2x - n0 * v2z;
  const u2z = n0 * v2y - n1 * v2x;
  const r2ax = q2x + d2 * u2x;
  const r2ay = q2y + d2 * u2y;
  const r2az = q2z + d2 * u2z;
  const r2bx = q2x - d2 * u2x;
  const r2by = q2y - d2 * u2y;
  const r2bz = q2z - d2 * u2z;

  const r1 = result.r1;
  const r2 = result.r2;
  // which candidates become r1 and r2 (0: a a, 1: a b, 2: b a, 3: b b), for the warm start's key
  let choice: number;
  if (constrained) {
    const am1x = r1ax - c1x;
    const am1y = r1ay - c1y;
    const am1z = r1az - c1z;
    const bm1x = r1bx - c1x;
    const bm1y = r1by - c1y;
    const bm1z = r1bz - c1z;
    const am2x = r2ax - c2x;
    const am2y = r2ay - c2y;
    const am2z = r2az - c2z;
    const bm2x = r2bx - c2x;
    const bm2y = r2by - c2y;
    const bm2z = r2bz - c2z;
    const cosAlpha =
      (am1x * bm2x + am1y * bm2y + am1z * bm2z) /
      (Math.sqrt(am1x * am1x + am1y * am1y + am1z * am1z) *
        Math.sqrt(bm2x * bm2x + bm2y * bm2y + bm2z * bm2z));
    const cosBeta =
      (bm1x * am2x + bm1y * am2y + bm1z * am2z) /
      (Math.sqrt(bm1x * bm1x + bm1y * bm1y + bm1z * bm1z) *
        Math.sqrt(am2x * am2x + am2y * am2y + am2z * am2z));
    // alpha > beta, alpha = acos(cosAlpha), beta = acos(cosBeta): acos falls with a slope of at least 1 on
    // [-1, 1], so cosines more than 1e-12 apart order the angles beyond acos's ulp without evaluating it
    const alphaBeyond =
      Math.abs(cosAlpha) <= 1 && Math.abs(cosBeta) <= 1 && Math.abs(cosAlpha - cosBeta) > 1e-12
        ? cosAlpha < cosBeta
        : acos(cosAlpha) > acos(cosBeta);
    const a1On = dsign(wrapAxis === 0 ? r1ax : wrapAxis === 1 ? r1ay : r1az) === wrapSign;
    const b1On = dsign(wrapAxis === 0 ? r1bx : wrapAxis === 1 ? r1by : r1bz) === wrapSign;
    const a2On = dsign(wrapAxis === 0 ? r2ax : wrapAxis === 1 ? r2ay : r2az) === wrapSign;
    const b2On = dsign(wrapAxis === 0 ? r2bx : wrapAxis === 1 ? r2by : r2bz) === wrapSign;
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
    if (ab) {
      set(r1, r1ax, r1ay, r1az);
      set(r2, r2bx, r2by, r2bz);
    } else {
      set(r1, r1bx, r1by, r1bz);
      set(r2, r2ax, r2ay, r2az);
    }
    choice = ab ? 1 : 2;
    const s0 = r1[0]! - c1x + (r2[0]! - c2x);
    const s1 = r1[1]! - c1y + (r2[1]! - c2y);
    const s2 = r1[2]! - c1z + (r2[2]! - c2z);
    const m0 = r1[0]! - p1x + (r2[0]! - p2x);
    const m1 = r1[1]! - p1y + (r2[1]! - p2y);
    const m2 = r1[2]! - p1z + (r2[2]! - p2z);
    if (s0 * m0 + s1 * m1 + s2 * m2 < 0.0) longWrap = true;
  } else {
    // the four candidates' directions from their axis points, unitOrZero
    let am1x = r1ax - c1x;
    let am1y = r1ay - c1y;
    let am1z = r1az - c1z;
    let bm1x = r1bx - c1x;
    let bm1y = r1by - c1y;
    let bm1z = r1bz - c1z;
    let am2x = r2ax - c2x;
    let am2y = r2ay - c2y;
    let am2z = r2az - c2z;
    let bm2x = r2bx - c2x;
    let bm2y = r2by - c2y;
    let bm2z = r2bz - c2z;
    let m = Math.sqrt(am1x * am1x + am1y * am1y + am1z * am1z);
    if (m >= EPS) {
      const k = 1.0 / m;
      am1x = am1x * k;
      am1y = am1y * k;
      am1z = am1z * k;
    } else {
      am1x = 0;
      am1y = 0;
      am1z = 0;
    }
    m = Math.sqrt(bm1x * bm1x + bm1y * bm1y + bm1z * bm1z);
    if (m >= EPS) {
      const k = 1.0 / m;
      bm1x = bm1x * k;
      bm1y = bm1y * k;
      bm1z = bm1z * k;
    } else {
      bm1x = 0;
      bm1y = 0;
      bm1z = 0;
    }
    m = Math.sqrt(am2x * am2x + am2y * am2y + am2z * am2z);
    if (m >= EPS) {
      const k = 1.0 / m;
      am2x = am2x * k;
      am2y = am2y * k;
      am2z = am2z * k;
    } else {
      am2x = 0;
      am2y = 0;
      am2z = 0;
    }
    m = Math.sqrt(bm2x * bm2x + bm2y * bm2y + bm2z * bm2z);
    if (m >= EPS) {
      const k = 1.0 / m;
      bm2x = bm2x * k;
      bm2y = bm2y * k;
      bm2z = bm2z * k;
    } else {
      bm2x = 0;
      bm2y = 0;
      bm2z = 0;
    }
    const dot1 = am1x * am2x + am1y * am2y + am1z * am2z;
    const dot2 = am1x * bm2x + am1y * bm2y + am1z * bm2z;
    const dot3 = bm1x * am2x + bm1y * am2y + bm1z * am2z;
    const dot4 = bm1x * bm2x + bm1y * bm2y + bm1z * bm2z;
    if (dot1 > dot2 && dot1 > dot3 && dot1 > dot4) {
      set(r1, r1ax, r1ay, r1az);
      set(r2, r2ax, r2ay, r2az);
      choice = 0;
    } else if (dot2 > dot3 && dot2 > dot4) {
      set(r1, r1ax, r1ay, r1az);
      set(r2, r2bx, r2by, r2bz);
      choice = 1;
    } else if (dot3 > dot4) {
      set(r1, r1bx, r1by, r1bz);
      set(r2, r2ax, r2ay, r2az);
      choice = 2;
    } else {
      set(r1, r1bx, r1by, r1bz);
      set(r2, r2bx, r2by, r2bz);
      choice = 3;
    }
  }
  // (OpenSim then bisects the angle between r1 - p11 and r2 - p22 into a vector nothing reads: left out.)

  // the apex point, by the ratio of the p1-p11 and p2-p22 distances
  const t = p11Dist / (p11Dist + p22Dist);
  mpt[0] = p1x + t * (p2x - p1x);
  mpt[1] = p1y + t * (p2y - p1y);
  mpt[2] = p1z + t * (p2z - p1z);
  closestPointOnUnitLine(mpt, P0, DN, axispt);
  const mx = mpt[0]!;
  const my = mpt[1]!;
  const mz = mpt[2]!;
  const xx = axispt[0]!;
  const xy = axispt[1]!;
  const xz = axispt[2]!;

  // normal of the plane through p1, p2, axispt: unit(l1 x l2), then unitOrZero
  let l1x = p1x - xx;
  let l1y = p1y - xy;
  let l1z = p1z - xz;
  let m = Math.sqrt(l1x * l1x + l1y * l1y + l1z * l1z);
  if (m >= EPS) {
    const k = 1.0 / m;
    l1x = l1x * k;
    l1y = l1y * k;
    l1z = l1z * k;
  } else {
    l1x = 0;
    l1y = 0;
    l1z = 0;
  }
  let l2x = p2x - xx;
  let l2y = p2y - xy;
  let l2z = p2z - xz;
  m = Math.sqrt(l2x * l2x + l2y * l2y + l2z * l2z);
  if (m >= EPS) {
    const k = 1.0 / m;
    l2x = l2x * k;
    l2y = l2y * k;
    l2z = l2z * k;
  } else {
    l2x = 0;
    l2y = 0;
    l2z = 0;
  }
  let nx = l1y * l2z - l1z * l2y;
  let ny = l1z * l2x - l1x * l2z;
  let nz = l1x * l2y - l1y * l2x;
  m = Math.sqrt(nx * nx + ny * ny + nz * nz);
  nx = nx / m;
  ny = ny / m;
  nz = nz / m;
  m = Math.sqrt(nx * nx + ny * ny + nz * nz);
  if (m >= EPS) {
    const k = 1.0 / m;
    nx = nx * k;
    ny = ny * k;
    nz = nz * k;
  } else {
    nx = 0;
    ny = 0;
    nz = 0;
  }

  // vert1 = unitOrZero(DN x normal), vert2 = unitOrZero(normal x DN); the two apexes at the radius
  let w1x = n1 * nz - n2 * ny;
  let w1y = n2 * nx - n0 * nz;
  let w1z = n0 * ny - n1 * nx;
  m = Math.sqrt(w1x * w1x + w1y * w1y + w1z * w1z);
  if (m >= EPS) {
    const k = 1.0 / m;
    w1x = w1x * k;
    w1y = w1y * k;
    w1z = w1z * k;
  } else {
    w1x = 0;
    w1y = 0;
    w1z = 0;
  }
  let w2x = ny * n2 - nz * n1;
  let w2y = nz * n0 - nx * n2;
  let w2z = nx * n1 - ny * n0;
  m = Math.sqrt(w2x * w2x + w2y * w2y + w2z * w2z);
  if (m >= EPS) {
    const k = 1.0 / m;
    w2x = w2x * k;
    w2y = w2y * k;
    w2z = w2z * k;
  } else {
    w2x = 0;
    w2y = 0;
    w2z = 0;
  }
  const e1x = xx + radius * w1x;
  const e1y = xy + radius * w1y;
  const e1z = xz + radius * w1z;
  const e2x = xx + radius * w2x;
  const e2y = xy + radius * w2y;
  const e2z = xz + radius * w2z;
  const f1x = mx - e1x;
  const f1y = my - e1y;
  const f1z = mz - e1z;
  const f2x = mx - e2x;
  const f2y = my - e2y;
  const f2z = mz - e2z;
  const oneNearer = f1x * f1x + f1y * f1y + f1z * f1z < f2x * f2x + f2y * f2y + f2z * f2z;
  const firstApex = farSideWrap ? !oneNearer : oneNearer;
  const ax = firstApex ? e1x : e2x;
  const ay = firstApex ? e1y : e2y;
  const az = firstApex ? e1z : e2z;

  // slide r1, r2 along their lines of tangency to the plane through p1, p2 and the apex
  let ux = p1x - ax;
  let uy = p1y - ay;
  let uz = p1z - az;
  m = Math.sqrt(ux * ux + uy * uy + uz * uz);
  if (m >= EPS) {
    const k = 1.0 / m;
    ux = ux * k;
    uy = uy * k;
    uz = uz * k;
  } else {
    ux = 0;
    uy = 0;
    uz = 0;
  }
  let vx = p2x - ax;
  let vy = p2y - ay;
  let vz = p2z - az;
  m = Math.sqrt(vx * vx + vy * vy + vz * vz);
  if (m >= EPS) {
    const k = 1.0 / m;
    vx = vx * k;
    vy = vy * k;
    vz = vz * k;
  } else {
    vx = 0;
    vy = 0;
    vz = 0;
  }
  let px = uy * vz - uz * vy;
  let py = uz * vx - ux * vz;
  let pz = ux * vy - uy * vx;
  m = Math.sqrt(px * px + py * py + pz * pz);
  px = px / m;
  py = py / m;
  pz = pz / m;
  set(planeNormal, px, py, pz);
  const d = -p1x * px - p1y * py - p1z * pz;
  const r1x = r1[0]!;
  const r1y = r1[1]!;
  const r1z = r1[2]!;
  const r2x = r2[0]!;
  const r2y = r2[1]!;
  const r2z = r2[2]!;
  set(r1a, r1x - 10.0 * n0, r1y - 10.0 * n1, r1z - 10.0 * n2);
  set(r2a, r2x - 10.0 * n0, r2y - 10.0 * n1, r2z - 10.0 * n2);
  set(r1b, r1x + 10.0 * n0, r1y + 10.0 * n1, r1z + 10.0 * n2);
  set(r2b, r2x + 10.0 * n0, r2y + 10.0 * n1, r2z + 10.0 * n2);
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
