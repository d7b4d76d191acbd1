// What the controller needs from the running ragdoll at its current state, read through the plant
// (plant.ts) and computed with the model core's pieces:
// - per controlled coordinate: value and speed (the Simulation's own), the joint axis and centre in ground, the
//   generalized force that holds the bodies beyond it against gravity, and the diagonal of the mass matrix (the
//   subtree's inertia about the axis), all from the ragdoll's own bodies (its masses, its knee at the
//   instantaneous centre);
// - per muscle: MTU length, and the moment arm about every controlled coordinate as the ragdoll applies it:
//   r = -dL/dq = sum over path points of (force direction per newton) . dP/dq, with dP/dq = u x (P - c) for
//   points beyond the joint plus the point's own motion in its body for moving points, from the plant's own
//   muscle geometry (src/model/ragdoll/muscleGeometry.ts), so these are the generalized forces its tensions
//   actually exert.
import { POSE_STRIDE } from '../model/kinematics/layout.ts';
import { sincosInto } from '../model/math/libm.ts';
import { quatToMatrix } from '../model/math/quat.ts';
import type { Vec3 } from '../model/math/vec3.ts';
import { kneeAnchors } from '../model/ragdoll/knee.ts';
import type { CoordinateAxes } from '../model/ragdoll/muscleGeometry.ts';
import type { RagdollSpec } from '../model/ragdoll/spec.ts';
import type { Plant } from './plant.ts';

/** One controlled coordinate: which ragdoll joint and axis carries it. */
interface ControlledAxis {
  readonly joint: number;
  readonly axis: number;
  /** Index in the plant's coordinateNames. */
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
  /** MTU length per muscle (the plant's muscle order), m, and lengthening speed, m/s. */
  readonly mtuLengths: Float64Array;
  readonly mtuSpeeds: Float64Array;
  /** Ragdoll coordinates and their rates, all of them, from the last update (the plant's coordinateNames order). */
  readonly simQ: Float64Array;
  readonly simQdot: Float64Array;
  /** Ragdoll body poses (POSE_STRIDE) from the last update. */
  readonly bodyPoses: Float64Array;

  private readonly axes: readonly ControlledAxis[];
  private readonly gravity: number;
  /** Per ragdoll body: 1 where controlled coordinate k's joint turns it (row k). */
  private readonly beyond: Uint8Array;
  /** Per controlled coordinate: axis and centre in ground, for the plant's moment arms. */
  /** Per controlled coordinate: its axis and centre in ground at the last update, and the bodies it turns. */
  readonly frames: CoordinateAxes;
  private readonly axisGround: Float64Array;
  private readonly centreGround: Float64Array;
  /** Per ragdoll body: rotation matrix (9) and centre of mass in ground (3). */
  readonly rotations: Float64Array;
  readonly coms: Float64Array;
  private readonly anchors = new Float64Array(6);
  private readonly turned = new Float64Array(3);

  constructor(
    private readonly plant: Plant,
    coordinates: readonly string[],
  ) {
    const spec = plant.spec;
    this.gravity = plant.gravity;
    this.coordinates = [...coordinates];
    this.axes = coordinates.map((name) => {
      const joint = spec.joints.findIndex((j) => j.coordinates.includes(name));
      const simIndex = plant.coordinateNames.indexOf(name);
      if (joint < 0 || simIndex < 0) throw new Error(`controller: the ragdoll has no coordinate ${name}`);
      return { joint, axis: spec.joints[joint]!.coordinates.indexOf(name), simIndex };
    });
    const m = coordinates.length;
    const nb = spec.bodies.length;
    this.muscleCount = plant.muscleNames.length;
    this.q = new Float64Array(m);
    this.qdot = new Float64Array(m);
    this.holdTorques = new Float64Array(m);
    this.inertias = new Float64Array(m);
    this.momentArms = new Float64Array(this.muscleCount * m);
    this.mtuLengths = new Float64Array(this.muscleCount);
    this.mtuSpeeds = new Float64Array(this.muscleCount);
    this.simQ = new Float64Array(plant.coordinateNames.length);
    this.simQdot = new Float64Array(plant.coordinateNames.length);
    this.rotations = new Float64Array(9 * nb);
    this.coms = new Float64Array(3 * nb);
    this.bodyPoses = new Float64Array(POSE_STRIDE * nb);
    this.frames = plant.muscleGeometry().axes(
      coordinates,
      this.axes.map((a) => a.joint),
    );
    this.axisGround = this.frames.axis;
    this.centreGround = this.frames.centre;

    // The bodies each controlled coordinate turns: the subtrees the moment arms use too.
    this.beyond = new Uint8Array(m * nb);
    this.frames.movedBy.forEach((list, b) => {
      for (const k of list) this.beyond[k * nb + b] = 1;
    });
  }

