// The ragdoll's equations of motion in its own coordinates, from its own bodies, at the plant's current state:
//
//   M(q) nu' + h(q, nu) = tau
//
// with the generalized speeds nu = (pelvis angular velocity in ground (3), pelvis origin velocity in ground (3),
// every joint coordinate's rate in the plant's coordinate order (ball joints: the rates of their body-fixed
// sequences, as JointState reads them)), tau the generalized forces (power-conjugate to nu: a muscle's are its
// moment arms times its tension, as ragdollStatics.ts computes them; a force f at a point P of body b gives
// J_P^T f). Every body's Jacobian J_b (6 x dof: angular velocity, then its centre of mass's velocity) is built
// from the joint axes and centres in ground (ragdollStatics.ts coordinateAxis: the knee turns about its
// instantaneous centre); the mass matrix is the composite M = sum_b J_b^T diag(I_b, m_b) J_b and h the
// velocity-product and gravity terms, h = sum_b J_b^T (I_b alpha0_b + w_b x I_b w_b, m_b (a0_b - g)), with
// (alpha0_b, a0_b) each body's acceleration at nu' = 0 (the Jdot nu terms), found root to leaf: a sequence
// axis u fixed in a frame turning at w carries du/dt = w x u (Featherstone, Rigid Body Dynamics Algorithms,
// 2008, ch. 2-3; the composite form of the joint-space inertia matrix, ch. 6). The knee's centre moving along
// the parent as the knee turns is left out of alpha0 and a0 (a centimetre per radian times the rate squared).
// No array is allocated per update; points travel in arrays, not arguments (V8 boxes doubles passed to calls).
import { POSE_STRIDE, VELOCITY_STRIDE } from '../model/kinematics/layout.ts';
import type { Plant } from './plant.ts';
import { coordinateAxis, type RagdollStatics } from './ragdollStatics.ts';

/** Generalized speeds of the pelvis: its angular velocity (3), then its origin's velocity (3), in ground. */
export const PELVIS_DOFS = 6;

export class RagdollDynamics {
  /** Generalized speeds: PELVIS_DOFS, then one per joint coordinate (the plant's coordinateNames from 6 on). */
  readonly dof: number;
  /** Mass matrix, dof x dof row-major, and its factor M = L^T L (lower triangle, factor()). */
  readonly M: Float64Array;
  readonly L: Float64Array;
  /** Velocity-product and gravity terms (dof). */
  readonly h: Float64Array;
  /** The generalized speeds at the last update. */
  readonly nu: Float64Array;
  /** Per body: J_b (6 rows x dof: angular, then the centre of mass's linear velocity), row-major. */
  readonly bodyJacobians: Float64Array;
  /** Per body: angular (3) and centre-of-mass (3) acceleration at nu' = 0. */
  readonly bias: Float64Array;
  /** Per body: angular velocity (3), ground. */
  readonly omega: Float64Array;
  /** Per generalized speed: the joint axis (3) and centre (3) in ground (joint coordinates only). */
  readonly axis: Float64Array;
  readonly centre: Float64Array;
  /** Per body: the generalized speeds that move it (the pelvis's six, and the coordinates of joints above it). */
  readonly bodyDofs: readonly Int32Array[];
  /**
   * Per generalized speed: the speed next above it in the tree (the pelvis's a chain 0..5, a joint's first
   * coordinate below the last speed of its parent body, the others below the joint's previous one; -1 at the
   * root). M's entry (k, l), l < k, is zero unless l is on k's chain up.
   */
  readonly parentDof: Int32Array;
  /** The passive joints' springs and dampers at this state (dof; explicit), N m. */
  readonly passive: Float64Array;
  /** The bodies' inertia tensors about their centres of mass in ground (9 a body). */
  readonly inertiaGround: Float64Array;
  private readonly dofJoint: Int32Array;
  private readonly dofAxis: Int32Array;
  /** Per generalized speed: its index among the statics' controlled coordinates, or -1 (their axes are reused). */
  private readonly controlled: Int32Array;
  /** Per body: acceleration of its frame origin at nu' = 0 (3). */
  private readonly originBias: Float64Array;
  private readonly velocities: Float64Array;
  private readonly anchors = new Float64Array(6);
  private readonly turned = new Float64Array(3);
  private readonly w = new Float64Array(3);
  private readonly a = new Float64Array(3);
  /** One body's Jacobian columns of its speeds, six entries a speed together (updateMassMatrix). */
  private readonly columns: Float64Array;

