// A muscle's path in ground, its MTU length, moment arms and lengthening speed, for given coordinates: the
// readable API the tests, tools and CLI use (the physics step uses compilePaths instead). A path with wraps is
// wrapped by src/model/path/wrap/'s WrappedPath: its length is the wrapped length, and its moment arms the
// generalized forces of its unit-tension point forces (tangent points included), as OpenSim's MomentArmSolver
// takes them.
import { type BodyPoses, solveTree, type TreePoses } from '../kinematics/forward.ts';
import { coordinateMotions, pointRate } from '../kinematics/jacobian.ts';
import { POSE_STRIDE } from '../kinematics/layout.ts';
import { coordinateVector, couplingVector, kinematicTree } from '../kinematics/tree.ts';
import { type Transform, transformVector } from '../math/transform.ts';
import type { Vec3 } from '../math/vec3.ts';
import { add, vec3 } from '../math/vec3.ts';
import { compileLoops, constrainedCouplingVector } from '../multibody/loops.ts';
import type { AnyModel, AnyMuscle } from '../schema.ts';
import { coordinatesCrossing, momentArmCoordinates } from './crossing.ts';
import { type MusclePoints, musclePoints } from './musclePoints.ts';
import { place } from './placement.ts';
import { polyline } from './polyline.ts';
import { segment } from './segment.ts';
import type { WrappedPath } from './wrap/wrappedPath.ts';

export type Coordinates = Readonly<Record<string, number>>;

export interface PointInGround {
  readonly name: string;
  readonly body: string;
  readonly location: Vec3;
}

/** The active points in ground, in path order, with every active point's tree body index. */
interface ActivePath {
  readonly indices: number[];
  readonly locations: Float64Array;
}

/** The active points in ground (with `all`, every point, active or not, as WrappedPath takes them). */
function activePath(
  mp: MusclePoints,
  poseOf: (point: number) => Transform,
  q: Float64Array,
  all = false,
): ActivePath {
  const indices: number[] = [];
  mp.points.forEach((p, i) => {
    if (all || p.isActive(q)) indices.push(i);
  });
  const locations = new Float64Array(3 * indices.length);
  const local = new Float64Array(3);
  // One body's pose in place()'s layout: its rotation matrix, and its origin where a pose array has it.
  const rotation = new Float64Array(9);
  const pose = new Float64Array(POSE_STRIDE);
  indices.forEach((i, k) => {
    mp.points[i]!.local(q, local, 0);
    const { rotation: r, translation: t } = poseOf(i);
    rotation.set(r);
    pose[0] = t.x;
    pose[1] = t.y;
    pose[2] = t.z;
    const p = place(rotation, pose, 0, local[0]!, local[1]!, local[2]!);
    locations[3 * k] = p.px;
    locations[3 * k + 1] = p.py;
    locations[3 * k + 2] = p.pz;
  });
  return { indices, locations };
}

function treeActivePath(mp: MusclePoints, poses: TreePoses, q: Float64Array): ActivePath {
  return activePath(mp, (i) => poses.bodies[mp.bodies[i]!]!, q);
}

/** The muscle's active path points in ground, given every body's pose (e.g. from forwardKinematics). */
export function musclePath(
  model: AnyModel,
  muscle: string | AnyMuscle,
  poses: BodyPoses,
  q: Coordinates,
): PointInGround[] {
  const tree = kinematicTree(model);
  const mp = musclePoints(model, muscle);
  const path = activePath(
    mp,
    (i) => {
      const pose = poses[mp.points[i]!.body];
      if (!pose) throw new Error(`no pose for body ${mp.points[i]!.body}`);
      return pose;
    },
    coordinateVector(tree, q),
  );
  return path.indices.map((i, k) => ({
    name: mp.points[i]!.name,
    body: mp.points[i]!.body,
    location: vec3(path.locations[3 * k]!, path.locations[3 * k + 1]!, path.locations[3 * k + 2]!),
  }));
}

/**
 * The path geometry of every muscle at one set of coordinates: forward kinematics is solved once and shared
 * by every query (the CLI asks for all 92 muscles per pose).
 */
