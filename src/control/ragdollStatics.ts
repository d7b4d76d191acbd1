// What the controller needs from the running ragdoll at its current state, read through the Simulation's
// public API and computed with the model core's pieces (the Simulation keeps these internal):
// - per controlled coordinate: value and speed (the Simulation's own), the joint axis and centre in ground, the
//   generalized force that holds the bodies beyond it against gravity, and the diagonal of the mass matrix (the
//   subtree's inertia about the axis), all from the ragdoll's own bodies (its masses, its knee at the
//   instantaneous centre);
// - per muscle: MTU length, and the moment arm about every controlled coordinate as the ragdoll applies it:
//   r = -dL/dq = sum over path points of (force direction per newton) . dP/dq, with dP/dq = u x (P - c) for
//   points beyond the joint plus the point's own motion in its body for moving points. The same compiled paths
//   and model-body mounting as the Simulation's muscles (src/model/muscle/muscleSet.ts), so these are the generalized
//   forces its tensions actually exert.
import { POSE_STRIDE, VELOCITY_STRIDE } from '../model/kinematics/layout.ts';
import { kinematicTree } from '../model/kinematics/tree.ts';
import { cos, sin } from '../model/math/libm.ts';
import { quatToMatrix, rotateInto } from '../model/math/quat.ts';
import type { Vec3 } from '../model/math/vec3.ts';
import { type CompiledPaths, compilePaths } from '../model/path/compiled.ts';
import { CompiledPoint } from '../model/path/point.ts';
import { type Preset, presetValues } from '../model/preset.ts';
import { kneeAnchors } from '../model/ragdoll/knee.ts';
import { type ModelBodyMount, modelBodyMounts, mountPoses } from '../model/ragdoll/mount.ts';
import type { Model } from '../model/schema.ts';
import type { Simulation } from '../sim/simulation.ts';

/** One controlled coordinate: which ragdoll joint and axis carries it. */
interface ControlledAxis {
  readonly joint: number;
  readonly axis: number;
  /** Index in the Simulation's coordinateNames. */
  readonly simIndex: number;
}

export class RagdollStatics {
  /** Controlled coordinates' names, in the order of every per-coordinate array here. */
  readonly coordinates: readonly string[];
  readonly muscleCount: number;
  /** Coordinate values (rad) and speeds (rad/s). */
  readonly q: Float64Array;
  readonly qdot: Float64Array;
  /** Generalized force (N m) the muscles must add to hold the current pose against gravity. */
  readonly holdTorques: Float64Array;
  /** Mass-matrix diagonal: the inertia (kg m^2) the bodies beyond each coordinate's joint present about its axis. */
  readonly inertias: Float64Array;
  /** Muscle i's moment arm about coordinate k at momentArms[i * m + k], m. */
  readonly momentArms: Float64Array;
  /** MTU length per muscle (Simulation muscle order), m, and lengthening speed, m/s. */
  readonly mtuLengths: Float64Array;
  readonly mtuSpeeds: Float64Array;
  /** Ragdoll coordinates, all of them, from the last update (Simulation coordinateNames order). */
  readonly simQ: Float64Array;
  private readonly simQdot: Float64Array;

  private readonly axes: readonly ControlledAxis[];
  private readonly gravity: number;
  private readonly mounts: readonly ModelBodyMount[];
  private readonly paths: CompiledPaths;
  private readonly poses64: Float64Array;
  private readonly velocities: Float64Array<ArrayBuffer>;
  private readonly modelPoses: Float64Array;
  private readonly modelQ: Float64Array;
  private readonly modelQdot: Float64Array;
  private readonly modelVelocities: Float64Array;
  /** Per ragdoll body: 1 where it lies beyond joint j (row j). */
  private readonly beyond: Uint8Array;
  /** Per ragdoll body: the controlled coordinates whose joint moves it. */
  private readonly movedBy: readonly Int32Array[];
  /** Per controlled coordinate: its model coordinate index (for moving path points). */
  private readonly modelCoordinate: Int32Array;
  /** Per muscle, per path point: the compiled point and the controlled coordinates it moves with, if it moves. */
  private readonly moving: readonly (
    | readonly ({ point: CompiledPoint; along: Int32Array } | null)[]
    | null
  )[];
  /** Per controlled coordinate: axis (3) and centre (3) in ground. */
  private readonly axisGround: Float64Array;
  private readonly centreGround: Float64Array;
  /** Per ragdoll body: rotation matrix (9) and centre of mass in ground (3). */
  private readonly rotations: Float64Array;
  private readonly coms: Float64Array;
  private readonly anchors = new Float64Array(6);
  private readonly rate = new Float64Array(3);
  private readonly turned = new Float64Array(3);