  constructor(
    private readonly plant: Plant,
    private readonly statics: RagdollStatics,
  ) {
    const spec = plant.spec;
    const nb = spec.bodies.length;
    this.dof = plant.coordinateNames.length;
    const dof = this.dof;
    this.M = new Float64Array(dof * dof);
    this.L = new Float64Array(dof * dof);
    this.h = new Float64Array(dof);
    this.nu = new Float64Array(dof);
    this.passive = new Float64Array(dof);
    this.bodyJacobians = new Float64Array(nb * 6 * dof);
    this.bias = new Float64Array(6 * nb);
    this.omega = new Float64Array(3 * nb);
    this.originBias = new Float64Array(3 * nb);
    this.inertiaGround = new Float64Array(9 * nb);
    this.axis = new Float64Array(3 * dof);
    this.centre = new Float64Array(3 * dof);
    this.velocities = new Float64Array(VELOCITY_STRIDE * nb);
    this.columns = new Float64Array(6 * dof);
    this.dofJoint = new Int32Array(dof).fill(-1);
    this.dofAxis = new Int32Array(dof).fill(-1);
    const jointFirst: number[] = [];
    let k = PELVIS_DOFS;
    spec.joints.forEach((j, ji) => {
      jointFirst.push(k);
      j.coordinates.forEach((name, a) => {
        if (plant.coordinateNames[k] !== name) throw new Error(`dynamics: coordinate ${k} is not ${name}`);
        this.dofJoint[k] = ji;
        this.dofAxis[k] = a;
        k++;
      });
    });
    if (k !== dof) throw new Error('dynamics: the joints do not give every coordinate');
    this.controlled = Int32Array.from(plant.coordinateNames, (name) => statics.coordinates.indexOf(name));
    this.bodyDofs = spec.bodies.map((_, b) => {
      const list = [0, 1, 2, 3, 4, 5];
      const above: number[] = [];
      for (let c = b; c > 0; c = spec.bodies[c]!.parent) {
        const ji = spec.joints.findIndex((j) => j.child === c);
        const n = spec.joints[ji]!.coordinates.length;
        for (let a = n - 1; a >= 0; a--) above.unshift(jointFirst[ji]! + a);
      }
      return Int32Array.from([...list, ...above]);
    });
    spec.joints.forEach((j) => {
      if (j.child <= j.parent) throw new Error('dynamics: a child body comes before its parent');
    });
    this.parentDof = new Int32Array(dof);
    for (let d = 0; d < PELVIS_DOFS; d++) this.parentDof[d] = d - 1;
    spec.joints.forEach((j, ji) => {
      const chain = this.bodyDofs[j.parent]!;
      const last = chain[chain.length - 1]!;
      j.coordinates.forEach((_, a) => {
        this.parentDof[jointFirst[ji]! + a] = a === 0 ? last : jointFirst[ji]! + a - 1;
      });
    });
  }

