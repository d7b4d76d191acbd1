// OpenSim's HuntCrossleyForce (opensim-core OpenSim/Simulation/Model/HuntCrossleyForce.cpp), which wraps Simbody's
// SimTK::HuntCrossleyForce (simbody Simbody/src/HuntCrossleyForce.cpp, HuntCrossleyForceImpl.h) over a
// GeneralContactSubsystem contact set of the force's geometry (Simbody/src/GeneralContactSubsystem.cpp, the
// pairs from SimTKmath/Geometry/src/CollisionDetectionAlgorithm.cpp). Per contact set, every step:
// - each surface's frame in ground (its body's pose times the geometry's location and orientation), its bounding
//   sphere (a sphere's own; a half-space's infinite) at that frame's origin; the sweep-and-prune axis is the one
//   along which the centres spread most (sum of |c - mean|), the surfaces sorted by where their bounding spheres
//   start along it, and each pair whose spheres overlap is tested in that order;
// - half-space (the half x > 0 of its frame) and sphere: depth = r + x of the centre in the half-space's frame,
//   normal the half-space's -x, the contact point at depth/2 inside the face under the centre, radius r;
//   sphere and sphere: depth = r1 + r2 - |p2 - p1|, normal from 1 to 2, the point r1 - depth/2 from centre 1,
//   radius r1 r2 / (r1 + r2); the half-space is always surface 1 of its pair;
// - Hunt and Crossley's force: each surface's stiffness taken as E^(2/3), s1 = k2 / (k1 + k2), the point moved
//   depth (1/2 - s1) along the normal, k = k1 s1, c = c1 s1 + c2 s2, f_H = 4/3 k d sqrt(R k d), the normal force
//   f = f_H (1 + 3/2 c v_n) with v_n the normal speed of surface 1's point relative to surface 2's; a force f <= 0
//   ends the set's contacts there (Simbody returns from calcForce: the contacts after it in the set's list get no
//   force that step);
// - friction (Simbody's Stribeck-like law) along the slip velocity v_t of 1 relative to 2, each coefficient the
//   surfaces' harmonic mean 2 a b / (a + b) (0 when both are 0): f_f = f (min(v_t / v_tr, 1) (u_d + 2 (u_s - u_d)
//   / (1 + (v_t / v_tr)^2)) + u_v v_t);
// - the force F = f n + f_f v_t / |v_t| acts on surface 2's body at the point and -F on surface 1's.
// Wrenches are a body's force and torque about its frame's origin, in ground (WRENCH_STRIDE), as OpenSim's
// HuntCrossleyForce reports them (getRecordValues).
import { addForceAt, bodyFrameInGround, pointVelocityInto } from '../kinematics/bodyPoint.ts';
import { exp, log } from '../math/libm.ts';
import * as m3 from '../math/mat3.ts';
import type { AnyModel, ContactGeometry } from '../schema.ts';
import type { ContactRates } from './contactRate.ts';

const SPHERE = 0;
const HALF_SPACE = 1;

/** One geometry of a contact set with its material, as Simbody's contact subsystem holds it. */
export interface ContactSurface {
  readonly name: string;
  readonly kind: typeof SPHERE | typeof HALF_SPACE;
  /** Index of its body in the poses (-1: the ground). */
  readonly body: number;
  /** The body its force acts on (its torque about that body's origin): its own, or one it is welded to. */
  readonly host: number;
  /** Its frame in its body: rotation (row-major) then translation (12). */
  readonly frame: Float64Array;
  /** m; Infinity for a half-space (its bounding sphere's radius). */
  readonly radius: number;
  /** Simbody's stored stiffness, the file's to the power 2/3 (HuntCrossleyForceImpl::Parameters). */
  readonly stiffness: number;
  readonly dissipation: number;
  readonly staticFriction: number;
  readonly dynamicFriction: number;
  readonly viscousFriction: number;
}

