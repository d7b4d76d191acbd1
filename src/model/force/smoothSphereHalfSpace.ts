// OpenSim's SmoothSphereHalfSpaceForce (opensim-core OpenSim/Simulation/Model/SmoothSphereHalfSpaceForce.cpp), which
// adds Simbody's SmoothSphereHalfSpaceForce (simbody Simbody/src/SmoothSphereHalfSpaceForce.cpp, calcForce): one
// ContactSphere (centre c, radius r) on one ContactHalfSpace (the half x > 0 of its frame H):
// - the indentation d = r + (c - o_H) . x_H, the normal n = x_H (into the half-space), the contact point
//   P = c + r n - d/2 n, the velocity v of the sphere's body's point at P relative to the half-space body's, its
//   normal part v_n = v . n and tangential part v_t;
// - Hertz, made smooth: k = (1/2) E^(2/3), f_H = 4/3 k sqrt(r k) (sqrt(d^2 + cf))^(3/2) (1/2 + 1/2 tanh(bd d));
// - Hunt and Crossley: f = f_H (1 + 3/2 c v_n) (1/2 + 1/2 tanh(bv (v_n + 2 / (3 c))));
// - friction: v_s = sqrt(|v_t|^2 + cf), v_r = v_s / v_tr, f_f = f (min(v_r, 1) (u_d + 2 (u_s - u_d) / (1 + v_r^2))
//   + u_v v_s), along v_t / v_s;
// - F = f n + f_f v_t / v_s acts on the half-space's body at P and -F on the sphere's.
// Unlike the HuntCrossleyForce it acts at every distance (the smoothing's tails). std::pow and std::tanh are taken
// as exp and log of libm.
import { addForceAt, pointVelocityInto } from '../kinematics/bodyPoint.ts';
import { POSE_STRIDE } from '../kinematics/layout.ts';
import { exp, log } from '../math/libm.ts';
import * as m3 from '../math/mat3.ts';
import { quatToMatrix } from '../math/quat.ts';
import type { ContactGeometry, SmoothSphereHalfSpaceForce } from '../schema.ts';
import type { ContactRates } from './contactRate.ts';

/** A SmoothSphereHalfSpaceForce on the bodies of a pose array (indices; -1: the ground). */
export interface SmoothContact {
  readonly name: string;
  /** The sphere's body, the body its force acts on (itself, or one it is welded to), centre in the body, radius. */
  readonly sphereBody: number;
  readonly sphereHost: number;
  readonly centre: Float64Array;
  readonly radius: number;
  /** The half-space's body, host, and its frame in the body: rotation (row-major) and origin. */
  readonly planeBody: number;
  readonly planeHost: number;
  readonly planeRotation: Float64Array;
  readonly planeOrigin: Float64Array;
  readonly force: SmoothSphereHalfSpaceForce;
}

/** The model's SmoothSphereHalfSpaceForces on body indices (`body`), each acting on `host(body)`. */
export function smoothContacts(
  forces: readonly SmoothSphereHalfSpaceForce[],
  geometry: readonly ContactGeometry[],
  body: (name: string) => number | undefined,
  host: (body: number) => number = (b) => b,
): SmoothContact[] {
  const byName = new Map(geometry.map((g) => [g.name, g]));
  const index = (g: ContactGeometry) => (g.body === 'ground' ? -1 : (body(g.body) ?? -1));
  return forces.map((f) => {
    const s = byName.get(f.sphere);
    const h = byName.get(f.halfSpace);
    if (s?.kind !== 'sphere' || h?.kind !== 'halfSpace')
      throw new Error(`SmoothSphereHalfSpaceForce ${f.name}: needs a ContactSphere and a ContactHalfSpace`);
    const sb = index(s);
    const hb = index(h);
    return {
      name: f.name,
      force: f,
      sphereBody: sb,
      sphereHost: sb < 0 ? -1 : host(sb),
      centre: Float64Array.from(s.location),
      radius: s.radius,
      planeBody: hb,
      planeHost: hb < 0 ? -1 : host(hb),
      planeRotation: Float64Array.from(m3.fromBodyFixedXYZ(...h.orientation)),
      planeOrigin: Float64Array.from(h.location),
    };
  });
}

/** x^y for x > 0, as exp(y log x). */
function pow(x: number, y: number): number {
  return exp(y * log(x));
}

/** tanh from libm's exp, without overflow. */
function tanh(x: number): number {
  const e = exp(-2 * Math.abs(x));
  const t = (1 - e) / (1 + e);
  return x < 0 ? -t : t;
}

const R = new Float64Array(9);
const RH = new Float64Array(9);
const w = new Float64Array(12);

function rotationOf(poses: Float64Array, body: number, out: Float64Array): void {
  if (body < 0) out.set([1, 0, 0, 0, 1, 0, 0, 0, 1]);
  else quatToMatrix(poses, POSE_STRIDE * body + 3, out, 0);
}