export interface PoseGeometry {
  /** Musculotendon length: the length of the active path (m). */
  length(muscle: string | AnyMuscle): number;
  /**
   * dL/dq for each named coordinate, analytically: the sum over segments of the segment's unit vector dotted
   * with the difference of its end points' velocities per unit coordinate rate (joint motion plus, for
   * moving points, the spline derivative). Conditional points only switch, so they add no term. For a wrapped
   * path: minus the generalized force of its unit-tension point forces, as OpenSim's moment arm takes it.
   */
  lengthGradient(muscle: string | AnyMuscle, coordinates: readonly string[]): Record<string, number>;
  /**
   * Moment arms (m) as OpenSim's GeometryPath::computeMomentArm gives them (MomentArmSolver: the generalized
   * force of a unit tension along the coordinate's speed and the speeds the couplers tie to it): -dL/dq about
   * every independent coordinate crossing the muscle (or coupled to one that does), in model coordinate order,
   * a coupled coordinate's share included; about a Ball's or Free's rotation, per unit angular velocity.
   */
  momentArms(muscle: string | AnyMuscle): Record<string, number>;
  /**
   * dL/dt = sum_j dL/dq_j * qdot_j (m/s); missing speeds are zero. For a wrapped path dL/dq_j is minus its
   * generalized force per unit tension (see momentArms), which is not always the derivative of its length.
   */
  lengtheningSpeed(muscle: string | AnyMuscle, qdot: Coordinates): number;
}