  /** Everything at the plant's current state; the statics must be updated at that state first. */
  update(): void {
    const spec = this.plant.spec;
    const st = this.statics;
    const nb = spec.bodies.length;
    const dof = this.dof;
    const poses = st.bodyPoses;
    const R = st.rotations;
    const q = st.simQ;
    const qd = st.simQdot;
    const vel = this.plant.bodyVelocities(this.velocities);
    const nu = this.nu;
    nu[0] = vel[3]!;
    nu[1] = vel[4]!;
    nu[2] = vel[5]!;
    nu[3] = vel[0]!;
    nu[4] = vel[1]!;
    nu[5] = vel[2]!;
    const sa = st.frames.axis;
    const sc = st.frames.centre;
    for (let k = PELVIS_DOFS; k < dof; k++) {
      nu[k] = qd[k]!;
      // A controlled coordinate's axis and centre: the statics' own, from the same function at the same state.
      const c = this.controlled[k]!;
      if (c >= 0) {
        for (let i = 0; i < 3; i++) {
          this.axis[3 * k + i] = sa[3 * c + i]!;
          this.centre[3 * k + i] = sc[3 * c + i]!;
        }
        continue;
      }
      coordinateAxis(
        spec,
        this.dofJoint[k]!,
        this.dofAxis[k]!,
        k,
        q,
        poses,
        R,
        this.anchors,
        this.turned,
        this.axis,
        this.centre,
        k,
      );
    }
    for (let b = 0; b < nb; b++) {
      const v = VELOCITY_STRIDE * b;
      this.omega[3 * b] = vel[v + 3]!;
      this.omega[3 * b + 1] = vel[v + 4]!;
      this.omega[3 * b + 2] = vel[v + 5]!;
      // I in ground: R I R^T.
      const I = spec.bodies[b]!.mass.inertia;
      const r = 9 * b;
      const ig = this.inertiaGround;
      for (let i = 0; i < 3; i++) {
        for (let j = 0; j < 3; j++) {
          let s = 0;
          for (let a = 0; a < 3; a++) {
            const ria = R[r + 3 * i + a]!;
            if (ria === 0) continue;
            let t = 0;
            for (let c = 0; c < 3; c++) t += I[3 * a + c]! * R[r + 3 * j + c]!;
            s += ria * t;
          }
          ig[r + 3 * i + j] = s;
        }
      }
    }
    this.updateJacobians();
    this.updateBias();
    this.updateMassMatrix();
    this.updatePassive();
  }

  /** Body b's Jacobian columns (angular, linear at the centre of mass) for the speeds that move it. */
  private updateJacobians(): void {
    const spec = this.plant.spec;
    const dof = this.dof;
    const coms = this.statics.coms;
    const J = this.bodyJacobians;
    for (let b = 0; b < spec.bodies.length; b++) {
      const base = 6 * dof * b;
      // Pelvis angular velocity: e_i; every speed that turns the body: its joint axis u_k.
      J[base] = 1;
      J[base + dof + 1] = 1;
      J[base + 2 * dof + 2] = 1;
      const list = this.bodyDofs[b]!;
      for (let t = PELVIS_DOFS; t < list.length; t++) {
        const k = list[t]!;
        J[base + k] = this.axis[3 * k]!;
        J[base + dof + k] = this.axis[3 * k + 1]!;
        J[base + 2 * dof + k] = this.axis[3 * k + 2]!;
      }
      this.linearRows(b, coms[3 * b]!, coms[3 * b + 1]!, coms[3 * b + 2]!, J, base + 3 * dof);
    }
  }

  /**
   * The linear velocity Jacobian rows (3 x dof, row stride dof, from out[o]) of the point (x, y, z) in ground
   * carried by body b: e_i x (p - o_pelvis) and e_i for the pelvis's speeds, u_k x (p - c_k) for every joint
   * speed that moves the body; the other columns are left as they are.
   */
  private linearRows(b: number, x: number, y: number, z: number, out: Float64Array, o: number): void {
    const dof = this.dof;
    const poses = this.statics.bodyPoses;
    const rx = x - poses[0]!;
    const ry = y - poses[1]!;
    const rz = z - poses[2]!;
    // e_x x r = (0, -rz, ry); e_y x r = (rz, 0, -rx); e_z x r = (-ry, rx, 0).
    out[o] = 0;
    out[o + dof] = -rz;
    out[o + 2 * dof] = ry;
    out[o + 1] = rz;
    out[o + dof + 1] = 0;
    out[o + 2 * dof + 1] = -rx;
    out[o + 2] = -ry;
    out[o + dof + 2] = rx;
    out[o + 2 * dof + 2] = 0;
    for (let i = 3; i < 6; i++) {
      out[o + i] = i === 3 ? 1 : 0;
      out[o + dof + i] = i === 4 ? 1 : 0;
      out[o + 2 * dof + i] = i === 5 ? 1 : 0;
    }
    const list = this.bodyDofs[b]!;
    for (let t = PELVIS_DOFS; t < list.length; t++) {
      const k = list[t]!;
      const ux = this.axis[3 * k]!;
      const uy = this.axis[3 * k + 1]!;
      const uz = this.axis[3 * k + 2]!;
      const dx = x - this.centre[3 * k]!;
      const dy = y - this.centre[3 * k + 1]!;
      const dz = z - this.centre[3 * k + 2]!;
      out[o + k] = uy * dz - uz * dy;
      out[o + dof + k] = uz * dx - ux * dz;
      out[o + 2 * dof + k] = ux * dy - uy * dx;
    }
  }

