// Moving body state between Rapier and flat arrays with as few JS-to-WASM calls as possible: four reads per
// body (through Rapier's raw body set and one scratch buffer, no objects created), and one linear plus one
// angular impulse per body to apply everything the muscles and joint torques did in a step (through the raw
// set too, with one WASM vector reused: the public applyImpulse allocates, registers and frees one per call,
// which cost ~12 us a step for 24 impulses, profiled in the bench setup).
import type RAPIER from '@dimforge/rapier3d-compat';
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../model/kinematics/layout.ts';
import { rotateInto } from '../model/math/quat.ts';
import type { RawVector } from './world.ts';

type RawBodies = RAPIER.World['bodies']['raw'];

/** A body carried rigidly by another (a welded body on its host): its frame in the host's, as a unit quaternion and translation. */
export interface CarriedBody {
  readonly body: number;
  /** The carrying body, itself carried by none. */
  readonly host: number;
  readonly rotation: { readonly x: number; readonly y: number; readonly z: number; readonly w: number };
  readonly translation: { readonly x: number; readonly y: number; readonly z: number };
}

export class BodyIO {
  /** Body frame poses in ground: px, py, pz, qx, qy, qz, qw (POSE_STRIDE). */
  readonly poses: Float64Array;
  /** Velocity of each body frame's origin (after readLinear) and angular velocity, in ground (VELOCITY_STRIDE). */
  readonly velocities: Float64Array;
  /** Centre of mass of each body in ground (3 a body). */
  readonly coms: Float64Array;
  private readonly raw: RawBodies;
  // Rapier handles are f64 bit patterns (index and generation), not small integers: keep them as doubles.
  private readonly handles: Float64Array;
  /** Local centres of mass (3 a body). */
  private readonly localComs: Float64Array;
  private readonly dynamic: Uint8Array;
  private readonly readOnce: Uint8Array;
  private readonly buffer = new Float32Array(4);
  /** A wrench at the centre of mass (atCentre): force, torque. */
  private readonly centred = new Float64Array(6);
  /** Per body: the body carrying it (CarriedBody.host), or -1 (read from the engine). */
  private readonly hostOf: Int32Array;
  /** Per body: its frame in its host's, quaternion (4) then translation (3); unused where not carried. */
  private readonly inHost: Float64Array;
  /** A carried body's offset from its host, in ground (carry). */
  private readonly rotated = new Float64Array(3);
  /** The carried bodies (indices), read after every other. */
  private readonly carried: Int32Array;

  constructor(
    world: RAPIER.World,
    bodies: readonly RAPIER.RigidBody[],
    localComs: readonly { x: number; y: number; z: number }[],
    /** A WASM vector the impulses are written into (the world's scratch vector). */
    private readonly vector: RawVector,
    /**
     * Bodies whose pose and velocity are their hosts' rigid motion, never the engine's (a kinematic body no
     * joint holds); holdWrenches leaves them out, so their forces must be moved onto the hosts first.
     */
    carried: readonly CarriedBody[] = [],
  ) {
    // Rapier's public getters allocate a Vector per call; the raw set writes into a buffer we own.
    this.raw = world.bodies.raw;
    this.handles = Float64Array.from(bodies, (b) => b.handle);
    this.dynamic = Uint8Array.from(bodies, (b) => (b.isDynamic() ? 1 : 0));
    this.readOnce = new Uint8Array(bodies.length);
    this.localComs = Float64Array.from(localComs.flatMap((c) => [c.x, c.y, c.z]));
    this.poses = new Float64Array(POSE_STRIDE * bodies.length);
    this.velocities = new Float64Array(VELOCITY_STRIDE * bodies.length);
    this.coms = new Float64Array(3 * bodies.length);
    this.hostOf = new Int32Array(bodies.length).fill(-1);
    this.inHost = new Float64Array(7 * bodies.length);
    this.carried = Int32Array.from(carried, (c) => c.body);
    for (const c of carried) this.hostOf[c.body] = c.host;
    for (const c of carried) {
      if (!(c.host >= 0 && c.host < bodies.length) || this.hostOf[c.host]! >= 0)
        throw new Error(`carried body ${c.body}: its host ${c.host} must be a body carried by none`);
      const r = c.rotation;
      const t = c.translation;
      this.inHost.set([r.x, r.y, r.z, r.w, t.x, t.y, t.z], 7 * c.body);
    }
  }

  /**
   * Reads every body's pose and angular velocity (what the joints and muscles need each step); linear
   * velocities only with `linear` (readLinear). A fixed body is read once: it never moves.
   */
  read(linear = false): void {
    for (let i = 0; i < this.handles.length; i++) if (this.hostOf[i]! < 0) this.readBody(i);
    for (let k = 0; k < this.carried.length; k++) this.carry(this.carried[k]!);
    if (linear) this.readLinear();
  }

