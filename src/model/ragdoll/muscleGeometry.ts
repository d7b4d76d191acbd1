// The muscles' paths on the ragdoll: one compiled path set on the model bodies mounted on the ragdoll's bodies,
// shared by everything that needs muscle geometry. The physics step takes lengths from it and puts the
// tensions back through it as wrenches on the ragdoll's bodies; a controller reads lengths, lengthening speeds
// and moment arms from the same object at the current state, so its moment arms are those of the forces the
// muscles actually exert (no second path compilation, no second mounting).
//
// Moment arm of muscle i about a coordinate k turning the bodies beyond its joint about the unit axis u through
// the centre c (in ground): r_ik = -dL/dq_k = sum over the muscle's active points of d . dP/dq_k, where d is the
// force on the point per newton of tension (each segment pulls its ends together) and dP/dq_k = u x (P - c) for
// points on bodies beyond the joint, plus the point's own motion in its body for moving points
// (R_body dp_local/dq_k). This is OpenSim's generalized force of a path (GeometryPath::addInEquivalentForces)
// per newton, for the ragdoll's joints.
import { POSE_STRIDE, VELOCITY_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import { kinematicTree } from '../kinematics/tree.ts';
import { rotateInto } from '../math/quat.ts';
import { type CompiledPaths, compilePaths } from '../path/compiled.ts';
import { CompiledPoint, coordinateRanges } from '../path/point.ts';
import type { WrappedPathOptions } from '../path/wrap/wrappedPath.ts';
import type { Model } from '../schema.ts';
import {
  addMountedWrenches,
  type ModelBodyMount,
  type MountedBodies,
  modelBodyMounts,
  mountPoses,
} from './mount.ts';

/**
 * The coordinates a reader wants moment arms about, with their axes and centres in ground, which the reader
 * fills before each MuscleGeometry.momentArms call (made by MuscleGeometry.axes, allocated once).
 */
export interface CoordinateAxes {
  /** Coordinate names, in the order of every per-coordinate array here. */
  readonly names: readonly string[];
  /** Per coordinate: unit axis (3) in ground. */
  readonly axis: Float64Array;
  /** Per coordinate: a point on the axis (3) in ground. */
  readonly centre: Float64Array;
  /** Per ragdoll body: the coordinates (indices into names) whose joint moves it. */
  readonly movedBy: readonly Int32Array[];
  /** Per muscle, per path point: the coordinates (indices into names) a moving point slides with, or null. */
  readonly sliding: readonly (readonly (Int32Array | null)[] | null)[];
  /** Per coordinate: its index in the model's coordinates (kinematicTree order), -1 if the model lacks it. */
  readonly modelCoordinate: Int32Array;
}

export class MuscleGeometry {
  /** The compiled paths on the model bodies (kinematicTree order, ground excluded). */
  readonly paths: CompiledPaths;
  /** Every model body with the ragdoll body it is mounted on. */
  readonly mounts: readonly ModelBodyMount[];
  /** The model bodies' poses (POSE_STRIDE) of the last update, from the ragdoll bodies' poses. */
  readonly modelPoses: Float64Array;
  /** The model coordinates (kinematicTree order) of the last update. */
  readonly modelCoordinates: Float64Array;
  private readonly modelVelocities: Float64Array;
  private readonly modelWrenches: Float64Array;
  private readonly points: readonly (readonly (CompiledPoint | null)[] | null)[];
  private readonly rate = new Float64Array(3);
  private readonly turned = new Float64Array(3);

  constructor(
    private readonly model: Model,
    private readonly spec: MountedBodies,
    /** The wrapping muscles' WrappedPath options (compilePaths). */
    wrapOptions: WrappedPathOptions = {},
  ) {
    const tree = kinematicTree(model);
    const modelBodies = tree.bodies.slice(1);
    this.mounts = modelBodyMounts(model, spec);
    this.paths = compilePaths(model, modelBodies, tree.coordinates, wrapOptions);
    this.modelPoses = new Float64Array(POSE_STRIDE * modelBodies.length);
    this.modelCoordinates = new Float64Array(tree.coordinates.length);
    this.modelVelocities = new Float64Array(VELOCITY_STRIDE * modelBodies.length);
    this.modelWrenches = new Float64Array(WRENCH_STRIDE * modelBodies.length);
    const coordinateIndex = (c: string) => tree.coordinateIndex.get(c)!;
    const rangeOf = coordinateRanges(model.coordinates);
    this.points = model.muscles.map((mu) =>
      mu.path.some((p) => p.type === 'moving')
        ? mu.path.map((p) => (p.type === 'moving' ? CompiledPoint.of(p, coordinateIndex, rangeOf) : null))
        : null,
    );
  }

  /** MTU length per muscle (model order), m, at the last update. */
  get lengths(): Float64Array {
    return this.paths.lengths;
  }

  /** Lengthening speed per muscle, m/s, at the last updateSpeeds. */
  get speeds(): Float64Array {
    return this.paths.speeds;
  }

  /**
   * The physics step's pass: MTU lengths at the ragdoll bodies' poses and the model coordinates (kinematicTree
   * order), and what applyTensions needs, at the lean pass's cost (compiled.ts updateLengths).
   */
  updateLengths(ragdollPoses: Float64Array, modelCoordinates: Float64Array): void {
    mountPoses(this.mounts, ragdollPoses, this.modelPoses);
    this.modelCoordinates.set(modelCoordinates);
    this.paths.updateLengths(this.modelPoses, this.modelCoordinates);
  }

  /** Every path point placed in ground, with lengths and directions (compiled.ts update), for readers. */
  update(ragdollPoses: Float64Array, modelCoordinates: Float64Array): void {
    mountPoses(this.mounts, ragdollPoses, this.modelPoses);
    this.modelCoordinates.set(modelCoordinates);
    this.paths.update(this.modelPoses, this.modelCoordinates);
  }

  /**
   * Lengthening speeds at the last update's configuration: each model body moves with its ragdoll body
   * (ragdollPoses and ragdollVelocities, VELOCITY_STRIDE: origin velocity and angular velocity), moving points
   * slide with the model coordinates' rates (kinematicTree order).
   */
  updateSpeeds(ragdollPoses: Float64Array, ragdollVelocities: Float64Array, modelRates: Float64Array): void {
    const v = ragdollVelocities;
    const out = this.modelVelocities;
    for (let i = 0; i < this.mounts.length; i++) {
      const b = this.mounts[i]!.body;
      const w = VELOCITY_STRIDE * b;
      const o = POSE_STRIDE * i;
      const k = POSE_STRIDE * b;
      const wx = v[w + 3]!;
      const wy = v[w + 4]!;
      const wz = v[w + 5]!;
      // v_origin(model) = v_origin(ragdoll) + w x (o_model - o_ragdoll)
      const dx = this.modelPoses[o]! - ragdollPoses[k]!;
      const dy = this.modelPoses[o + 1]! - ragdollPoses[k + 1]!;
      const dz = this.modelPoses[o + 2]! - ragdollPoses[k + 2]!;
      const r = VELOCITY_STRIDE * i;
      out[r] = v[w]! + wy * dz - wz * dy;
      out[r + 1] = v[w + 1]! + wz * dx - wx * dz;
      out[r + 2] = v[w + 2]! + wx * dy - wy * dx;
      out[r + 3] = wx;
      out[r + 4] = wy;
      out[r + 5] = wz;
    }
    this.paths.updateSpeeds(out, modelRates);
  }

  /**
   * Adds the tensions (N, per muscle) to the ragdoll bodies' wrenches (WRENCH_STRIDE, torque about each ragdoll
   * body's origin, ground) and writes the moving points' generalized forces per model coordinate (N m) into
   * `generalizedForces`, at the last update's configuration.
   */
  applyTensions(
    tensions: Float64Array,
    ragdollPoses: Float64Array,
    ragdollWrenches: Float64Array,
    generalizedForces: Float64Array,
  ): void {
    this.paths.accumulateWrenches(tensions, this.modelWrenches);
    this.paths.accumulateGeneralizedForces(tensions, generalizedForces);
    addMountedWrenches(this.mounts, this.modelPoses, this.modelWrenches, ragdollPoses, ragdollWrenches);
  }

  /**
   * The coordinates to take moment arms about: `joints[k]` is the ragdoll joint (spec order) that turns
   * coordinate `names[k]`. Allocated once; the caller fills axis and centre before each momentArms call.
   */
  axes(names: readonly string[], joints: ArrayLike<number>): CoordinateAxes {
    const spec = this.spec;
    const tree = kinematicTree(this.model);
    const nb = spec.bodies.length;
    // Body b lies beyond joint j if the chain of parents from b reaches j's child.
    const beyond = (j: number, b: number) => {
      for (let c = b; c >= 0; c = spec.bodies[c]!.parent) if (c === spec.joints[j]!.child) return true;
      return false;
    };
    const movedBy = Array.from({ length: nb }, (_, b) =>
      Int32Array.from(names.flatMap((_, k) => (beyond(joints[k]!, b) ? [k] : []))),
    );
    const modelCoordinate = Int32Array.from(names, (c) => tree.coordinateIndex.get(c) ?? -1);
    const sliding = this.points.map((path) =>
      path === null
        ? null
        : path.map((point) => {
            if (point === null) return null;
            const own = point.ownCoordinates();
            return Int32Array.from(names.flatMap((_, k) => (own.includes(modelCoordinate[k]!) ? [k] : [])));
          }),
    );
    return {
      names: [...names],
      axis: new Float64Array(3 * names.length),
      centre: new Float64Array(3 * names.length),
      movedBy,
      sliding,
      modelCoordinate,
    };
  }

  /**
   * Moment arms (m) at the last update (points and directions placed: update, not updateLengths): muscle i's
   * about axes coordinate k at out[i * m + k], m = axes.names.length (see the file header).
   */
  momentArms(axes: CoordinateAxes, out: Float64Array): void {
    const paths = this.paths;
    const m = axes.names.length;
    out.fill(0);
    const P = paths.points;
    const D = paths.directions;
    // Read once: each of these getters checks that the points are fresh (P's read made them so).
    const first = paths.first;
    const count = paths.count;
    const pointBody = paths.pointBody;
    const pointIndex = paths.pointIndex;
    const u = axes.axis;
    const c = axes.centre;
    const mp = this.modelPoses;
    const g = this.turned;
    for (let i = 0; i < this.points.length; i++) {
      const sliding = axes.sliding[i];
      for (let s = first[i]!, end = s + count[i]!; s < end; s++) {
        const mb = pointBody[s]!;
        if (mb < 0) continue;
        const o = 3 * s;
        const dx = D[o]!;
        const dy = D[o + 1]!;
        const dz = D[o + 2]!;
        const list = axes.movedBy[this.mounts[mb]!.body]!;
        for (let t = 0; t < list.length; t++) {
          const k = list[t]!;
          // d . (u x (P - c)) = u . ((P - c) x d)
          const rx = P[o]! - c[3 * k]!;
          const ry = P[o + 1]! - c[3 * k + 1]!;
          const rz = P[o + 2]! - c[3 * k + 2]!;
          out[i * m + k] =
            out[i * m + k]! +
            u[3 * k]! * (ry * dz - rz * dy) +
            u[3 * k + 1]! * (rz * dx - rx * dz) +
            u[3 * k + 2]! * (rx * dy - ry * dx);
        }
        const along = sliding?.[pointIndex[s]!];
        if (!along) continue;
        const point = this.points[i]![pointIndex[s]!]!;
        // A moving point slides in its body with its coordinate: d . (R_body d(local)/dq).
        for (let t = 0; t < along.length; t++) {
          const k = along[t]!;
          point.localRate(this.modelCoordinates, axes.modelCoordinate[k]!, this.rate, 0);
          const q = POSE_STRIDE * mb;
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
          out[i * m + k] = out[i * m + k]! + g[0]! * dx + g[1]! * dy + g[2]! * dz;
        }
      }
    }
  }
}