/** One HuntCrossleyForce: its surfaces in the file's order (Simbody's surface indices) and transition velocity. */
export interface ContactSet {
  readonly name: string;
  readonly surfaces: readonly ContactSurface[];
  readonly transitionVelocity: number;
}

/** x^(2/3) from libm (std::pow in Simbody: within a few ulp). */
function twoThirdsPower(x: number): number {
  return x === 0 ? 0 : exp((2 / 3) * log(x));
}

/**
 * The model's HuntCrossleyForces as contact sets, their geometry on the bodies `bodyIndex` numbers (-1 for the
 * ground, undefined for a body not simulated: an error).
 */
export function contactSets(
  model: AnyModel,
  bodyIndex: (body: string) => number | undefined,
  /** The body a body's forces act on (a rigid part of it); default itself. */
  hostOf: (body: number) => number = (body) => body,
): ContactSet[] {
  const geometry = new Map((model.contactGeometry ?? []).map((g) => [g.name, g]));
  return (model.contactForces ?? []).map((f) => ({
    name: f.name,
    transitionVelocity: f.transitionVelocity,
    surfaces: f.parameters.flatMap((p) =>
      p.geometry.map((name) => {
        const g = geometry.get(name);
        if (g === undefined) throw new Error(`HuntCrossleyForce ${f.name}: unknown contact geometry ${name}`);
        const body = g.body === 'ground' ? -1 : bodyIndex(g.body);
        if (body === undefined)
          throw new Error(`HuntCrossleyForce ${f.name}: ${name} is on unknown body ${g.body}`);
        return {
          name,
          kind: g.kind === 'sphere' ? SPHERE : HALF_SPACE,
          body,
          host: body < 0 ? body : hostOf(body),
          frame: geometryFrame(g),
          radius: g.kind === 'sphere' ? g.radius : Number.POSITIVE_INFINITY,
          stiffness: twoThirdsPower(p.stiffness),
          dissipation: p.dissipation,
          staticFriction: p.staticFriction,
          dynamicFriction: p.dynamicFriction,
          viscousFriction: p.viscousFriction,
        } satisfies ContactSurface;
      }),
    ),
  }));
}

/** ContactGeometry::getTransform: the body-fixed X-Y-Z rotation of `orientation`, then `location`. */
function geometryFrame(g: ContactGeometry): Float64Array {
  const r = m3.fromBodyFixedXYZ(g.orientation[0], g.orientation[1], g.orientation[2]);
  return Float64Array.of(...r, g.location[0], g.location[1], g.location[2]);
}

/** Scratch layout per surface: its frame in ground (rotation 9, origin 3). */
const G = 12;

/**
 * Every HuntCrossleyForce's contact forces at a state: the bodies' poses (POSE_STRIDE) and velocities
 * (VELOCITY_STRIDE: the frame origin's, then the angular velocity, in ground), added into the wrenches
 * (WRENCH_STRIDE: force, torque about the body's origin, in ground). Allocates nothing a call.
 */
export class ContactForces {
  private readonly ground: Float64Array;
  private readonly centres: Float64Array;
  private readonly order: number[][];
  private readonly starts: Float64Array;
  private readonly ends: Float64Array;
  private readonly rotation = new Float64Array(9);
  /** One body's velocity at the contact point (pointVelocityInto's out). */
  private readonly pointVelocity = new Float64Array(3);
  /** The rates a step notes its contacts in (add), or null. */
  private rates: ContactRates | null = null;
  /** Contacts of the set being computed: per contact surface 1, surface 2, point (3), normal (3), radius, depth. */
  private readonly contacts: Float64Array;
  private readonly offsets: readonly number[];