export function geometryAt(model: AnyModel, q: Coordinates): PoseGeometry {
  const tree = kinematicTree(model);
  const qv = coordinateVector(tree, q);
  const poses = solveTree(tree, qv);
  // With body constraints, OpenSim projects the unit speed onto them too (constrainedCouplingVector).
  const loops = model.bodyConstraints?.length ? compileLoops(tree, model.bodyConstraints) : null;
  const locked = Uint8Array.from(model.coordinates, (c) => (c.locked ? 1 : 0));
  const local = new Float64Array(3);
  /** Every body's pose as WrappedPath reads it (12 per tree body: rotation row-major, origin), made on first use. */
  let wrapPoses: Float64Array | null = null;
  /** Per wrapped muscle, wrapped once at this pose: OpenSim wraps a path once per realized position. */
  const wrappedAt = new Map<string, WrappedPath>();

  function wrap(mp: MusclePoints): WrappedPath | null {
    const wp = mp.wrapped;
    if (!wp) return null;
    if (wrappedAt.get(mp.muscle.name) === wp) return wp;
    if (!wrapPoses) {
      wrapPoses = new Float64Array(12 * tree.bodies.length);
      poses.bodies.forEach((b, i) => {
        wrapPoses!.set(b.rotation, 12 * i);
        wrapPoses![12 * i + 9] = b.translation.x;
        wrapPoses![12 * i + 10] = b.translation.y;
        wrapPoses![12 * i + 11] = b.translation.z;
      });
    }
    const all = activePath(mp, (i) => poses.bodies[mp.bodies[i]!]!, qv, true);
    wp.compute(
      all.locations,
      mp.points.map((p) => p.isActive(qv)),
      wrapPoses,
    );
    wp.forces();
    wrappedAt.set(mp.muscle.name, wp);
    return wp;
  }

  /** dL/du_c of a wrapped path: minus the generalized force of its unit-tension point forces. */
  function wrappedGradient(
    mp: MusclePoints,
    wp: WrappedPath,
    cs: readonly number[],
    perSpeed: boolean,
  ): number[] {
    return cs.map((c) => {
      const motions = coordinateMotions(tree, poses, qv, c, perSpeed);
      let g = 0;
      for (let k = 0; k < wp.forceCount; k++) {
        const body = wp.forceBody[k]!;
        const at = vec3(wp.forcePoint[3 * k]!, wp.forcePoint[3 * k + 1]!, wp.forcePoint[3 * k + 2]!);
        let v = pointRate(tree, motions, body, at);
        const e = wp.forceEntry[k]!;
        if (e >= 0 && mp.points[e]!.moves) {
          mp.points[e]!.localRate(qv, c, local, 0);
          v = add(v, transformVector(poses.bodies[body]!, vec3(local[0]!, local[1]!, local[2]!)));
        }
        g +=
          v.x * wp.forceVector[3 * k]! + v.y * wp.forceVector[3 * k + 1]! + v.z * wp.forceVector[3 * k + 2]!;
      }
      return -g;
    });
  }

  /** dL/dq_c (or per unit speed of c) for each coordinate index. */
  function gradient(muscle: string | AnyMuscle, cs: readonly number[], perSpeed: boolean): number[] {
    const mp = musclePoints(model, muscle);
    const wp = wrap(mp);
    if (wp) return wrappedGradient(mp, wp, cs, perSpeed);
    const path = treeActivePath(mp, poses, qv);
    const n = path.indices.length;
    const p = path.locations;
    return cs.map((c) => {
      const motions = coordinateMotions(tree, poses, qv, c, perSpeed);
      const rates = path.indices.map((i, k) => {
        const body = mp.bodies[i]!;
        const at = vec3(p[3 * k]!, p[3 * k + 1]!, p[3 * k + 2]!);
        mp.points[i]!.localRate(qv, c, local, 0);
        const own = transformVector(poses.bodies[body]!, vec3(local[0]!, local[1]!, local[2]!));
        return add(pointRate(tree, motions, body, at), own);
      });
      let dL = 0;
      for (let k = 0; k + 1 < n; k++) {
        const o = 3 * k;
        const len = segment(p[o]!, p[o + 1]!, p[o + 2]!, p[o + 3]!, p[o + 4]!, p[o + 5]!).length;
        if (!(len > 0)) continue;
        // d|b - a|/dq = (b - a) . (rate of b - rate of a) / |b - a|
        const dx = p[o + 3]! - p[o]!;
        const dy = p[o + 4]! - p[o + 1]!;
        const dz = p[o + 5]! - p[o + 2]!;
        const a = rates[k]!;
        const b = rates[k + 1]!;
        dL += (dx * (b.x - a.x) + dy * (b.y - a.y) + dz * (b.z - a.z)) / len;
      }
      return dL;
    });
  }

  function indexOf(name: string): number {
    const c = tree.coordinateIndex.get(name);
    if (c === undefined) throw new Error(`unknown coordinate ${name}`);
    return c;
  }

  function lengthGradient(
    muscle: string | AnyMuscle,
    coordinates: readonly string[],
  ): Record<string, number> {
    const g = gradient(muscle, coordinates.map(indexOf), false);
    return Object.fromEntries(coordinates.map((name, i) => [name, g[i]!]));
  }

  return {
    length(muscle) {
      const mp = musclePoints(model, muscle);
      const wp = wrap(mp);
      if (wp) return wp.length;
      const path = treeActivePath(mp, poses, qv);
      return polyline(path.locations, 0, path.indices.length, null);
    },
    lengthGradient,
    momentArms(muscle) {
      const crossing = coordinatesCrossing(model, muscle).map(indexOf);
      const g = gradient(muscle, crossing, true);
      const at = new Map(crossing.map((c, i) => [c, g[i]!]));
      const arm = (coupling: Float64Array) => {
        let r = 0;
        coupling.forEach((k, c) => {
          if (k !== 0) r -= k * (at.get(c) ?? 0);
        });
        return r;
      };
      if (loops) {
        // A body constraint couples coordinates beyond the muscle to those crossing it; one it holds still has no
        // moment arm (OpenSim's would be round-off over round-off), and one free to satisfy the constraints is
        // no independent coordinate (OpenSim's Coordinate::isDependent).
        const out: [string, number][] = [];
        tree.coordinates.forEach((name, c) => {
          if (tree.dependent[c] || model.coordinates[c]!.freeToSatisfyConstraints) return;
          const coupling = constrainedCouplingVector(tree, loops, locked, qv, c);
          if (coupling === null || !crossing.some((k) => coupling[k] !== 0)) return;
          out.push([name, arm(coupling)]);
        });
        return Object.fromEntries(out);
      }
      return Object.fromEntries(
        momentArmCoordinates(model, muscle).map((name) => [
          name,
          arm(couplingVector(tree, qv, indexOf(name))),
        ]),
      );
    },
    lengtheningSpeed(muscle, qdot) {
      const moving = Object.keys(qdot).filter((c) => qdot[c] !== 0);
      const gradient = lengthGradient(muscle, moving);
      return moving.reduce((sum, c) => sum + gradient[c]! * qdot[c]!, 0);
    },
  };
}

/** Musculotendon length: the length of the active path (m). */
export function mtuLength(model: AnyModel, muscle: string | AnyMuscle, q: Coordinates): number {
  return geometryAt(model, q).length(muscle);
}

/** dL/dq for each named coordinate (see PoseGeometry.lengthGradient). */
export function lengthGradient(
  model: AnyModel,
  muscle: string | AnyMuscle,
  q: Coordinates,
  coordinates: readonly string[],
): Record<string, number> {
  return geometryAt(model, q).lengthGradient(muscle, coordinates);
}

/** Moment arm r = -dL/dq (m) about every coordinate crossing the muscle. */
export function momentArms(
  model: AnyModel,
  muscle: string | AnyMuscle,
  q: Coordinates,
): Record<string, number> {
  return geometryAt(model, q).momentArms(muscle);
}

/** Lengthening speed dL/dt = sum_j dL/dq_j * qdot_j (m/s); missing speeds are zero. */
export function lengtheningSpeed(
  model: AnyModel,
  muscle: string | AnyMuscle,
  q: Coordinates,
  qdot: Coordinates,
): number {
  return geometryAt(model, q).lengtheningSpeed(muscle, qdot);
}