function origin(poses: Float64Array, body: number, k: number): number {
  return body < 0 ? 0 : poses[POSE_STRIDE * body + k]!;
}

/**
 * Adds the contact's force to the bodies' wrenches (WRENCH_STRIDE: force, torque about the body's origin, in
 * ground) at the poses (POSE_STRIDE) and velocities (VELOCITY_STRIDE: the origin's, then the angular velocity, in
 * ground). Returns the normal force f (N).
 */
export function addSmoothContactWrenches(
  c: SmoothContact,
  poses: Float64Array,
  velocities: Float64Array,
  wrenches: Float64Array,
  rates: ContactRates | null = null,
): number {
  const p = c.force;
  // The sphere's centre in ground.
  rotationOf(poses, c.sphereBody, R);
  const cx =
    origin(poses, c.sphereBody, 0) + R[0]! * c.centre[0]! + R[1]! * c.centre[1]! + R[2]! * c.centre[2]!;
  const cy =
    origin(poses, c.sphereBody, 1) + R[3]! * c.centre[0]! + R[4]! * c.centre[1]! + R[5]! * c.centre[2]!;
  const cz =
    origin(poses, c.sphereBody, 2) + R[6]! * c.centre[0]! + R[7]! * c.centre[1]! + R[8]! * c.centre[2]!;
  // The half-space's frame: its origin and x axis in ground.
  rotationOf(poses, c.planeBody, R);
  m3.multiplyInto(R, 0, c.planeRotation, 0, RH, 0);
  const o = c.planeOrigin;
  const hx = origin(poses, c.planeBody, 0) + R[0]! * o[0]! + R[1]! * o[1]! + R[2]! * o[2]!;
  const hy = origin(poses, c.planeBody, 1) + R[3]! * o[0]! + R[4]! * o[1]! + R[5]! * o[2]!;
  const hz = origin(poses, c.planeBody, 2) + R[6]! * o[0]! + R[7]! * o[1]! + R[8]! * o[2]!;
  const nx = RH[0]!;
  const ny = RH[3]!;
  const nz = RH[6]!;
  const r = c.radius;
  const d = r + ((cx - hx) * nx + (cy - hy) * ny + (cz - hz) * nz);
  const px = cx + r * nx - 0.5 * d * nx;
  const py = cy + r * ny - 0.5 * d * ny;
  const pz = cz + r * nz - 0.5 * d * nz;
  pointVelocityInto(poses, velocities, c.sphereBody, px, py, pz, w, 0);
  pointVelocityInto(poses, velocities, c.planeBody, px, py, pz, w, 3);
  const vx = w[0]! - w[3]!;
  const vy = w[1]! - w[4]!;
  const vz = w[2]! - w[5]!;
  const vn = vx * nx + vy * ny + vz * nz;
  const tx = vx - vn * nx;
  const ty = vy - vn * ny;
  const tz = vz - vn * nz;
  const cf = p.constantContactForce;
  const k = 0.5 * pow(p.stiffness, 2 / 3);
  const fhPos = (4 / 3) * k * Math.sqrt(r * k) * pow(Math.sqrt(d * d + cf), 3 / 2);
  const fh = fhPos * (0.5 + 0.5 * tanh(p.hertzSmoothing * d));
  const fhcPos = fh * (1 + 1.5 * p.dissipation * vn);
  const f = fhcPos * (0.5 + 0.5 * tanh(p.huntCrossleySmoothing * (vn + 2 / (3 * p.dissipation))));
  const vslip = Math.sqrt(tx * tx + ty * ty + tz * tz + cf);
  const vrel = vslip / p.transitionVelocity;
  const ud = p.dynamicFriction;
  const ff =
    f *
    (Math.min(vrel, 1) * (ud + (2 * (p.staticFriction - ud)) / (1 + vrel * vrel)) +
      p.viscousFriction * vslip);
  const Fx = f * nx + (ff * tx) / vslip;
  const Fy = f * ny + (ff * ty) / vslip;
  const Fz = f * nz + (ff * tz) / vslip;
  addForceAt(wrenches, poses, c.sphereHost, px, py, pz, -Fx, -Fy, -Fz);
  addForceAt(wrenches, poses, c.planeHost, px, py, pz, Fx, Fy, Fz);
  // Hertz's slope 1.5 f_H / d; damping 1.5 c f_H, and friction's slope at small slip.
  rates?.note(
    c.sphereHost,
    c.planeHost,
    d > 0 ? (1.5 * fh) / d : 0,
    1.5 * p.dissipation * fh +
      f * ((ud + 2 * (p.staticFriction - ud)) / p.transitionVelocity + p.viscousFriction),
  );
  return f;
}