  /** Reads the plant's current state and recomputes everything. */
  update(): void {
    const plant = this.plant;
    const spec = plant.spec;
    plant.coordinates(this.simQ);
    plant.coordinateSpeeds(this.simQdot);
    const poses = plant.bodyTransforms(this.bodyPoses);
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
    // The plant's muscle geometry at this state: the lengths, speeds and arms its muscles have.
    const geometry = plant.muscleGeometry();
    this.mtuLengths.set(geometry.lengths);
    this.mtuSpeeds.set(geometry.speeds);
    geometry.momentArms(this.frames, this.momentArms);
  }

  /** Axis, centre, value and speed of every controlled coordinate. */
  private updateAxes(): void {
    const spec = this.plant.spec;
    for (let k = 0; k < this.axes.length; k++) {
      const { joint, axis, simIndex } = this.axes[k]!;
      coordinateAxis(
        spec,
        joint,
        axis,
        simIndex,
        this.simQ,
        this.bodyPoses,
        this.rotations,
        this.anchors,
        this.turned,
        this.axisGround,
        this.centreGround,
        k,
      );
      this.q[k] = this.simQ[simIndex]!;
      this.qdot[k] = this.simQdot[simIndex]!;
    }
  }

  /** Hold torques and mass-matrix diagonal from the bodies beyond each controlled coordinate's joint. */
  private updateDynamics(): void {
    const spec = this.plant.spec;
    const nb = spec.bodies.length;
    const R = this.rotations;
    for (let k = 0; k < this.axes.length; k++) {
      const ux = this.axisGround[3 * k]!;
      const uy = this.axisGround[3 * k + 1]!;
      const uz = this.axisGround[3 * k + 2]!;
      const px = this.centreGround[3 * k]!;
      const py = this.centreGround[3 * k + 1]!;
      const pz = this.centreGround[3 * k + 2]!;
      let hold = 0;
      let inertia = 0;
      for (let b = 0; b < nb; b++) {
        if (this.beyond[k * nb + b] !== 1) continue;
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
}

/**
 * The axis (unit, ground) and a point of it (the joint centre; the knee's instantaneous centre) of the ragdoll
 * coordinate `axis` of joint `joint`, whose value is simQ[simIndex], into axisOut / centreOut at 3 * at, from the
 * bodies' poses and rotation matrices (9 a body). `anchors` (6) and `turned` (3) are scratch.
 */
export function coordinateAxis(
  spec: RagdollSpec,
  joint: number,
  axis: number,
  simIndex: number,
  simQ: Float64Array,
  poses: Float64Array,
  R: Float64Array,
  anchors: Float64Array,
  turned: Float64Array,
  axisOut: Float64Array,
  centreOut: Float64Array,
  at: number,
): void {
  const j = spec.joints[joint]!;
  const p = j.parent;
  const r = 9 * p;
  // The joint centre: the parent frame's origin, or for the knee the instantaneous centre.
  let cx = j.parentFrame.translation.x;
  let cy = j.parentFrame.translation.y;
  let cz = j.parentFrame.translation.z;
  if (j.translating) {
    kneeAnchors(j, simQ[simIndex - axis]!, anchors);
    cx = anchors[0]!;
    cy = anchors[1]!;
    cz = anchors[2]!;
  }
  const o = POSE_STRIDE * p;
  centreOut[3 * at] = poses[o]! + R[r]! * cx + R[r + 1]! * cy + R[r + 2]! * cz;
  centreOut[3 * at + 1] = poses[o + 1]! + R[r + 3]! * cx + R[r + 4]! * cy + R[r + 5]! * cz;
  centreOut[3 * at + 2] = poses[o + 2]! + R[r + 6]! * cx + R[r + 7]! * cy + R[r + 8]! * cz;
  // The axis in F (parallel to the parent body), carried by the rotations before it in the sequence.
  const first = simIndex - axis;
  const t = turned;
  t[0] = j.axes[axis]!.x;
  t[1] = j.axes[axis]!.y;
  t[2] = j.axes[axis]!.z;
  for (let before = axis - 1; before >= 0; before--) rotateAbout(j.axes[before]!, simQ, first + before, t);
  const ax = t[0]!;
  const ay = t[1]!;
  const az = t[2]!;
  const n = Math.sqrt(ax * ax + ay * ay + az * az);
  axisOut[3 * at] = (R[r]! * ax + R[r + 1]! * ay + R[r + 2]! * az) / n;
  axisOut[3 * at + 1] = (R[r + 3]! * ax + R[r + 4]! * ay + R[r + 5]! * az) / n;
  axisOut[3 * at + 2] = (R[r + 6]! * ax + R[r + 7]! * ay + R[r + 8]! * az) / n;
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
  sincosInto(angles[at]!, trig, 0);
  const c = trig[0]!;
  const s = trig[1]!;
  const vx = v[0]!;
  const vy = v[1]!;
  const vz = v[2]!;
  const dot = kx * vx + ky * vy + kz * vz;
  v[0] = vx * c + (ky * vz - kz * vy) * s + kx * dot * (1 - c);
  v[1] = vy * c + (kz * vx - kx * vz) * s + ky * dot * (1 - c);
  v[2] = vz * c + (kx * vy - ky * vx) * s + kz * dot * (1 - c);
}

/** cos and sin of rotateAbout's angle (sincosInto). */
const trig = new Float64Array(2);