  constructor(
    model: Model,
    private readonly sim: Simulation,
    preset: Preset,
    coordinates: readonly string[],
  ) {
    const spec = sim.spec;
    const values = presetValues(model, preset);
    if (Math.abs(values.totalMass - spec.totalMass) > 1e-6 * values.totalMass) {
      throw new Error(`controller: preset '${preset}' does not match the simulation's ${spec.totalMass} kg`);
    }
    this.gravity = values.gravity;
    this.coordinates = [...coordinates];
    this.axes = coordinates.map((name) => {
      const joint = spec.joints.findIndex((j) => j.coordinates.includes(name));
      const simIndex = sim.coordinateNames.indexOf(name);
      if (joint < 0 || simIndex < 0) throw new Error(`controller: the ragdoll has no coordinate ${name}`);
      return { joint, axis: spec.joints[joint]!.coordinates.indexOf(name), simIndex };
    });
    const m = coordinates.length;
    const nb = spec.bodies.length;
    this.muscleCount = model.muscles.length;
    this.q = new Float64Array(m);
    this.qdot = new Float64Array(m);
    this.holdTorques = new Float64Array(m);
    this.inertias = new Float64Array(m);
    this.momentArms = new Float64Array(this.muscleCount * m);
    this.mtuLengths = new Float64Array(this.muscleCount);
    this.mtuSpeeds = new Float64Array(this.muscleCount);
    this.simQ = new Float64Array(sim.coordinateNames.length);
    this.simQdot = new Float64Array(sim.coordinateNames.length);
    this.axisGround = new Float64Array(3 * m);
    this.centreGround = new Float64Array(3 * m);
    this.rotations = new Float64Array(9 * nb);
    this.coms = new Float64Array(3 * nb);
    this.poses64 = new Float64Array(POSE_STRIDE * nb);
    this.velocities = new Float64Array(VELOCITY_STRIDE * nb);

    // Subtrees: body b lies beyond joint j if the chain of parents from b reaches j's child.
    this.beyond = new Uint8Array(spec.joints.length * nb);
    spec.joints.forEach((j, k) => {
      for (let b = 0; b < nb; b++) {
        for (let c = b; c >= 0; c = spec.bodies[c]!.parent) {
          if (c === j.child) {
            this.beyond[k * nb + b] = 1;
            break;
          }
        }
      }
    });
    this.movedBy = spec.bodies.map((_, b) =>
      Int32Array.from(this.axes.flatMap((a, k) => (this.beyond[a.joint * nb + b] === 1 ? [k] : []))),
    );

    // The model bodies on the ragdoll, as the Simulation mounts them.
    const tree = kinematicTree(model);
    const modelBodies = tree.bodies.slice(1);
    this.mounts = modelBodyMounts(model, spec);
    this.paths = compilePaths(model, modelBodies, tree.coordinates);
    this.modelPoses = new Float64Array(POSE_STRIDE * modelBodies.length);
    this.modelQ = new Float64Array(tree.coordinates.length);
    if (sim.modelCoordinates().length !== tree.coordinates.length) {
      throw new Error('controller: the simulation and the model have different coordinates');
    }
    this.modelQdot = new Float64Array(tree.coordinates.length);
    this.modelVelocities = new Float64Array(VELOCITY_STRIDE * modelBodies.length);
    this.modelCoordinate = Int32Array.from(coordinates, (c) => tree.coordinateIndex.get(c) ?? -1);
    const coordinateIndex = (c: string) => tree.coordinateIndex.get(c)!;
    this.moving = model.muscles.map((mu) =>
      mu.path.some((p) => p.type === 'moving')
        ? mu.path.map((p) => {
            if (p.type !== 'moving') return null;
            const point = CompiledPoint.of(p, coordinateIndex);
            const own = point.ownCoordinates();
            const along = Int32Array.from(
              coordinates.flatMap((_, k) => (own.includes(this.modelCoordinate[k]!) ? [k] : [])),
            );
            return { point, along };
          })
        : null,
    );
  }

