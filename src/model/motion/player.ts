// A motion played kinematically on the ragdoll: at a time of the file, every ragdoll body posed by forward
// kinematics from the motion's coordinates (interpolated; the pelvis's six place the root), the coordinates
// read back from those poses as the simulation reads its own (JointState), every muscle's path on the posed
// bodies and its fiber at static equilibrium at that MTU length, with the file's activations when it has them,
// else the excitations given (as the simulation equilibrates its muscles at the start of a run). No physics:
// the motion is what moves the body, the muscles only show their lengths and forces along it.
import { POSE_STRIDE, VELOCITY_STRIDE } from '../kinematics/layout.ts';
import { packPoses } from '../kinematics/packed.ts';
import { kinematicTree } from '../kinematics/tree.ts';
import type { MuscleSet } from '../muscle/muscleSet.ts';
import { JointState } from '../ragdoll/jointState.ts';
import { MuscleGeometry } from '../ragdoll/muscleGeometry.ts';
import { posesAt, type RagdollSpec } from '../ragdoll/spec.ts';
import type { Model } from '../schema.ts';
import { coordinatesAt, type MotionMapping, valueAt } from './mapping.ts';
import type { Motion } from './read.ts';

const PELVIS_COORDINATES = 6;

export class MotionPlayer {
  /** First and last time of the file, s. */
  readonly start: number;
  readonly end: number;
  /** Ragdoll body poses (POSE_STRIDE a body, spec order) at the last seek. */
  readonly poses: Float64Array;
  /** The muscles' paths on the posed bodies: points, lengths (model muscle order). */
  readonly geometry: MuscleGeometry;
  /** The time of the last seek, s (file time). */
  time = Number.NaN;
  private readonly joints: JointState;
  private readonly values: Float64Array;
  private readonly modelQ: Float64Array;
  /** Per model coordinate (kinematicTree order): its index in the ragdoll's coordinates, or -1. */
  private readonly modelSource: Int32Array;
  private readonly zeroVelocities: Float64Array;
  private readonly masses: Float64Array;

  constructor(
    private readonly model: Model,
    private readonly spec: RagdollSpec,
    readonly motion: Motion,
    readonly mapping: MotionMapping,
    /** The muscles to equilibrate along the motion (the running simulation's class and properties). */
    readonly muscles: MuscleSet,
  ) {
    this.start = motion.time[0]!;
    this.end = motion.time[motion.time.length - 1]!;
    this.poses = new Float64Array(POSE_STRIDE * spec.bodies.length);
    this.zeroVelocities = new Float64Array(VELOCITY_STRIDE * spec.bodies.length);
    this.joints = new JointState(spec, mapping.coordinates.slice(0, PELVIS_COORDINATES));
    this.geometry = new MuscleGeometry(model, spec);
    this.values = new Float64Array(mapping.coordinates.length);
    const tree = kinematicTree(model);
    this.modelQ = new Float64Array(tree.coordinates.length);
    this.modelSource = Int32Array.from(tree.coordinates, (c) => mapping.coordinates.indexOf(c));
    this.masses = Float64Array.from(spec.bodies, (b) => b.mass.mass);
  }

  /** The coordinates (ragdoll order, rad and m) read back from the posed bodies at the last seek. */
  get coordinates(): Float64Array {
    return this.joints.q;
  }

  /** Whether the muscles' activations come from the file (else from the excitations given to seek). */
  get fileActivations(): boolean {
    return this.mapping.hasActivations;
  }

  /**
   * Poses the body and its muscles at file time t (clamped to the file's span). Muscles whose activation the
   * file lacks take `excitations` (model muscle order) as their activation.
   */
  seek(t: number, excitations: ArrayLike<number>): void {
    const time = Math.min(this.end, Math.max(this.start, t));
    this.time = time;
    const q = coordinatesAt(this.motion, this.mapping, time, this.values);
    const named: Record<string, number> = {};
    this.mapping.coordinates.forEach((c, i) => {
      named[c] = q[i]!;
    });
    packPoses(posesAt(this.model, this.spec, named), this.poses);
    this.joints.update(this.poses, this.zeroVelocities);
    // The paths see the model's coordinates: the ragdoll's from the file, 0 for those it lacks (as in the
    // simulation: subtalar and mtp).
    for (let i = 0; i < this.modelQ.length; i++) {
      const s = this.modelSource[i]!;
      this.modelQ[i] = s < 0 ? 0 : q[s]!;
    }
    this.geometry.update(this.poses, this.modelQ);
    const e = this.muscles.excitations;
    const columns = this.mapping.activations;
    for (let m = 0; m < e.length; m++) {
      const k = columns[m]!;
      const a = k >= 0 ? valueAt(this.motion, k, time) : excitations[m]!;
      e[m] = Math.min(1, Math.max(0, a));
    }
    this.muscles.equilibrate(this.geometry.lengths);
  }

  /** The whole body's centre of mass (x, y, z in ground, m) at the last seek. */
  centreOfMass(out: Float64Array): Float64Array {
    let m = 0;
    let x = 0;
    let y = 0;
    let z = 0;
    this.spec.bodies.forEach((b, i) => {
      const o = POSE_STRIDE * i;
      const c = b.mass.com;
      const qx = this.poses[o + 3]!;
      const qy = this.poses[o + 4]!;
      const qz = this.poses[o + 5]!;
      const qw = this.poses[o + 6]!;
      // com in ground = p + R c (R from the unit quaternion: c + 2 w (q x c) + 2 q x (q x c))
      const tx = 2 * (qy * c.z - qz * c.y);
      const ty = 2 * (qz * c.x - qx * c.z);
      const tz = 2 * (qx * c.y - qy * c.x);
      const gx = this.poses[o]! + c.x + qw * tx + (qy * tz - qz * ty);
      const gy = this.poses[o + 1]! + c.y + qw * ty + (qz * tx - qx * tz);
      const gz = this.poses[o + 2]! + c.z + qw * tz + (qx * ty - qy * tx);
      const mb = this.masses[i]!;
      m += mb;
      x += mb * gx;
      y += mb * gy;
      z += mb * gz;
    });
    out[0] = x / m;
    out[1] = y / m;
    out[2] = z / m;
    return out;
  }
}
