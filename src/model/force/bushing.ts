// OpenSim's BushingForce (opensim-core OpenSim/Simulation/Model/BushingForce.cpp), which adds Simbody's
// Force::LinearBushing (simbody Simbody/src/Force_LinearBushing.cpp: ensurePositionCacheValid,
// ensureVelocityCacheValid, ensureForceCacheValid) between frame F on body 1 (X_B1F) and frame M on body 2
// (X_B2M):
// - X_GF = X_GB1 X_B1F, X_GM = X_GB2 X_B2M, X_FM = ~X_GF X_GM; the six coordinates q are R_FM's body-fixed
//   X-Y-Z angles (SimTK Rotation::convertThreeAxesBodyFixedRotationToThreeAngles, SimTKcommon/Mechanics/src/
//   Rotation.cpp) and p_FM;
// - their rates: V_GF = (w1, v1 + w1 x p_B1F_G), V_GM likewise, V_FM = ~R_GF (w2 - w1, (v_M - v_F) - w1 x p_FM_G),
//   qdot = (N_FM ~R_FM w_FM, v_FM), N_FM = Rotation::calcNForBodyXYZInBodyFrame(q) (Rotation.h);
// - f = -(k q + c qdot) on body 2, its moment ~N_FM f_rot in M (then in G), its force R_GF f_trans at M's
//   origin; -(moment + p_FM_G x force) and -force on body 1 at F's origin; each shifted to its body's origin.
// Singular where the second angle reaches +-90 deg (1 / cos q1), as Simbody's.
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import { atan2, cos, sin } from '../math/libm.ts';
import * as m3 from '../math/mat3.ts';
import { quatToMatrix } from '../math/quat.ts';
import type { BushingForce } from '../schema.ts';

/** A BushingForce on the bodies of a pose array (indices; -1: the ground), its frames as rotation and offset. */
export interface BushingOnBodies {
  readonly body1: number;
  readonly body2: number;
  /** R_B1F (row-major) and p_B1F; R_B2M and p_B2M. */
  readonly r1: Float64Array;
  readonly p1: Float64Array;
  readonly r2: Float64Array;
  readonly p2: Float64Array;
  /** Stiffness and damping on (rot x, rot y, rot z, x, y, z). */
  readonly k: Float64Array;
  readonly c: Float64Array;
}

export function bushingOnBodies(b: BushingForce, bodyIndex: (body: string) => number): BushingOnBodies {
  const rot = (o: readonly [number, number, number]) =>
    Float64Array.from(m3.fromBodyFixedXYZ(o[0], o[1], o[2]));
  return {
    body1: bodyIndex(b.body1),
    body2: bodyIndex(b.body2),
    r1: rot(b.frame1.orientation),
    p1: Float64Array.from(b.frame1.translation),
    r2: rot(b.frame2.orientation),
    p2: Float64Array.from(b.frame2.translation),
    k: Float64Array.from([...b.rotationalStiffness, ...b.translationalStiffness]),
    c: Float64Array.from([...b.rotationalDamping, ...b.translationalDamping]),
  };
}

/**
 * SimTK's convertThreeAxesBodyFixedRotationToThreeAngles for X-Y-Z of a row-major rotation r[o..o+8], into
 * out[oo..oo+2]: theta2 from atan2(R02, sqrt((R00^2 + R01^2 + R12^2 + R22^2) / 2)), the others by atan2 away from
 * the singularity, split arbitrarily (theta3 = 0) at it.
 */
export function bodyFixedXYZInto(r: Float64Array, o: number, out: Float64Array, oo: number): void {
  const r00 = r[o]!;
  const r01 = r[o + 1]!;
  const r02 = r[o + 2]!;
  const r12 = r[o + 5]!;
  const r22 = r[o + 8]!;
  const rsum = Math.sqrt((r00 * r00 + r01 * r01 + r12 * r12 + r22 * r22) / 2);
  const theta2 = atan2(r02, rsum);
  let theta1: number;
  let theta3: number;
  // SimTK's 4 * Eps.
  if (rsum > 4 * Number.EPSILON) {
    theta1 = atan2(-r12, r22);
    theta3 = atan2(-r01, r00);
  } else if (r02 > 0) {
    // 2 sin(theta1 + theta3), 2 cos(theta1 + theta3).
    theta1 = atan2(r[o + 3]! + r[o + 7]!, r[o + 4]! - r[o + 6]!);
    theta3 = 0;
  } else {
    theta1 = atan2(r[o + 7]! - r[o + 3]!, r[o + 4]! + r[o + 6]!);
    theta3 = 0;
  }
  out[oo] = theta1;
  out[oo + 1] = theta2;
  out[oo + 2] = theta3;
}