  /** Reads the simulation's current state and recomputes everything. */
  update(): void {
    const sim = this.sim;
    const spec = sim.spec;
    sim.coordinates(this.simQ);
    sim.coordinateSpeeds(this.simQdot);
    const poses = sim.bodyPoses(this.poses64);
    sim.bodyVelocities(this.velocities);
    const nb = spec.bodies.length;
    for (let b = 0; b < nb; b++) {
      quatToMatrix(poses, POSE_STRIDE * b + 3, this.rotations, 9 * b);
      const c = spec.bodies[b]!.mass.com;
      const r = 9 * b;
      const R = this.rotations;
      const k = POSE_STRIDE * b;
      this.coms[3 * b] = poses[k]! + R[r]! * c.x + R[r + 1]! * c.y + R[r + 2]! * c.z;
      this.coms[3 * b + 1] = poses[k + 1]! + R[r + 3]! * c.x + R[r + 4]! * c.y + R[r + 5]! * c.z;
      this.coms[3 * b + 2] = poses[k + 2]! + R[r + 6]! * c.x + R[r + 7]! * c.y + R[r + 8]! * c.z;
    }
    this.updateAxes();
    this.updateDynamics();
    // Muscle paths on the model bodies mounted on the ragdoll's, at the model coordinates the Simulation's muscle
    // step gives them (hinge angles clamped to their ranges), so these are the lengths and arms the muscles have.
    mountPoses(this.mounts, poses, this.modelPoses);
    sim.modelCoordinates(this.modelQ);
    this.paths.update(this.modelPoses, this.modelQ);
    this.mtuLengths.set(this.paths.lengths);
    // Speeds: each model body moves with its ragdoll body (the path points' own motion needs the controlled
    // coordinates' rates only: every moving point of gait2392 follows a knee).
    this.mountVelocities();
    for (let k = 0; k < this.axes.length; k++) {
      const mc = this.modelCoordinate[k]!;
      if (mc >= 0) this.modelQdot[mc] = this.qdot[k]!;
    }
    this.paths.updateSpeeds(this.modelVelocities, this.modelQdot);
    this.mtuSpeeds.set(this.paths.speeds);
    this.updateMomentArms();
  }

  /** Velocity of each model body's origin and its angular velocity, from its ragdoll body's. */
  private mountVelocities(): void {
    const v = this.velocities;
    for (let i = 0; i < this.mounts.length; i++) {
      const b = this.mounts[i]!.body;
      const w = VELOCITY_STRIDE * b;
      const o = POSE_STRIDE * i;
      const k = POSE_STRIDE * b;
      const wx = v[w + 3]!;
      const wy = v[w + 4]!;
      const wz = v[w + 5]!;
      // v_origin(model) = v_origin(ragdoll) + w x (o_model - o_ragdoll)
      const dx = this.modelPoses[o]! - this.poses64[k]!;
      const dy = this.modelPoses[o + 1]! - this.poses64[k + 1]!;
      const dz = this.modelPoses[o + 2]! - this.poses64[k + 2]!;
      const out = VELOCITY_STRIDE * i;
      this.modelVelocities[out] = v[w]! + wy * dz - wz * dy;
      this.modelVelocities[out + 1] = v[w + 1]! + wz * dx - wx * dz;
      this.modelVelocities[out + 2] = v[w + 2]! + wx * dy - wy * dx;
      this.modelVelocities[out + 3] = wx;
      this.modelVelocities[out + 4] = wy;
      this.modelVelocities[out + 5] = wz;
    }
  }