  /** read() and readLinear() of the listed bodies only (body indices; a carried body's host among them). */
  readBodies(bodies: Int32Array): void {
    for (let pass = 0; pass < 2; pass++) {
      for (let k = 0; k < bodies.length; k++) {
        const i = bodies[k]!;
        if ((this.hostOf[i]! >= 0 ? 1 : 0) !== pass) continue;
        if (pass === 0) this.readBody(i);
        else this.carry(i);
        this.readLinearOf(i);
      }
    }
  }

  /** Body i's pose, centre of mass and angular velocity from the engine (a fixed body's once). */
  private readBody(i: number): void {
    const b = this.buffer;
    const raw = this.raw;
    if (!this.dynamic[i] && this.readOnce[i]) return;
    this.readOnce[i] = 1;
    const h = this.handles[i]!;
    const v = VELOCITY_STRIDE * i;
    raw.rbTranslation(h, b);
    const ox = b[0]!;
    const oy = b[1]!;
    const oz = b[2]!;
    raw.rbRotation(h, b);
    this.setPose(i, ox, oy, oz, b[0]!, b[1]!, b[2]!, b[3]!);
    raw.rbAngvel(h, b);
    this.velocities[v + 3] = b[0]!;
    this.velocities[v + 4] = b[1]!;
    this.velocities[v + 5] = b[2]!;
  }

  /** A carried body's pose (its host's composed with its frame in the host) and angular velocity (its host's). */
  private carry(i: number): void {
    const k = this.hostOf[i]!;
    const hp = POSE_STRIDE * k;
    const ax = this.poses[hp + 3]!;
    const ay = this.poses[hp + 4]!;
    const az = this.poses[hp + 5]!;
    const aw = this.poses[hp + 6]!;
    const r = this.inHost;
    const o = 7 * i;
    const bx = r[o]!;
    const by = r[o + 1]!;
    const bz = r[o + 2]!;
    const bw = r[o + 3]!;
    // t = t_host + R_host t_in, q = q_host q_in.
    const t = this.rotated;
    rotateInto(ax, ay, az, aw, r[o + 4]!, r[o + 5]!, r[o + 6]!, t, 0);
    this.setPose(
      i,
      this.poses[hp]! + t[0]!,
      this.poses[hp + 1]! + t[1]!,
      this.poses[hp + 2]! + t[2]!,
      aw * bx + ax * bw + ay * bz - az * by,
      aw * by - ax * bz + ay * bw + az * bx,
      aw * bz + ax * by - ay * bx + az * bw,
      aw * bw - ax * bx - ay * by - az * bz,
    );
    const v = VELOCITY_STRIDE * i;
    const hv = VELOCITY_STRIDE * k;
    this.velocities[v + 3] = this.velocities[hv + 3]!;
    this.velocities[v + 4] = this.velocities[hv + 4]!;
    this.velocities[v + 5] = this.velocities[hv + 5]!;
  }

  /** Body i's pose and its centre of mass in ground (R localCom added to the origin). */
  private setPose(
    i: number,
    ox: number,
    oy: number,
    oz: number,
    qx: number,
    qy: number,
    qz: number,
    qw: number,
  ): void {
    const p = POSE_STRIDE * i;
    this.poses[p] = ox;
    this.poses[p + 1] = oy;
    this.poses[p + 2] = oz;
    this.poses[p + 3] = qx;
    this.poses[p + 4] = qy;
    this.poses[p + 5] = qz;
    this.poses[p + 6] = qw;
    // R * localCom: the centre of mass relative to the origin, in ground.
    const c = this.coms;
    rotateInto(
      qx,
      qy,
      qz,
      qw,
      this.localComs[3 * i]!,
      this.localComs[3 * i + 1]!,
      this.localComs[3 * i + 2]!,
      c,
      3 * i,
    );
    c[3 * i] = ox + c[3 * i]!;
    c[3 * i + 1] = oy + c[3 * i + 1]!;
    c[3 * i + 2] = oz + c[3 * i + 2]!;
  }

  /** Linear velocities of the body origins, after read(): v_origin = v_com + w x (origin - com). */
  readLinear(): void {
    for (let i = 0; i < this.handles.length; i++) if (this.hostOf[i]! < 0) this.readLinearOf(i);
    for (let k = 0; k < this.carried.length; k++) this.readLinearOf(this.carried[k]!);
  }