  constructor(readonly sets: readonly ContactSet[]) {
    const surfaces = sets.reduce((n, s) => n + s.surfaces.length, 0);
    this.ground = new Float64Array(G * surfaces);
    this.centres = new Float64Array(3 * surfaces);
    this.starts = new Float64Array(surfaces);
    this.ends = new Float64Array(surfaces);
    this.order = sets.map((s) => s.surfaces.map((_, i) => i));
    const most = Math.max(0, ...sets.map((s) => s.surfaces.length));
    this.contacts = new Float64Array(((most * (most - 1)) / 2) * CONTACT_SIZE);
    let o = 0;
    this.offsets = sets.map((s) => {
      const at = o;
      o += s.surfaces.length;
      return at;
    });
  }

  /** Adds every set's contact forces at (poses, velocities) into wrenches, and notes them in `rates`. */
  add(
    poses: Float64Array,
    velocities: Float64Array,
    wrenches: Float64Array,
    rates: ContactRates | null = null,
  ): void {
    this.rates = rates;
    for (let k = 0; k < this.sets.length; k++) this.addSet(k, poses, velocities, wrenches);
  }

  private addSet(k: number, poses: Float64Array, velocities: Float64Array, wrenches: Float64Array): void {
    const set = this.sets[k]!;
    const n = set.surfaces.length;
    const base = this.offsets[k]!;
    const g = this.ground;
    const c = this.centres;
    // Each surface's frame in ground; its bounding sphere's centre is that frame's origin.
    for (let i = 0; i < n; i++) {
      const s = set.surfaces[i]!;
      const o = G * (base + i);
      bodyFrameInGround(poses, s.body, s.frame, this.rotation, g, o);
      c[3 * (base + i)] = g[o + 9]!;
      c[3 * (base + i) + 1] = g[o + 10]!;
      c[3 * (base + i) + 2] = g[o + 11]!;
    }
    // The sweep axis: the largest sum of |c - mean| (GeneralContactSubsystem's realizeSubsystemDynamicsImpl).
    let mx = 0;
    let my = 0;
    let mz = 0;
    for (let i = 0; i < n; i++) {
      mx += c[3 * (base + i)]!;
      my += c[3 * (base + i) + 1]!;
      mz += c[3 * (base + i) + 2]!;
    }
    mx /= n;
    my /= n;
    mz /= n;
    let vx = 0;
    let vy = 0;
    let vz = 0;
    for (let i = 0; i < n; i++) {
      vx += Math.abs(c[3 * (base + i)]! - mx);
      vy += Math.abs(c[3 * (base + i) + 1]! - my);
      vz += Math.abs(c[3 * (base + i) + 2]! - mz);
    }
    let axis = vx > vy ? 0 : 1;
    if (vz > (axis === 0 ? vx : vy)) axis = 2;
    const starts = this.starts;
    const ends = this.ends;
    for (let i = 0; i < n; i++) {
      const r = set.surfaces[i]!.radius;
      starts[base + i] = c[3 * (base + i) + axis]! - r;
      ends[base + i] = c[3 * (base + i) + axis]! + r;
    }
    // By start (std::sort; ties keep the file's order, as its insertion sort does for up to 16 surfaces).
    const order = this.order[k]!;
    for (let i = 0; i < n; i++) order[i] = i;
    order.sort((a, b) => starts[base + a]! - starts[base + b]!);
    let count = 0;
    for (let i = 0; i < n; i++) {
      const a = order[i]!;
      const sa = set.surfaces[a]!;
      for (let j = i + 1; j < n && starts[base + order[j]!]! <= ends[base + a]!; j++) {
        const b = order[j]!;
        const sb = set.surfaces[b]!;
        const dx = c[3 * (base + a)]! - c[3 * (base + b)]!;
        const dy = c[3 * (base + a) + 1]! - c[3 * (base + b) + 1]!;
        const dz = c[3 * (base + a) + 2]! - c[3 * (base + b) + 2]!;
        const sum = sa.radius + sb.radius;
        if (!(dx * dx + dy * dy + dz * dz <= sum * sum)) continue;
        if (sa.kind === HALF_SPACE && sb.kind === SPHERE)
          count += this.halfSpaceSphere(set, base, a, b, count);
        else if (sa.kind === SPHERE && sb.kind === HALF_SPACE)
          count += this.halfSpaceSphere(set, base, b, a, count);
        else if (sa.kind === SPHERE && sb.kind === SPHERE) count += this.sphereSphere(set, base, a, b, count);
      }
    }
    for (let i = 0; i < count; i++) {
      if (!this.apply(set, i, poses, velocities, wrenches)) return;
    }
  }