  /** Each body's accelerations at nu' = 0, root to leaf (see the header). */
  private updateBias(): void {
    const spec = this.plant.spec;
    const st = this.statics;
    const poses = st.bodyPoses;
    const coms = st.coms;
    const qd = st.simQdot;
    const ab = this.originBias;
    const bias = this.bias;
    const om = this.omega;
    const w = this.w;
    const acc = this.a;
    ab[0] = 0;
    ab[1] = 0;
    ab[2] = 0;
    bias[0] = 0;
    bias[1] = 0;
    bias[2] = 0;
    let k = PELVIS_DOFS;
    for (let j = 0; j < spec.joints.length; j++) {
      const joint = spec.joints[j]!;
      const p = joint.parent;
      const c = joint.child;
      w[0] = om[3 * p]!;
      w[1] = om[3 * p + 1]!;
      w[2] = om[3 * p + 2]!;
      acc[0] = bias[6 * p]!;
      acc[1] = bias[6 * p + 1]!;
      acc[2] = bias[6 * p + 2]!;
      const first = k;
      for (let a = 0; a < joint.coordinates.length; a++, k++) {
        const s = qd[k]!;
        const ux = this.axis[3 * k]! * s;
        const uy = this.axis[3 * k + 1]! * s;
        const uz = this.axis[3 * k + 2]! * s;
        acc[0] = acc[0]! + (w[1]! * uz - w[2]! * uy);
        acc[1] = acc[1]! + (w[2]! * ux - w[0]! * uz);
        acc[2] = acc[2]! + (w[0]! * uy - w[1]! * ux);
        w[0] = w[0]! + ux;
        w[1] = w[1]! + uy;
        w[2] = w[2]! + uz;
      }
      bias[6 * c] = acc[0]!;
      bias[6 * c + 1] = acc[1]!;
      bias[6 * c + 2] = acc[2]!;
      // The joint centre as a point of the parent, then the child's origin from it.
      const cx = this.centre[3 * first]!;
      const cy = this.centre[3 * first + 1]!;
      const cz = this.centre[3 * first + 2]!;
      pointAcceleration(
        ab,
        3 * p,
        bias,
        6 * p,
        om,
        3 * p,
        poses,
        POSE_STRIDE * p,
        this.centre,
        3 * first,
        acc,
      );
      const ox = poses[POSE_STRIDE * c]!;
      const oy = poses[POSE_STRIDE * c + 1]!;
      const oz = poses[POSE_STRIDE * c + 2]!;
      // a_o = a_c + alpha x (o - c) + w x (w x (o - c)), with the child's own angular velocity.
      const rx = ox - cx;
      const ry = oy - cy;
      const rz = oz - cz;
      const al = bias;
      const ao = 6 * c;
      const wx = om[3 * c]!;
      const wy = om[3 * c + 1]!;
      const wz = om[3 * c + 2]!;
      const vx = wy * rz - wz * ry;
      const vy = wz * rx - wx * rz;
      const vz = wx * ry - wy * rx;
      ab[3 * c] = acc[0]! + (al[ao + 1]! * rz - al[ao + 2]! * ry) + (wy * vz - wz * vy);
      ab[3 * c + 1] = acc[1]! + (al[ao + 2]! * rx - al[ao]! * rz) + (wz * vx - wx * vz);
      ab[3 * c + 2] = acc[2]! + (al[ao]! * ry - al[ao + 1]! * rx) + (wx * vy - wy * vx);
    }
    for (let b = 0; b < spec.bodies.length; b++) {
      pointAcceleration(ab, 3 * b, bias, 6 * b, om, 3 * b, poses, POSE_STRIDE * b, coms, 3 * b, acc);
      bias[6 * b + 3] = acc[0]!;
      bias[6 * b + 4] = acc[1]!;
      bias[6 * b + 5] = acc[2]!;
    }
  }