  private readLinearOf(i: number): void {
    const v = VELOCITY_STRIDE * i;
    const p = POSE_STRIDE * i;
    const k = this.hostOf[i]!;
    if (k >= 0) {
      // Its host's rigid motion: v_origin = v_host origin + w x (origin - host origin).
      const hv = VELOCITY_STRIDE * k;
      const hp = POSE_STRIDE * k;
      const rx = this.poses[p]! - this.poses[hp]!;
      const ry = this.poses[p + 1]! - this.poses[hp + 1]!;
      const rz = this.poses[p + 2]! - this.poses[hp + 2]!;
      const wx = this.velocities[hv + 3]!;
      const wy = this.velocities[hv + 4]!;
      const wz = this.velocities[hv + 5]!;
      this.velocities[v] = this.velocities[hv]! + (wy * rz - wz * ry);
      this.velocities[v + 1] = this.velocities[hv + 1]! + (wz * rx - wx * rz);
      this.velocities[v + 2] = this.velocities[hv + 2]! + (wx * ry - wy * rx);
      return;
    }
    const b = this.buffer;
    this.raw.rbLinvel(this.handles[i]!, b);
    const rx = this.coms[3 * i]! - this.poses[p]!;
    const ry = this.coms[3 * i + 1]! - this.poses[p + 1]!;
    const rz = this.coms[3 * i + 2]! - this.poses[p + 2]!;
    const wx = this.velocities[v + 3]!;
    const wy = this.velocities[v + 4]!;
    const wz = this.velocities[v + 5]!;
    this.velocities[v] = b[0]! - (wy * rz - wz * ry);
    this.velocities[v + 1] = b[1]! - (wz * rx - wx * rz);
    this.velocities[v + 2] = b[2]! - (wx * ry - wy * rx);
  }

  /**
   * Holds wrenches (force, torque about the body frame's origin, in ground; WRENCH_STRIDE) on the dynamic bodies
   * through the next step as persistent forces at the centres of mass: Rapier applies them in every solver
   * substep beside gravity, where an impulse (applyWrenches) lands whole in the first substep. With several
   * substeps that impulse moves a body a little ahead of the force over each step (a block held on a slope by
   * a force equal to its weight's share creeps 0.375 a dt^2 a step at 4 substeps); held forces do not. Four
   * calls a body instead of two.
   */
  holdWrenches(wrenches: Float64Array): void {
    for (let i = 0; i < this.handles.length; i++) this.holdWrench(wrenches, i);
  }

  /** holdWrenches of the listed bodies only (body indices): the others keep the forces they hold. */
  holdBodies(wrenches: Float64Array, bodies: Int32Array): void {
    for (let k = 0; k < bodies.length; k++) this.holdWrench(wrenches, bodies[k]!);
  }

  private holdWrench(wrenches: Float64Array, i: number): void {
    if (!this.dynamic[i]) return;
    const v = this.vector;
    const raw = this.raw;
    const c = this.centred;
    this.atCentre(wrenches, i);
    const h = this.handles[i]!;
    raw.rbResetForces(h, false);
    raw.rbResetTorques(h, false);
    v.x = c[0]!;
    v.y = c[1]!;
    v.z = c[2]!;
    raw.rbAddForce(h, v, false);
    v.x = c[3]!;
    v.y = c[4]!;
    v.z = c[5]!;
    raw.rbAddTorque(h, v, false);
  }

  /** Body i's wrench as a force at its centre of mass and the torque about it (tau - r x F), into centred. */
  private atCentre(wrenches: Float64Array, i: number): void {
    const w = WRENCH_STRIDE * i;
    const fx = wrenches[w]!;
    const fy = wrenches[w + 1]!;
    const fz = wrenches[w + 2]!;
    const p = POSE_STRIDE * i;
    const rx = this.coms[3 * i]! - this.poses[p]!;
    const ry = this.coms[3 * i + 1]! - this.poses[p + 1]!;
    const rz = this.coms[3 * i + 2]! - this.poses[p + 2]!;
    const c = this.centred;
    c[0] = fx;
    c[1] = fy;
    c[2] = fz;
    c[3] = wrenches[w + 3]! - (ry * fz - rz * fy);
    c[4] = wrenches[w + 4]! - (rz * fx - rx * fz);
    c[5] = wrenches[w + 5]! - (rx * fy - ry * fx);
  }

  /**
   * Applies wrenches (force, torque about the body frame's origin, in ground; WRENCH_STRIDE) for one step of
   * dt as impulses on the dynamic bodies. An impulse F dt at the centre of mass plus (tau - r x F) dt is the
   * same velocity change as the wrench held over the step, in two calls instead of four (reset + add for the
   * persistent force and torque).
   */
  applyWrenches(wrenches: Float64Array, dt: number): void {
    const v = this.vector;
    const raw = this.raw;
    const c = this.centred;
    for (let i = 0; i < this.handles.length; i++) {
      if (!this.dynamic[i]) continue;
      this.atCentre(wrenches, i);
      const h = this.handles[i]!;
      if (c[0] !== 0 || c[1] !== 0 || c[2] !== 0) {
        v.x = c[0]! * dt;
        v.y = c[1]! * dt;
        v.z = c[2]! * dt;
        raw.rbApplyImpulse(h, v, false);
      }
      if (c[3] !== 0 || c[4] !== 0 || c[5] !== 0) {
        v.x = c[3]! * dt;
        v.y = c[4]! * dt;
        v.z = c[5]! * dt;
        raw.rbApplyTorqueImpulse(h, v, false);
      }
    }
  }
}