  /** CollisionDetectionAlgorithm::HalfSpaceSphere: the contact of half-space h and sphere s, if they overlap. */
  private halfSpaceSphere(set: ContactSet, base: number, h: number, s: number, at: number): number {
    const g = this.ground;
    const oh = G * (base + h);
    const os = G * (base + s);
    // The sphere's centre in the half-space's frame: R^T (p_s - p_h).
    const px = g[os + 9]! - g[oh + 9]!;
    const py = g[os + 10]! - g[oh + 10]!;
    const pz = g[os + 11]! - g[oh + 11]!;
    const lx = g[oh]! * px + g[oh + 3]! * py + g[oh + 6]! * pz;
    const ly = g[oh + 1]! * px + g[oh + 4]! * py + g[oh + 7]! * pz;
    const lz = g[oh + 2]! * px + g[oh + 5]! * py + g[oh + 8]! * pz;
    const r = set.surfaces[s]!.radius;
    const depth = r + lx;
    if (!(depth > 0)) return 0;
    const x = this.contacts;
    const o = CONTACT_SIZE * at;
    x[o] = h;
    x[o + 1] = s;
    // transform1 * (depth / 2, ly, lz).
    const hx = depth / 2;
    x[o + 2] = g[oh]! * hx + g[oh + 1]! * ly + g[oh + 2]! * lz + g[oh + 9]!;
    x[o + 3] = g[oh + 3]! * hx + g[oh + 4]! * ly + g[oh + 5]! * lz + g[oh + 10]!;
    x[o + 4] = g[oh + 6]! * hx + g[oh + 7]! * ly + g[oh + 8]! * lz + g[oh + 11]!;
    // R * (-1, 0, 0).
    x[o + 5] = -g[oh]!;
    x[o + 6] = -g[oh + 3]!;
    x[o + 7] = -g[oh + 6]!;
    x[o + 8] = r;
    x[o + 9] = depth;
    return 1;
  }

  /** CollisionDetectionAlgorithm::SphereSphere: the contact of spheres 1 and 2, if they overlap. */
  private sphereSphere(set: ContactSet, base: number, s1: number, s2: number, at: number): number {
    const g = this.ground;
    const o1 = G * (base + s1);
    const o2 = G * (base + s2);
    const dx = g[o2 + 9]! - g[o1 + 9]!;
    const dy = g[o2 + 10]! - g[o1 + 10]!;
    const dz = g[o2 + 11]! - g[o1 + 11]!;
    const dist = Math.sqrt(dx * dx + dy * dy + dz * dz);
    if (dist === 0) return 0;
    const r1 = set.surfaces[s1]!.radius;
    const r2 = set.surfaces[s2]!.radius;
    const depth = r1 + r2 - dist;
    if (!(depth > 0)) return 0;
    const x = this.contacts;
    const o = CONTACT_SIZE * at;
    const nx = dx / dist;
    const ny = dy / dist;
    const nz = dz / dist;
    const along = r1 - depth / 2;
    x[o] = s1;
    x[o + 1] = s2;
    x[o + 2] = g[o1 + 9]! + along * nx;
    x[o + 3] = g[o1 + 10]! + along * ny;
    x[o + 4] = g[o1 + 11]! + along * nz;
    x[o + 5] = nx;
    x[o + 6] = ny;
    x[o + 7] = nz;
    x[o + 8] = (r1 * r2) / (r1 + r2);
    x[o + 9] = depth;
    return 1;
  }