  /** M = sum_b J_b^T diag(I_b, m_b) J_b over the speeds that move each body, and h from the biases. */
  private updateMassMatrix(): void {
    const spec = this.plant.spec;
    const dof = this.dof;
    const M = this.M;
    const h = this.h;
    const J = this.bodyJacobians;
    const ig = this.inertiaGround;
    const bias = this.bias;
    const om = this.omega;
    const g = this.plant.gravity;
    M.fill(0);
    h.fill(0);
    for (let b = 0; b < spec.bodies.length; b++) {
      const m = spec.bodies[b]!.mass.mass;
      const base = 6 * dof * b;
      const r = 9 * b;
      const list = this.bodyDofs[b]!;
      // Forces of the body's motion at nu' = 0: n = I alpha0 + w x I w, f = m (a0 - g).
      const wx = om[3 * b]!;
      const wy = om[3 * b + 1]!;
      const wz = om[3 * b + 2]!;
      const iwx = ig[r]! * wx + ig[r + 1]! * wy + ig[r + 2]! * wz;
      const iwy = ig[r + 3]! * wx + ig[r + 4]! * wy + ig[r + 5]! * wz;
      const iwz = ig[r + 6]! * wx + ig[r + 7]! * wy + ig[r + 8]! * wz;
      const ax = bias[6 * b]!;
      const ay = bias[6 * b + 1]!;
      const az = bias[6 * b + 2]!;
      const nx = ig[r]! * ax + ig[r + 1]! * ay + ig[r + 2]! * az + (wy * iwz - wz * iwy);
      const ny = ig[r + 3]! * ax + ig[r + 4]! * ay + ig[r + 5]! * az + (wz * iwx - wx * iwz);
      const nz = ig[r + 6]! * ax + ig[r + 7]! * ay + ig[r + 8]! * az + (wx * iwy - wy * iwx);
      const fx = m * bias[6 * b + 3]!;
      const fy = m * (bias[6 * b + 4]! + g);
      const fz = m * bias[6 * b + 5]!;
      // The body's columns gathered, speed by speed (the same values, read from one place each).
      const cols = this.columns;
      for (let s = 0; s < list.length; s++) {
        const k = list[s]!;
        for (let a = 0; a < 6; a++) cols[6 * s + a] = J[base + a * dof + k]!;
      }
      for (let s = 0; s < list.length; s++) {
        const k = list[s]!;
        const akx = cols[6 * s]!;
        const aky = cols[6 * s + 1]!;
        const akz = cols[6 * s + 2]!;
        const lkx = cols[6 * s + 3]!;
        const lky = cols[6 * s + 4]!;
        const lkz = cols[6 * s + 5]!;
        h[k] = h[k]! + akx * nx + aky * ny + akz * nz + lkx * fx + lky * fy + lkz * fz;
        // I a_k, then the row k entries against every l <= k of the body's list.
        const tx = ig[r]! * akx + ig[r + 1]! * aky + ig[r + 2]! * akz;
        const ty = ig[r + 3]! * akx + ig[r + 4]! * aky + ig[r + 5]! * akz;
        const tz = ig[r + 6]! * akx + ig[r + 7]! * aky + ig[r + 8]! * akz;
        const row = k * dof;
        for (let t = 0; t <= s; t++) {
          const c = 6 * t;
          const v =
            tx * cols[c]! +
            ty * cols[c + 1]! +
            tz * cols[c + 2]! +
            m * (lkx * cols[c + 3]! + lky * cols[c + 4]! + lkz * cols[c + 5]!);
          const at = row + list[t]!;
          M[at] = M[at]! + v;
        }
      }
    }
    // The lists are in increasing order, so each body filled (k, l) with l <= k: mirror it.
    for (let k = 0; k < dof; k++) for (let l = 0; l < k; l++) M[l * dof + k] = M[k * dof + l]!;
  }