// Scratch (row-major rotations, vectors): no allocation a step.
const RG1 = new Float64Array(9);
const RG2 = new Float64Array(9);
const RGF = new Float64Array(9);
const RGM = new Float64Array(9);
const RFM = new Float64Array(9);
const RT = new Float64Array(9);
const v = new Float64Array(48);
// Offsets into v.
const P_B1F = 0;
const P_B2M = 3;
const P_GF = 6;
const P_GM = 9;
const P_FM = 12;
const P_FM_G = 15;
const Q = 18;
const QD = 24;
const W = 30;
const T = 33;
const F = 36;
const IDENTITY = Float64Array.of(1, 0, 0, 0, 1, 0, 0, 0, 1);

/** out = a b (row-major 3x3). */
function mul(a: Float64Array, b: Float64Array, out: Float64Array): void {
  m3.multiplyInto(a, 0, b, 0, out, 0);
}

/** out[o..] = m x (m transposed when t) times x[xo..]. */
function apply(m: Float64Array, t: boolean, x: Float64Array, xo: number, out: Float64Array, o: number): void {
  const a = x[xo]!;
  const b = x[xo + 1]!;
  const c = x[xo + 2]!;
  for (let i = 0; i < 3; i++) {
    out[o + i] = t
      ? m[i]! * a + m[3 + i]! * b + m[6 + i]! * c
      : m[3 * i]! * a + m[3 * i + 1]! * b + m[3 * i + 2]! * c;
  }
}

function rotationOf(poses: Float64Array, body: number, out: Float64Array): void {
  if (body < 0) out.set(IDENTITY);
  else quatToMatrix(poses, POSE_STRIDE * body + 3, out, 0);
}

/**
 * Adds the bushing's force to the bodies' wrenches (WRENCH_STRIDE: force, torque about the body's origin, in
 * ground) at the poses (POSE_STRIDE) and velocities (VELOCITY_STRIDE: the origin's velocity, then the angular
 * velocity, in ground); the ground's share is dropped. `deflection`, when given, gets q and qdot (12).
 */