  /**
   * HuntCrossleyForceImpl::calcForce for contact i of the set: false where its normal force is not positive
   * (Simbody stops the set's contacts there).
   */
  private apply(
    set: ContactSet,
    i: number,
    poses: Float64Array,
    velocities: Float64Array,
    wrenches: Float64Array,
  ): boolean {
    const x = this.contacts;
    const o = CONTACT_SIZE * i;
    const p1 = set.surfaces[x[o]!]!;
    const p2 = set.surfaces[x[o + 1]!]!;
    const s1 = p2.stiffness / (p1.stiffness + p2.stiffness);
    const s2 = 1 - s1;
    const depth = x[o + 9]!;
    const nx = x[o + 5]!;
    const ny = x[o + 6]!;
    const nz = x[o + 7]!;
    const shift = depth * (0.5 - s1);
    const lx = x[o + 2]! + shift * nx;
    const ly = x[o + 3]! + shift * ny;
    const lz = x[o + 4]! + shift * nz;
    const k = p1.stiffness * s1;
    const cc = p1.dissipation * s1 + p2.dissipation * s2;
    const radius = x[o + 8]!;
    const fH = (4 / 3) * k * depth * Math.sqrt(radius * k * depth);
    // The velocities of the two bodies' points at the contact point, v = v1 - v2.
    let ux = 0;
    let uy = 0;
    let uz = 0;
    const u = this.pointVelocity;
    if (p1.body >= 0) {
      pointVelocityInto(poses, velocities, p1.body, lx, ly, lz, u, 0);
      ux += u[0]!;
      uy += u[1]!;
      uz += u[2]!;
    }
    if (p2.body >= 0) {
      pointVelocityInto(poses, velocities, p2.body, lx, ly, lz, u, 0);
      ux -= u[0]!;
      uy -= u[1]!;
      uz -= u[2]!;
    }
    const vn = ux * nx + uy * ny + uz * nz;
    const tx = ux - vn * nx;
    const ty = uy - vn * ny;
    const tz = uz - vn * nz;
    const f = fH * (1 + 1.5 * cc * vn);
    if (f <= 0) return false;
    let fx = f * nx;
    let fy = f * ny;
    let fz = f * nz;
    const slip = Math.sqrt(tx * tx + ty * ty + tz * tz);
    if (slip !== 0) {
      const us = harmonic(p1.staticFriction, p2.staticFriction);
      const ud = harmonic(p1.dynamicFriction, p2.dynamicFriction);
      const uv = harmonic(p1.viscousFriction, p2.viscousFriction);
      const vrel = slip / set.transitionVelocity;
      const ff = f * (Math.min(vrel, 1) * (ud + (2 * (us - ud)) / (1 + vrel * vrel)) + uv * slip);
      fx += (ff * tx) / slip;
      fy += (ff * ty) / slip;
      fz += (ff * tz) / slip;
    }
    addForceAt(wrenches, poses, p1.host, lx, ly, lz, -fx, -fy, -fz);
    addForceAt(wrenches, poses, p2.host, lx, ly, lz, fx, fy, fz);
    if (this.rates !== null) {
      // Hertz's slope 1.5 f_H / depth; damping 1.5 c f_H, and friction's slope at small slip.
      const us = harmonic(p1.staticFriction, p2.staticFriction);
      const ud = harmonic(p1.dynamicFriction, p2.dynamicFriction);
      const uv = harmonic(p1.viscousFriction, p2.viscousFriction);
      this.rates.note(
        p1.host,
        p2.host,
        (1.5 * fH) / depth,
        1.5 * cc * fH + f * ((ud + 2 * (us - ud)) / set.transitionVelocity + uv),
      );
    }
    return true;
  }
}

/** Per contact: surface 1, surface 2, point (3), normal (3), radius of curvature, depth. */
const CONTACT_SIZE = 10;

/** Simbody's combined friction coefficient: 2 a b / (a + b), 0 when both are 0. */
function harmonic(a: number, b: number): number {
  return a !== 0 || b !== 0 ? (2 * a * b) / (a + b) : 0;
}