  /**
   * The passive joints' springs and dampers (neck, shoulders, elbows: spec.ts PassiveSpec) as the plant's
   * backward-Euler step gives them (limits.ts implicitTorques, one axis at a time, with the mobility 1 / M_kk:
   * an arm's rotation about its long axis has so little inertia that its damper's explicit torque would be
   * three times the implicit one). The ball joints' limits are left out: their stiff torque acts only past a
   * range (limits.ts), which standing does not reach.
   */
  private updatePassive(): void {
    const spec = this.plant.spec;
    const q = this.statics.simQ;
    const qd = this.statics.simQdot;
    const h = this.plant.dt;
    const n = this.dof;
    this.passive.fill(0);
    for (let k = PELVIS_DOFS; k < n; k++) {
      const p = spec.joints[this.dofJoint[k]!]!.passive;
      if (!p) continue;
      const d = p.damping + h * p.stiffness;
      this.passive[k] = -(p.stiffness * q[k]! + d * qd[k]!) / (1 + (h * d) / this.M[k * n + k]!);
    }
  }

  /**
   * The linear velocity Jacobian (3 rows x dof, row-major, into out; only the columns of the speeds that move
   * the body are written, the caller zeroes the rest once) of the point point[pointAt..+2] (ground) of body b, and its
   * acceleration at nu' = 0 into bias[at..at+2].
   */
  pointJacobian(
    b: number,
    point: Float64Array,
    pointAt: number,
    out: Float64Array,
    bias: Float64Array,
    at: number,
  ): void {
    const poses = this.statics.bodyPoses;
    this.linearRows(b, point[pointAt]!, point[pointAt + 1]!, point[pointAt + 2]!, out, 0);
    pointAcceleration(
      this.originBias,
      3 * b,
      this.bias,
      6 * b,
      this.omega,
      3 * b,
      poses,
      POSE_STRIDE * b,
      point,
      pointAt,
      this.a,
    );
    bias[at] = this.a[0]!;
    bias[at + 1] = this.a[1]!;
    bias[at + 2] = this.a[2]!;
  }

  /**
   * The factor M = L^T L into L (lower triangle; M is symmetric positive definite: the bodies all have mass), by
   * Featherstone's LTL factorisation for branched trees (Featherstone 2005, Efficient factorization of the
   * joint-space inertia matrix for branched kinematic trees, IJRR 24(6):487-500): eliminated from the leaves up,
   * L keeps M's sparsity (entry (k, l) only for l a speed above k: `parentDof`), so no fill-in; the pelvis's six
   * speeds are a chain at the root.
   */
  factor(): void {
    const n = this.dof;
    const L = this.L;
    const M = this.M;
    const up = this.parentDof;
    for (let k = 0; k < n; k++) for (let l = up[k]!; l >= 0; l = up[l]!) L[k * n + l] = M[k * n + l]!;
    for (let k = 0; k < n; k++) L[k * n + k] = M[k * n + k]!;
    for (let k = n - 1; k >= 0; k--) {
      const s = L[k * n + k]!;
      if (!(s > 0)) throw new Error('dynamics: the mass matrix is not positive definite');
      const d = Math.sqrt(s);
      L[k * n + k] = d;
      for (let i = up[k]!; i >= 0; i = up[i]!) L[k * n + i] = L[k * n + i]! / d;
      for (let i = up[k]!; i >= 0; i = up[i]!) {
        const lki = L[k * n + i]!;
        for (let j = i; j >= 0; j = up[j]!) L[i * n + j] = L[i * n + j]! - lki * L[k * n + j]!;
      }
    }
  }