export function addBushingWrenches(
  b: BushingOnBodies,
  poses: Float64Array,
  velocities: Float64Array,
  wrenches: Float64Array,
  deflection?: Float64Array,
): void {
  const o1 = POSE_STRIDE * b.body1;
  const o2 = POSE_STRIDE * b.body2;
  rotationOf(poses, b.body1, RG1);
  rotationOf(poses, b.body2, RG2);
  // X_GF = X_GB1 X_B1F, X_GM = X_GB2 X_B2M.
  mul(RG1, b.r1, RGF);
  mul(RG2, b.r2, RGM);
  apply(RG1, false, b.p1, 0, v, P_B1F);
  apply(RG2, false, b.p2, 0, v, P_B2M);
  for (let i = 0; i < 3; i++) {
    v[P_GF + i] = (b.body1 < 0 ? 0 : poses[o1 + i]!) + v[P_B1F + i]!;
    v[P_GM + i] = (b.body2 < 0 ? 0 : poses[o2 + i]!) + v[P_B2M + i]!;
    v[T + i] = v[P_GM + i]! - v[P_GF + i]!;
  }
  // X_FM = ~X_GF X_GM: R_FM = ~R_GF R_GM, p_FM = ~R_GF (p_GM - p_GF).
  for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) RT[3 * i + j] = RGF[3 * j + i]!;
  mul(RT, RGM, RFM);
  apply(RGF, true, v, T, v, P_FM);
  apply(RGF, false, v, P_FM, v, P_FM_G);
  bodyFixedXYZInto(RFM, 0, v, Q);
  for (let i = 0; i < 3; i++) v[Q + 3 + i] = v[P_FM + i]!;

  // Velocities: V_GF, V_GM at the frames' origins.
  const a1 = VELOCITY_STRIDE * b.body1;
  const a2 = VELOCITY_STRIDE * b.body2;
  const w1x = b.body1 < 0 ? 0 : velocities[a1 + 3]!;
  const w1y = b.body1 < 0 ? 0 : velocities[a1 + 4]!;
  const w1z = b.body1 < 0 ? 0 : velocities[a1 + 5]!;
  const w2x = b.body2 < 0 ? 0 : velocities[a2 + 3]!;
  const w2y = b.body2 < 0 ? 0 : velocities[a2 + 4]!;
  const w2z = b.body2 < 0 ? 0 : velocities[a2 + 5]!;
  const s1x = v[P_B1F]!;
  const s1y = v[P_B1F + 1]!;
  const s1z = v[P_B1F + 2]!;
  const s2x = v[P_B2M]!;
  const s2y = v[P_B2M + 1]!;
  const s2z = v[P_B2M + 2]!;
  const vfx = (b.body1 < 0 ? 0 : velocities[a1]!) + (w1y * s1z - w1z * s1y);
  const vfy = (b.body1 < 0 ? 0 : velocities[a1 + 1]!) + (w1z * s1x - w1x * s1z);
  const vfz = (b.body1 < 0 ? 0 : velocities[a1 + 2]!) + (w1x * s1y - w1y * s1x);
  const vmx = (b.body2 < 0 ? 0 : velocities[a2]!) + (w2y * s2z - w2z * s2y);
  const vmy = (b.body2 < 0 ? 0 : velocities[a2 + 1]!) + (w2z * s2x - w2x * s2z);
  const vmz = (b.body2 < 0 ? 0 : velocities[a2 + 2]!) + (w2x * s2y - w2y * s2x);
  // V_FM_G = V_GM - V_GF; V_FM = ~R_GF (w, v - w_GF x p_FM_G).
  const px = v[P_FM_G]!;
  const py = v[P_FM_G + 1]!;
  const pz = v[P_FM_G + 2]!;
  v[W] = w2x - w1x;
  v[W + 1] = w2y - w1y;
  v[W + 2] = w2z - w1z;
  v[T] = vmx - vfx - (w1y * pz - w1z * py);
  v[T + 1] = vmy - vfy - (w1z * px - w1x * pz);
  v[T + 2] = vmz - vfz - (w1x * py - w1y * px);
  apply(RGF, true, v, W, v, F);
  apply(RGF, true, v, T, v, QD + 3);
  // w_FM_M = ~R_FM w_FM; qdot_rot = N_FM w_FM_M.
  apply(RFM, true, v, F, v, W);
  const c1 = cos(v[Q + 1]!);
  const s1 = sin(v[Q + 1]!);
  const c2 = cos(v[Q + 2]!);
  const s2 = sin(v[Q + 2]!);
  const ooc1 = 1 / c1;
  const s2oc1 = s2 * ooc1;
  const c2oc1 = c2 * ooc1;
  // N = [c2/c1, -s2/c1, 0; s2, c2, 0; -s1 c2/c1, s1 s2/c1, 1].
  const n00 = c2oc1;
  const n01 = -s2oc1;
  const n10 = s2;
  const n11 = c2;
  const n20 = -s1 * c2oc1;
  const n21 = s1 * s2oc1;
  const wx = v[W]!;
  const wy = v[W + 1]!;
  const wz = v[W + 2]!;
  v[QD] = n00 * wx + n01 * wy;
  v[QD + 1] = n10 * wx + n11 * wy;
  v[QD + 2] = n20 * wx + n21 * wy + wz;

  // f = -(k q + c qdot).
  for (let i = 0; i < 6; i++) v[F + i] = -(b.k[i]! * v[Q + i]! + b.c[i]! * v[QD + i]!);
  if (deflection) {
    for (let i = 0; i < 6; i++) {
      deflection[i] = v[Q + i]!;
      deflection[6 + i] = v[QD + i]!;
    }
  }
  // mB2_M = ~N f_rot; mB2_G = R_GM mB2_M; fM_G = R_GF f_trans.
  const fa = v[F]!;
  const fb = v[F + 1]!;
  const fc = v[F + 2]!;
  v[W] = n00 * fa + n10 * fb + n20 * fc;
  v[W + 1] = n01 * fa + n11 * fb + n21 * fc;
  v[W + 2] = fc;
  apply(RGM, false, v, W, v, T);
  apply(RGF, false, v, F + 3, v, W);
  const mx = v[T]!;
  const my = v[T + 1]!;
  const mz = v[T + 2]!;
  const fx = v[W]!;
  const fy = v[W + 1]!;
  const fz = v[W + 2]!;
  // F_GM = (m, f); F_GF = (-(m + p_FM_G x f), -f); then each shifted to its body's origin.
  if (b.body2 >= 0) {
    const k = WRENCH_STRIDE * b.body2;
    wrenches[k] = wrenches[k]! + fx;
    wrenches[k + 1] = wrenches[k + 1]! + fy;
    wrenches[k + 2] = wrenches[k + 2]! + fz;
    wrenches[k + 3] = wrenches[k + 3]! + (mx + (s2y * fz - s2z * fy));
    wrenches[k + 4] = wrenches[k + 4]! + (my + (s2z * fx - s2x * fz));
    wrenches[k + 5] = wrenches[k + 5]! + (mz + (s2x * fy - s2y * fx));
  }
  if (b.body1 >= 0) {
    const tx = -(mx + (py * fz - pz * fy));
    const ty = -(my + (pz * fx - px * fz));
    const tz = -(mz + (px * fy - py * fx));
    const k = WRENCH_STRIDE * b.body1;
    wrenches[k] = wrenches[k]! - fx;
    wrenches[k + 1] = wrenches[k + 1]! - fy;
    wrenches[k + 2] = wrenches[k + 2]! - fz;
    wrenches[k + 3] = wrenches[k + 3]! + (tx + (s1y * -fz - s1z * -fy));
    wrenches[k + 4] = wrenches[k + 4]! + (ty + (s1z * -fx - s1x * -fz));
    wrenches[k + 5] = wrenches[k + 5]! + (tz + (s1x * -fy - s1y * -fx));
  }
}