  /** Axis, centre, value and speed of every controlled coordinate. */
  private updateAxes(): void {
    const spec = this.sim.spec;
    const R = this.rotations;
    const poses = this.poses64;
    for (let k = 0; k < this.axes.length; k++) {
      const { joint, axis, simIndex } = this.axes[k]!;
      const j = spec.joints[joint]!;
      const p = j.parent;
      const r = 9 * p;
      // The joint centre: the parent frame's origin, or for the knee the instantaneous centre.
      let cx = j.parentFrame.translation.x;
      let cy = j.parentFrame.translation.y;
      let cz = j.parentFrame.translation.z;
      if (j.translating) {
        kneeAnchors(j, this.simQ[this.axes[k]!.simIndex - axis]!, this.anchors);
        cx = this.anchors[0]!;
        cy = this.anchors[1]!;
        cz = this.anchors[2]!;
      }
      const o = POSE_STRIDE * p;
      this.centreGround[3 * k] = poses[o]! + R[r]! * cx + R[r + 1]! * cy + R[r + 2]! * cz;
      this.centreGround[3 * k + 1] = poses[o + 1]! + R[r + 3]! * cx + R[r + 4]! * cy + R[r + 5]! * cz;
      this.centreGround[3 * k + 2] = poses[o + 2]! + R[r + 6]! * cx + R[r + 7]! * cy + R[r + 8]! * cz;
      // The axis in F (parallel to the parent body), carried by the rotations before it in the sequence.
      const first = simIndex - axis;
      const t = this.turned;
      t[0] = j.axes[axis]!.x;
      t[1] = j.axes[axis]!.y;
      t[2] = j.axes[axis]!.z;
      for (let before = axis - 1; before >= 0; before--)
        rotateAbout(j.axes[before]!, this.simQ, first + before, t);
      const ax = t[0]!;
      const ay = t[1]!;
      const az = t[2]!;
      const n = Math.sqrt(ax * ax + ay * ay + az * az);
      this.axisGround[3 * k] = (R[r]! * ax + R[r + 1]! * ay + R[r + 2]! * az) / n;
      this.axisGround[3 * k + 1] = (R[r + 3]! * ax + R[r + 4]! * ay + R[r + 5]! * az) / n;
      this.axisGround[3 * k + 2] = (R[r + 6]! * ax + R[r + 7]! * ay + R[r + 8]! * az) / n;
      this.q[k] = this.simQ[simIndex]!;
      this.qdot[k] = this.simQdot[simIndex]!;
    }
  }

  /** Hold torques and mass-matrix diagonal from the bodies beyond each controlled coordinate's joint. */
  private updateDynamics(): void {
    const spec = this.sim.spec;
    const nb = spec.bodies.length;
    const R = this.rotations;
    for (let k = 0; k < this.axes.length; k++) {
      const j = this.axes[k]!.joint;
      const ux = this.axisGround[3 * k]!;
      const uy = this.axisGround[3 * k + 1]!;
      const uz = this.axisGround[3 * k + 2]!;
      const px = this.centreGround[3 * k]!;
      const py = this.centreGround[3 * k + 1]!;
      const pz = this.centreGround[3 * k + 2]!;
      let hold = 0;
      let inertia = 0;
      for (let b = 0; b < nb; b++) {
        if (this.beyond[j * nb + b] !== 1) continue;
        const mass = spec.bodies[b]!.mass;
        const dx = this.coms[3 * b]! - px;
        const dy = this.coms[3 * b + 1]! - py;
        const dz = this.coms[3 * b + 2]! - pz;
        // Gravity (0, -g m, 0) at the centre of mass: torque about the centre d x F, along u; hold = minus it.
        // (d x F) . u with F = (0, -gm, 0): (-dz * (-gm)) ux + (dx * (-gm)) uz = g m (dz ux - dx uz).
        hold -= this.gravity * mass.mass * (dz * ux - dx * uz);
        // m |u x d|^2 + u^T (R I R^T) u.
        const cx = uy * dz - uz * dy;
        const cy = uz * dx - ux * dz;
        const cz = ux * dy - uy * dx;
        const r = 9 * b;
        // u in the body frame: R^T u.
        const bx = R[r]! * ux + R[r + 3]! * uy + R[r + 6]! * uz;
        const by = R[r + 1]! * ux + R[r + 4]! * uy + R[r + 7]! * uz;
        const bz = R[r + 2]! * ux + R[r + 5]! * uy + R[r + 8]! * uz;
        const I = mass.inertia;
        const own =
          bx * (I[0] * bx + I[1] * by + I[2] * bz) +
          by * (I[3] * bx + I[4] * by + I[5] * bz) +
          bz * (I[6] * bx + I[7] * by + I[8] * bz);
        inertia += mass.mass * (cx * cx + cy * cy + cz * cz) + own;
      }
      this.holdTorques[k] = hold;
      this.inertias[k] = inertia;
    }
  }