  /**
   * x = M^-1 v (after factor()), x and v of length dof at offsets xo and vo (may be the same array): L^T y = v
   * from the leaves up (a zero entry of v below every non-zero one costs nothing), then L x = y from the root.
   */
  solve(v: Float64Array, vo: number, x: Float64Array, xo: number): void {
    const n = this.dof;
    const L = this.L;
    const up = this.parentDof;
    if (x !== v || xo !== vo) for (let i = 0; i < n; i++) x[xo + i] = v[vo + i]!;
    for (let i = n - 1; i >= 0; i--) {
      const xi = x[xo + i]!;
      if (xi === 0) continue;
      const yi = xi / L[i * n + i]!;
      x[xo + i] = yi;
      for (let j = up[i]!; j >= 0; j = up[j]!) x[xo + j] = x[xo + j]! - L[i * n + j]! * yi;
    }
    for (let i = 0; i < n; i++) {
      let s = x[xo + i]!;
      for (let j = up[i]!; j >= 0; j = up[j]!) s -= L[i * n + j]! * x[xo + j]!;
      x[xo + i] = s / L[i * n + i]!;
    }
  }

  /**
   * x = M^-1 v in place for `count` (1 to 4) vectors at x[xo + r dof], r < count: the same doubles as solve each,
   * the second half for the four together (its sums run along the chains one after another; four at once keep
   * the arithmetic units busy).
   */
  solveFour(x: Float64Array, xo: number, count: number): void {
    const n = this.dof;
    const L = this.L;
    const up = this.parentDof;
    for (let r = 0; r < count; r++) {
      const o = xo + r * n;
      for (let i = n - 1; i >= 0; i--) {
        const xi = x[o + i]!;
        if (xi === 0) continue;
        const yi = xi / L[i * n + i]!;
        x[o + i] = yi;
        for (let j = up[i]!; j >= 0; j = up[j]!) x[o + j] = x[o + j]! - L[i * n + j]! * yi;
      }
    }
    if (count < 4) {
      for (let r = 0; r < count; r++) {
        const o = xo + r * n;
        for (let i = 0; i < n; i++) {
          let s = x[o + i]!;
          for (let j = up[i]!; j >= 0; j = up[j]!) s -= L[i * n + j]! * x[o + j]!;
          x[o + i] = s / L[i * n + i]!;
        }
      }
      return;
    }
    const o1 = xo + n;
    const o2 = xo + 2 * n;
    const o3 = xo + 3 * n;
    for (let i = 0; i < n; i++) {
      let s0 = x[xo + i]!;
      let s1 = x[o1 + i]!;
      let s2 = x[o2 + i]!;
      let s3 = x[o3 + i]!;
      for (let j = up[i]!; j >= 0; j = up[j]!) {
        const l = L[i * n + j]!;
        s0 -= l * x[xo + j]!;
        s1 -= l * x[o1 + j]!;
        s2 -= l * x[o2 + j]!;
        s3 -= l * x[o3 + j]!;
      }
      const d = L[i * n + i]!;
      x[xo + i] = s0 / d;
      x[o1 + i] = s1 / d;
      x[o2 + i] = s2 / d;
      x[o3 + i] = s3 / d;
    }
  }
}

/**
 * The acceleration at nu' = 0 of the point point[at..at+2] of a body with origin-bias ab[ai..], angular bias
 * al[li..], angular velocity om[oi..] and origin poses[pi..]: a_o + alpha x r + w x (w x r), into out.
 */
function pointAcceleration(
  ab: Float64Array,
  ai: number,
  al: Float64Array,
  li: number,
  om: Float64Array,
  oi: number,
  poses: Float64Array,
  pi: number,
  point: Float64Array,
  at: number,
  out: Float64Array,
): void {
  const rx = point[at]! - poses[pi]!;
  const ry = point[at + 1]! - poses[pi + 1]!;
  const rz = point[at + 2]! - poses[pi + 2]!;
  const wx = om[oi]!;
  const wy = om[oi + 1]!;
  const wz = om[oi + 2]!;
  const vx = wy * rz - wz * ry;
  const vy = wz * rx - wx * rz;
  const vz = wx * ry - wy * rx;
  out[0] = ab[ai]! + (al[li + 1]! * rz - al[li + 2]! * ry) + (wy * vz - wz * vy);
  out[1] = ab[ai + 1]! + (al[li + 2]! * rx - al[li]! * rz) + (wz * vx - wx * vz);
  out[2] = ab[ai + 2]! + (al[li]! * ry - al[li + 1]! * rx) + (wx * vy - wy * vx);
}