  /** r_ik = sum over muscle i's active points of d . dP/dq_k (see the file header). */
  private updateMomentArms(): void {
    const paths = this.paths;
    const m = this.axes.length;
    const arms = this.momentArms;
    arms.fill(0);
    const P = paths.points;
    const D = paths.directions;
    const u = this.axisGround;
    const c = this.centreGround;
    for (let i = 0; i < this.muscleCount; i++) {
      const moving = this.moving[i];
      for (let s = paths.first[i]!, end = s + paths.count[i]!; s < end; s++) {
        const mb = paths.pointBody[s]!;
        if (mb < 0) continue;
        const body = this.mounts[mb]!.body;
        const o = 3 * s;
        const dx = D[o]!;
        const dy = D[o + 1]!;
        const dz = D[o + 2]!;
        const list = this.movedBy[body]!;
        for (let t = 0; t < list.length; t++) {
          const k = list[t]!;
          // d . (u x (P - c)) = u . ((P - c) x d)
          const rx = P[o]! - c[3 * k]!;
          const ry = P[o + 1]! - c[3 * k + 1]!;
          const rz = P[o + 2]! - c[3 * k + 2]!;
          arms[i * m + k] =
            arms[i * m + k]! +
            u[3 * k]! * (ry * dz - rz * dy) +
            u[3 * k + 1]! * (rz * dx - rx * dz) +
            u[3 * k + 2]! * (rx * dy - ry * dx);
        }
        const mover = moving?.[paths.pointIndex[s]!];
        if (!mover) continue;
        // A moving point slides in its body with its coordinate: d . (R_body d(local)/dq).
        for (let t = 0; t < mover.along.length; t++) {
          const k = mover.along[t]!;
          mover.point.localRate(this.modelQ, this.modelCoordinate[k]!, this.rate, 0);
          const q = POSE_STRIDE * mb;
          const mp = this.modelPoses;
          const g = quatScratch;
          rotateInto(
            mp[q + 3]!,
            mp[q + 4]!,
            mp[q + 5]!,
            mp[q + 6]!,
            this.rate[0]!,
            this.rate[1]!,
            this.rate[2]!,
            g,
            0,
          );
          arms[i * m + k] = arms[i * m + k]! + g[0]! * dx + g[1]! * dy + g[2]! * dz;
        }
      }
    }
  }
}

/**
 * v (3, in place) rotated about the axis a (normalised here) by angles[at] (Rodrigues). Numbers travel in
 * arrays, not arguments: V8 boxes each double passed to a call it does not inline.
 */
function rotateAbout(a: Vec3, angles: Float64Array, at: number, v: Float64Array): void {
  const n = Math.sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  const kx = a.x / n;
  const ky = a.y / n;
  const kz = a.z / n;
  const angle = angles[at]!;
  const c = cos(angle);
  const s = sin(angle);
  const vx = v[0]!;
  const vy = v[1]!;
  const vz = v[2]!;
  const dot = kx * vx + ky * vy + kz * vz;
  v[0] = vx * c + (ky * vz - kz * vy) * s + kx * dot * (1 - c);
  v[1] = vy * c + (kz * vx - kx * vz) * s + ky * dot * (1 - c);
  v[2] = vz * c + (kx * vy - ky * vx) * s + kz * dot * (1 - c);
}

const quatScratch = new Float64Array(3);
