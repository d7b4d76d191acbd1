// Any model's bodies and joints as rigid bodies and engine joints, without the engine: one body per model body
// with its own mass properties, and one joint per model joint, chosen from what the joint lets move once its
// held coordinates (locked ones, and any the caller holds) are fixed at their initial values:
// - nothing: the child is welded ('fixed'), or fixed in the world when its parent is ground or fixed itself;
// - one rotation axis driven by one coordinate: 'revolute' about that axis (a PinJoint, a CustomJoint hinge);
//   when translations follow the same coordinate (gait2392's and gait2354's knees), its anchors move to the
//   motion's instantaneous centre every step (ragdoll/knee.ts explains why; `movingAnchors` generalises it to
//   any axis and function);
// - several rotation axes (and any translations) all driven by one coordinate, as Rajagopal 2016's walker knee
//   turns about three axes and slides along three by functions of knee_angle: 'screw', a revolute joint about
//   the motion's instantaneous screw axis (screwFrames: the axis of w = dR/dq, through the point whose velocity
//   is along it), both frames put back on that axis at the current coordinate every step. The motion along the
//   axis (the screw's pitch, w.v / |w|^2: 1.72 mm/rad on the walker knee at 0, falling to
//   0.16 at 2.4 rad) is not a velocity
//   the revolute allows: each step's new frames ask the engine for it as a position correction, so it lags one
//   step, as the axis's own turning does;
// - one translation axis driven by one coordinate: 'prismatic' (a SliderJoint);
// - three rotation axes driven by three coordinates, no translation: 'spherical' (BallJoint, a CustomJoint hip);
// - two rotation axes driven by two coordinates, no translation: 'universal' (UniversalJoint, a hip with one of
//   its coordinates locked): an engine joint free to turn about two axes of its frame and locked about the third,
//   whose frames are put back every step on the two axes at their current angles (universalFrames), so the
//   locked axis is the one normal to both (where the true joint allows no turn) at every step;
// - one rotation axis and two translation axes normal to it, each driven by a coordinate of its own (a PlanarJoint,
//   the pelvis of OpenSim's 2D models): 'planar', an engine joint free along x and y of its frame and about z
//   (the rotation axis), locked in the rest; its frames are fixed (the plane and the axis do not move in F);
// - three rotation axes and two translation axes, each driven by a coordinate of its own (a pelvis CustomJoint
//   with its third translation left without a coordinate, as Moco's running model's): 'ballInPlane', an engine
//   joint free to turn and to move in the plane of the two translation axes (in F), locked along its normal;
// - one rotation axis and three translation axes, each driven by a coordinate of its own (gait2392-era patellae
//   free to slide and turn on the femur): 'floatingHinge', an engine joint free along every translation and
//   about z (the rotation axis), locked about x and y;
// - a root whose six axes are driven by six coordinates (FreeJoint, a pelvis CustomJoint): no joint at all;
// - a joint whose coordinates all follow CoordinateCouplerConstraints (Rajagopal's patellofemoral joints, whose
//   knee_angle_beta follows knee_angle; OpenSim 4.6 CoordinateCouplerConstraint.cpp: q_dep = scale f(q_indep)):
//   no joint either, its child a follower (`follows`), welded children of a follower too. A Rapier joint holds
//   its own two bodies only: a motor driving the patella's joint to f(knee angle) would push on the femur and the
//   patella and never on the knee, so the quadriceps pulling on the patella would not extend the knee. Instead
//   a follower is posed kinematically from its coordinates each step (modelSimulation.ts), its mass folded into
//   its host (the nearest ancestor that is no follower) at the initial pose, and every force on it (muscles,
//   its weight) goes where OpenSim's constraint carries it: on the host as a rigid part of it, and on its own
//   coordinate as a generalized force, which the coupler passes to the independent coordinate times
//   scale f'(q_indep) (the constraint's reaction on a body without inertia of its own). What that leaves out is
//   the follower's inertia in its motion relative to its host (Rajagopal's patella: 0.07 kg moving some
//   centimetres on the femur). A joint whose coupled coordinates follow its own free ones (a knee's translations
//   as coordinates tied to its angle) is joined as the joint written out with them (ownCouplersFolded); one
//   mixing free coordinates with couplers of another joint's, a free joint on a follower and a held (locked)
//   dependent coordinate are refused by name;
// - a weld (no free coordinate) on a moving body with nothing moving of itself below it (leg6dof9musc's calcaneus
//   and toes on its talus, Rajagopal's hands): no joint either, the child a welded body (`welded`), carried
//   by its host as a follower is (its mass folded there, its pose and velocity its host's rigid motion, every
//   force on it carried there), so no engine constraint holds a light body to a heavy one (the impulses of a
//   contact on leg6dof9musc's 0.19 kg toes shook their weld apart). A weld with a moving body below it stays an
//   engine joint ('fixed'): that body's own joint hangs from it.
// Each engine joint has a frame on either body whose x axis is the joint's free axis and which coincide at the
// joint's zero angle, so the engine's angle about x (its limits too) is theta = f(q) of the model's function.
// Coordinates are read back from the body poses (coordinates.ts), never from the engine's joints.

import type { ScalarFunction } from '../function/scalarFunction.ts';
import { solveTree } from '../kinematics/forward.ts';
import type { CompiledJoint } from '../kinematics/joint.ts';
import { jointRatesInto, jointTransform, jointTransformInto } from '../kinematics/joint.ts';
import { POSE_STRIDE, VELOCITY_STRIDE } from '../kinematics/layout.ts';
import { type KinematicTree, kinematicTree } from '../kinematics/tree.ts';
import type { Mat3 } from '../math/mat3.ts';
import * as m3 from '../math/mat3.ts';
import { quatToMatrix } from '../math/quat.ts';
import { compose, IDENTITY_TRANSFORM, inverse, type Transform } from '../math/transform.ts';
import type { Vec3 } from '../math/vec3.ts';
import { add, cross, normalize, scale, vec3 } from '../math/vec3.ts';
import { combine, expressIn, fromModelBody, type MassProps } from '../ragdoll/massProps.ts';
import type { AnyModel } from '../schema.ts';
import { MASS_FLOOR } from './engineInertia.ts';
import { type CompiledLoop, compileLoops } from './loops.ts';
import { startingCoordinates } from './startingCoordinates.ts';

/**
 * A model the Rapier construction cannot join (a joint moving on its own below a coupler's follower, a body
 * constraint on a follower, a joint of axes no engine joint reproduces): the model itself is sound, and can be
 * simulated in its own coordinates (src/sim/reducedSimulation.ts).
 */
export class ConstructionError extends Error {
  override name = 'ConstructionError';
}

export type MultibodyJointKind =
  | 'fixed'
  | 'revolute'
  | 'prismatic'
  | 'spherical'
  | 'universal'
  | 'screw'
  | 'planar'
  | 'ballInPlane'
  | 'floatingHinge';

export interface MultibodyBody {
  readonly name: string;
  /** Index of the parent body in `bodies` (-1: ground). */
  readonly parent: number;
  /** The engine body's mass properties: the body's own, and on a host those of its followers (`folded`). */
  readonly mass: MassProps;
  /** Pose of the body frame in ground at the initial coordinates. */
  readonly pose: Transform;
  /** Welded to ground (directly or through other fixed bodies): not simulated. */
  readonly fixed: boolean;
  /**
   * The coupler (index into tree.couplers) whose dependent coordinate poses this body (its joint's coordinates
   * all follow couplers, or it is welded to a body that does), or -1. A follower is no free engine body: its
   * pose is set from its coordinates every step and its mass is folded into its host's.
   */
  readonly follows: number;
  /**
   * Welded to a moving body with nothing moving of itself below it, or where the weld joins a body without mass
   * (on either side): no free engine body, its mass folded into its host's, its pose and velocity its host's
   * rigid motion (BodyIO's carried bodies).
   */
  readonly welded: boolean;
  /**
   * The body (index) whose engine body carries this one: itself, or a follower's or welded body's nearest
   * ancestor that is neither (-1: ground).
   */
  readonly host: number;
  /** A host's share of the followers and welded bodies folded into `mass` (in its frame, at the initial pose), or null. */
  readonly folded: MassProps | null;
  /**
   * kg: the mass floor of a moving engine body with no mass of its own that carries bodies with mass (massFloor;
   * at its origin, included in `mass`; its weight is taken back each step), 0 otherwise.
   */
  readonly floor: number;
}

export interface MultibodyJoint {
  readonly name: string;
  readonly kind: MultibodyJointKind;
  /** Body indices (-1: ground). */
  readonly parent: number;
  readonly child: number;
  /**
   * The body whose engine body the joint hangs from: `parent`, or the host carrying a welded parent (-1: ground).
   */
  readonly engineParent: number;
  /** The parent's frame in engineParent's (a welded parent's on its host), or null where the two are one. */
  readonly parentInHost: Transform | null;
  /** The joint frames in the parent and the child body; they coincide at theta = 0 (x: the free axis). */
  readonly frame1: Transform;
  readonly frame2: Transform;
  /**
   * Revolute and prismatic: the coordinate (tree index) and the axis index (0..5) it drives; screw: its
   * coordinate, and axis -1.
   */
  readonly coordinate: number;
  readonly axis: number;
  /** Universal: the second free rotation axis's index (the first is `axis`); -1 otherwise. */
  readonly axis2: number;
  /**
   * Revolute and prismatic: theta's range when the coordinate is clamped ([f(lo), f(hi)] in order), or null;
   * screw: the coordinate's own range when clamped (the engine's limits follow it: screwLimits).
   */
  readonly limits: readonly [number, number] | null;
  /** Revolute whose translations follow its coordinate: anchors move with it (movingAnchors). */
  readonly moving: boolean;
  /** The model joint (tree.joints[treeJoint]). */
  readonly treeJoint: number;
  /**
   * The joint's motion as the engine follows it: tree.joints[treeJoint], or where some of its coordinates follow
   * couplers of its own free ones, that joint with those axes' functions composed with their couplers
   * (ownCouplersFolded).
   */
  readonly motion: CompiledJoint;
}

/**
 * A body constraint's engine joint (PointConstraint: spherical, WeldConstraint: fixed, PointOnLineConstraint:
 * line, frame2's origin kept on frame1's x axis, every turn free; ConstantDistanceConstraint: distance, the two
 * points kept `distance` apart: its engine frames aimed along the line between them every step, distanceFrames);
 * it may close a loop.
 */
export interface MultibodyLoop {
  readonly name: string;
  readonly kind: 'spherical' | 'fixed' | 'line' | 'distance';
  /** Body indices (-1: ground, which a fixed body stands for, its frame then in ground). */
  readonly body1: number;
  readonly body2: number;
  /** The constraint's frames in the two bodies (a point's: its location). */
  readonly frame1: Transform;
  readonly frame2: Transform;
  /** A distance's length (m); 0 for the others. */
  readonly distance: number;
}

export interface MultibodyDescription {
  readonly tree: KinematicTree;
  /** Model bodies in tree order (tree.bodies without ground). */
  readonly bodies: readonly MultibodyBody[];
  /** Engine joints (joints to fixed bodies and free roots have none). */
  readonly joints: readonly MultibodyJoint[];
  /** The body constraints' engine joints. */
  readonly loops: readonly MultibodyLoop[];
  /** Initial coordinates (tree order): defaults, overridden by options.initial. */
  readonly initial: Float64Array;
  /** Per coordinate: held at its initial value (locked in the file, or by options.hold). */
  readonly held: Uint8Array;
  /** Per tree joint: the engine joint made for it (index into joints), or -1. */
  readonly engineJoint: Int32Array;
}

export interface DescriptionOptions {
  /** Coordinates to hold at their initial values besides those the file locks. */
  readonly hold?: readonly string[];
  /** Initial coordinate values by name (defaults for the rest). */
  readonly initial?: Readonly<Record<string, number>>;
  /**
   * Limit clamped coordinates to their ranges (default true). OpenSim 4.6's forward dynamics does not: measured,
   * the tug of war's block (block_tz clamped to +-0.3 m), muscles off, launched at 10 m/s from 0.25 m, is at
   * 0.35 m after 10 ms and 0.75 m after 50 ms; false simulates it so.
   */
  readonly limitClamped?: boolean;
}

/** The joint kinds the construction makes, for messages. */
const SUPPORTED =
  'supported: no free coordinate (weld), one rotation axis (pin, hinge), rotations and translations of one ' +
  'coordinate (screw), one translation axis (slider), two or ' +
  'three rotation axes of as many coordinates (universal, ball), one rotation and two translations normal to it ' +
  'of three coordinates (planar), three rotations and two translations of five coordinates (ball in a plane), ' +
  'one rotation and three translations of four coordinates (floating hinge), ' +
  'six axes of six coordinates at the root (free)';

export function describeMultibody(model: AnyModel, options: DescriptionOptions = {}): MultibodyDescription {
  const tree = kinematicTree(model);
  const surface = tree.joints.find((j) => j.surface !== null);
  if (surface !== undefined) {
    const type = model.joints.find((j) => j.name === surface.name)!.type;
    throw new ConstructionError(
      `joint ${surface.name}: a ${type} slides its child on an ellipsoid as it turns, a motion no engine joint makes`,
    );
  }
  const { held, initial } = startingCoordinates(model, tree, {
    hold: options.hold,
    initial: options.initial,
  });
  const couplerOf = (c: number) => tree.couplers.find((x) => x.dependent === c)!;
  const poses = solveTree(tree, initial).bodies;
  const byName = new Map(model.bodies.map((b) => [b.name, b]));
  const fixed = new Uint8Array(tree.bodies.length);
  fixed[0] = 1;
  const bodies: MultibodyBody[] = [];
  const joints: MultibodyJoint[] = [];
  const engineJoint = new Int32Array(tree.joints.length).fill(-1);
  // Bodies in tree order (index b + 1 in the tree); their joints come parent first, so walk the joints.
  const pending: (MultibodyBody | undefined)[] = new Array(tree.bodies.length - 1);
  // Per tree body: the coupler its pose follows (its joint's coordinates all dependent, or welded to such a
  // body), or -1; and the body whose engine body carries it (itself, or a follower's nearest other ancestor).
  const follows = new Int32Array(tree.bodies.length).fill(-1);
  const host = Int32Array.from(tree.bodies, (_, b) => b);
  // Per tree body: a body below it moves of itself (its joint has a free coordinate no coupler drives).
  const movingBelow = new Uint8Array(tree.bodies.length);
  for (let k = tree.joints.length - 1; k >= 0; k--) {
    const j = tree.joints[k]!;
    const child = tree.bodyIndex.get(j.child)!;
    const own = freeAxes(j, held).coordinates.some((c) => !tree.dependent[c]);
    if (own || movingBelow[child]) movingBelow[tree.bodyIndex.get(j.parent)!] = 1;
  }
  const welded = new Uint8Array(tree.bodies.length);
  // Per tree body: the mass on its engine body so far (its own and what is folded there), parents first.
  const engineMass = new Float64Array(tree.bodies.length);
  tree.joints.forEach((j, k) => {
    const child = tree.bodyIndex.get(j.child)!;
    const parent = tree.bodyIndex.get(j.parent)!;
    const listed = freeAxes(tree.joints[k]!, held);
    const body = byName.get(j.child)!;
    const mixed = listed.coordinates.filter((c) => tree.dependent[c]);
    let motion = tree.joints[k]!;
    if (mixed.length > 0 && mixed.length < listed.coordinates.length) {
      const own = listed.coordinates.filter((c) => !tree.dependent[c]);
      const folded = ownCouplersFolded(tree, motion, own);
      if (folded === null) {
        const outside = mixed.find((c) => !own.includes(rootIndependent(tree, c)))!;
        throw new ConstructionError(
          `joint ${j.name}: ${tree.coordinates[outside]} follows CoordinateCouplerConstraint ` +
            `${couplerOf(outside).name} of ${tree.coordinates[rootIndependent(tree, outside)]}, a coordinate of ` +
            `another joint, while ${tree.coordinates[own[0]!]} moves on its own in this one (a joint is simulated ` +
            'following its couplers, free, or with couplers of its own free coordinates only)',
        );
      }
      motion = folded;
    }
    const free = freeAxes(motion, held);
    const dependent = free.coordinates.filter((c) => tree.dependent[c]);
    if (dependent.length > 0) follows[child] = tree.couplers.indexOf(couplerOf(dependent[0]!));
    else if (free.coordinates.length === 0 && follows[parent]! >= 0) follows[child] = follows[parent]!;
    else if (follows[parent]! >= 0) {
      throw new ConstructionError(
        `joint ${j.name}: its parent ${j.parent} follows CoordinateCouplerConstraint ` +
          `${tree.couplers[follows[parent]!]!.name}, and a joint moving on its own on such a body is not simulated`,
      );
    }
    const isFixed = free.coordinates.length === 0 && fixed[parent] === 1;
    if (isFixed) fixed[child] = 1;
    // A weld is folded into its parent's engine body where nothing below it moves of itself, and where it joins
    // a body without mass to a moving one (the push-up model's massless clavicles between the thorax and the
    // moving shoulders; Neck3dof's vertebrae welded below their massless auxiliary ball joints): an engine weld
    // would join an engine body of no mass, which Rapier's dynamic bodies cannot be, and the fold is exact.
    const weld = !isFixed && free.coordinates.length === 0 && follows[child]! < 0;
    if (weld && (movingBelow[child] === 0 || !(body.mass > 0) || !(engineMass[host[parent]!]! > 0)))
      welded[child] = 1;
    if (follows[child]! >= 0 || welded[child]) host[child] = host[parent]!;
    engineMass[host[child]!] = engineMass[host[child]!]! + Math.max(0, body.mass);
    pending[child - 1] = {
      name: j.child,
      parent: parent - 1,
      mass: fromModelBody(body),
      pose: poses[child]!,
      fixed: isFixed,
      follows: follows[child]!,
      welded: welded[child] === 1,
      host: host[child]! - 1,
      folded: null,
      floor: 0,
    };
    if (isFixed || follows[child]! >= 0 || welded[child]) return;
    const made = engineJointFor(
      motion,
      k,
      parent - 1,
      child - 1,
      free,
      held,
      initial,
      model,
      options.limitClamped ?? true,
    );
    if (made === null) return;
    engineJoint[k] = joints.length;
    const parentInHost = welded[parent] ? compose(inverse(poses[host[parent]!]!), poses[parent]!) : null;
    joints.push({ ...made, engineParent: host[parent]! - 1, parentInHost });
  });
  // A follower's or welded body's mass rides on its host's engine body, folded there at the initial pose (a
  // follower's motion relative to the host is the coupler's: modelSimulation.ts); a fixed host needs none.
  const folds = new Map<number, MassProps[]>();
  for (const b of pending) {
    if (!carried(b!) || b!.host < 0 || pending[b!.host]!.fixed || b!.mass.mass <= 0) continue;
    const inHost = compose(inverse(pending[b!.host]!.pose), b!.pose);
    folds.set(b!.host, [...(folds.get(b!.host) ?? []), expressIn(inHost, b!.mass)]);
  }
  pending.forEach((b, i) => {
    const parts = folds.get(i);
    if (parts === undefined) {
      bodies.push(b!);
      return;
    }
    const folded = combine(parts);
    bodies.push({ ...b!, mass: combine([b!.mass, folded]), folded });
  });
  floorMasses(tree, bodies);
  const loops = compileLoops(tree, model.bodyConstraints ?? []);
  return { tree, bodies, joints, loops: loops.map((l) => engineLoop(l, bodies)), initial, held, engineJoint };
}

/**
 * Gives every moving engine body without mass (its own and folded: WalkerModel's Pelvis_massless between its two
 * sliders) a mass floor, MASS_FLOOR of the mass of the engine bodies below it (engineInertia.ts), at its origin
 * (its moments then the inertia floor's); Simbody takes such a body as it is wherever the bodies it carries keep
 * its mass matrix regular. A moving body with no mass on it or anywhere below keeps the matrix singular: it is
 * refused, as OpenSim 4.6 refuses a massless body at the end of a moving joint (Model::finalizeConnections) and
 * fails on one whose bodies below have no mass either (BothLegs' massless bodies, constraintTest_ikOnly's load
 * cells: realizeAcceleration's "Matrix is singular so can't be inverted"). A massless body on a joint whose
 * motion its children do not feel (a ball joint with one child on a ball joint at the same centre) keeps the
 * matrix singular too; its floor is then what moves it (not detected).
 */
function floorMasses(tree: KinematicTree, bodies: MultibodyBody[]): void {
  const below = new Float64Array(bodies.length);
  for (let b = bodies.length - 1; b >= 0; b--) {
    const d = bodies[b]!;
    if (d.parent < 0) continue;
    const own = d.fixed || carried(d) ? 0 : Math.max(0, d.mass.mass);
    below[d.parent] = below[d.parent]! + below[b]! + own;
  }
  bodies.forEach((d, b) => {
    if (d.fixed || carried(d) || d.mass.mass > 0) return;
    const joint = tree.joints.find((j) => j.child === d.name)!;
    if (!(below[b]! > 0)) {
      const why = bodies.some((c) => c.parent === b) ? 'no body below it has any' : 'it carries no body';
      throw new Error(
        `body ${d.name} has no mass and moves (joint ${joint.name}), and ${why}: its mass matrix is singular ` +
          '(OpenSim 4.6 refuses such a body too: "massless but not internal and not welded to a massful body" ' +
          'when it builds the model, or "Matrix is singular so can\'t be inverted" at realizeAcceleration)',
      );
    }
    const floor = MASS_FLOOR * below[b]!;
    bodies[b] = {
      ...d,
      mass: { mass: floor, com: vec3(0, 0, 0), inertia: [0, 0, 0, 0, 0, 0, 0, 0, 0] },
      floor,
    };
  });
}

/** Whether a body is carried by another's engine body (a coupler's follower or a welded body). */
export function carried(b: MultibodyBody): boolean {
  return b.follows >= 0 || b.welded;
}

/**
 * A body constraint as an engine joint between the two bodies' engine bodies (a follower's is refused; a welded
 * body's frame goes on its host, which carries it rigidly).
 */
function engineLoop(l: CompiledLoop, bodies: readonly MultibodyBody[]): MultibodyLoop {
  const onHost = (b: number, frame: Transform): [number, Transform] => {
    const d = bodies[b - 1];
    if (d === undefined || !d.welded) return [b, frame];
    const h = bodies[d.host]!;
    return [d.host + 1, compose(compose(inverse(h.pose), d.pose), frame)];
  };
  const [body1, frame1] = onHost(l.body1, l.frame1);
  const [body2, frame2] = onHost(l.body2, l.frame2);
  const moves = [body1, body2].map((b) => {
    const d = bodies[b - 1];
    if (d !== undefined && d.follows >= 0) {
      throw new ConstructionError(
        `${l.type} '${l.name}': body ${d.name} follows a CoordinateCouplerConstraint (a kinematic body), ` +
          'so the constraint cannot act on it',
      );
    }
    return d !== undefined && !d.fixed;
  });
  if (!moves[0] && !moves[1])
    throw new Error(`${l.type} '${l.name}': neither of its bodies moves, so it holds nothing`);
  return {
    name: l.name,
    kind: LOOP_KIND[l.kind],
    body1: body1 - 1,
    body2: body2 - 1,
    frame1,
    frame2,
    distance: l.distance,
  };
}

/**
 * A distance loop's engine frames at the bodies' poses and velocities (POSE_STRIDE and VELOCITY_STRIDE each,
 * ground for -1) for a step of dt: the engine holds frame2's origin on frame1's y-z plane (only the translation
 * along frame1's x locked), so frame1 is put on body1 at its point moved `distance` along the line between the
 * two points, x along that line, and frame2 at body2's point in the same orientation: the locked translation is
 * then the points' distance along the line less `distance` (Simbody's Rod to first order). Frame1 turns with
 * body1 over the step while the line turns as the points move, so the line is taken where the step will end (the
 * points moved on by their velocities, body1 turned on by its own): aimed along the line at the step's start, a
 * rod four-bar swinging down from rest was 0.015 rad off OpenSim after 0.1 s and 0.46 after 0.4 s, aimed at its
 * end 0.001 and 0.16 (half way 0.009 and 0.35; the same motion at 0.1 ms steps 0.04 off at 0.4 s). The frames
 * are aimed again each step. Null where the two points coincide (no line to aim along).
 */
export function distanceFrames(
  loop: MultibodyLoop,
  poses: Float64Array,
  velocities: Float64Array,
  dt: number,
): { frame1: Transform; frame2: Transform } | null {
  const rotation = (b: number): Mat3 => {
    if (b < 0) return m3.IDENTITY;
    const r = new Float64Array(9);
    quatToMatrix(poses, POSE_STRIDE * b + 3, r, 0);
    return [r[0]!, r[1]!, r[2]!, r[3]!, r[4]!, r[5]!, r[6]!, r[7]!, r[8]!];
  };
  const at = (array: Float64Array, stride: number, b: number, o: number): Vec3 =>
    b < 0
      ? vec3(0, 0, 0)
      : vec3(array[stride * b + o]!, array[stride * b + o + 1]!, array[stride * b + o + 2]!);
  const r1 = rotation(loop.body1);
  const r2 = rotation(loop.body2);
  const a = loop.frame1.translation;
  const b = loop.frame2.translation;
  // The points from their bodies' origins (in ground) and their velocities, v_o + w x r.
  const p1 = m3.apply(r1, a);
  const p2 = m3.apply(r2, b);
  const o1 = at(poses, POSE_STRIDE, loop.body1, 0);
  const o2 = at(poses, POSE_STRIDE, loop.body2, 0);
  const v1 = add(
    at(velocities, VELOCITY_STRIDE, loop.body1, 0),
    cross(at(velocities, VELOCITY_STRIDE, loop.body1, 3), p1),
  );
  const v2 = add(
    at(velocities, VELOCITY_STRIDE, loop.body2, 0),
    cross(at(velocities, VELOCITY_STRIDE, loop.body2, 3), p2),
  );
  const d = vec3(p2.x + o2.x - p1.x - o1.x, p2.y + o2.y - p1.y - o1.y, p2.z + o2.z - p1.z - o1.z);
  const size = Math.sqrt(d.x * d.x + d.y * d.y + d.z * d.z);
  if (!(size > 1e-12)) return null;
  const v = vec3(v2.x - v1.x, v2.y - v1.y, v2.z - v1.z);
  // The line and body1's turn at the step's end, predicted from the velocities at its start.
  const end = vec3(d.x + dt * v.x, d.y + dt * v.y, d.z + dt * v.z);
  const line = scale(end, 1 / Math.sqrt(end.x * end.x + end.y * end.y + end.z * end.z));
  const w1 = at(velocities, VELOCITY_STRIDE, loop.body1, 3);
  const turn = Math.sqrt(w1.x * w1.x + w1.y * w1.y + w1.z * w1.z);
  const r1End = turn > 0 ? m3.multiply(m3.fromAxisAngle(scale(w1, 1 / turn), turn * dt), r1) : r1;
  const u = m3.apply(m3.transpose(r1End), line);
  const x = loop.distance;
  const inBody1 = m3.alignX(u);
  return {
    frame1: { rotation: inBody1, translation: vec3(a.x + x * u.x, a.y + x * u.y, a.z + x * u.z) },
    frame2: { rotation: m3.multiply(m3.multiply(m3.transpose(r2), r1), inBody1), translation: b },
  };
}

/** The engine joint of each body constraint's kind. */
const LOOP_KIND = { point: 'spherical', weld: 'fixed', pointOnLine: 'line', distance: 'distance' } as const;

interface FreeAxes {
  /** The joint's free coordinates (tree indices), in axis order of first use. */
  readonly coordinates: readonly number[];
  /** Axis indices 0..5 driven by a free coordinate. */
  readonly rotations: readonly number[];
  readonly translations: readonly number[];
}

/** The coordinate a coupled coordinate follows in the end (through couplers of couplers); itself if none. */
function rootIndependent(tree: KinematicTree, c: number): number {
  for (let k = 0; k < tree.couplers.length && tree.dependent[c]; k++)
    c = tree.couplers.find((x) => x.dependent === c)!.independent;
  return c;
}

/**
 * A joint some of whose coordinates follow CoordinateCouplerConstraints of its own free coordinates (a knee
 * written as knee_angle with tib_tx and tib_ty coupled to it, as opensim-core's PathOnConstrainedBody test
 * model writes it): the same motion with each such axis a function of the free coordinate, f(s g(q)) for the
 * axis's f and the coupler's q_dep = s g(q_indep) (OpenSim 4.6 CoordinateCouplerConstraint.cpp), chained
 * through couplers of couplers. The constraint leaves the joint that one coordinate's motion, so the engine
 * joins it as the written-out joint (gait2392's knee); the model's own joint keeps its coordinates for the
 * kinematics. Null where a coupler's independent coordinate is not one of `own`.
 */
function ownCouplersFolded(
  tree: KinematicTree,
  j: CompiledJoint,
  own: readonly number[],
): CompiledJoint | null {
  const functions = [...j.functions];
  const coordinates = [...j.coordinates];
  for (let i = 0; i < 6; i++) {
    let c = coordinates[i]!;
    if (c < 0 || !tree.dependent[c]) continue;
    let f = functions[i]!;
    while (tree.dependent[c]) {
      const coupler = tree.couplers.find((x) => x.dependent === c)!;
      f = composed(f, coupler.scale, coupler.function);
      c = coupler.independent;
    }
    if (!own.includes(c)) return null;
    functions[i] = f;
    coordinates[i] = c;
  }
  return { ...j, functions, coordinates };
}

/** x -> outer(s inner(x)), its derivative by the chain rule. */
function composed(outer: ScalarFunction, s: number, inner: ScalarFunction): ScalarFunction {
  return {
    value: (x) => outer.value(s * inner.value(x)),
    derivative: (x) => outer.derivative(s * inner.value(x)) * s * inner.derivative(x),
  };
}

function freeAxes(j: CompiledJoint, held: Uint8Array): FreeAxes {
  const coordinates: number[] = [];
  const rotations: number[] = [];
  const translations: number[] = [];
  j.coordinates.forEach((c, i) => {
    if (c < 0 || held[c]) return;
    if (!coordinates.includes(c)) coordinates.push(c);
    (i < 3 ? rotations : translations).push(i);
  });
  return { coordinates, rotations, translations };
}

/** The value of axis i at q (0 for a constant axis of nothing). */
function axisValue(j: CompiledJoint, i: number, q: ArrayLike<number>): number {
  const c = j.coordinates[i]!;
  return j.functions[i]!.value(c < 0 ? 0 : q[c]!);
}

/** The product of the rotations of axes from..to-1 at q. */
function rotations(j: CompiledJoint, from: number, to: number, q: ArrayLike<number>): Mat3 {
  let r: Mat3 = m3.IDENTITY;
  for (let i = from; i < to; i++) r = m3.multiply(r, m3.fromAxisAngle(j.axes[i]!, axisValue(j, i, q)));
  return r;
}

/** The joint's translation p_FM at q (in F). */
function jointTranslation(j: CompiledJoint, q: ArrayLike<number>): Vec3 {
  let p = vec3(0, 0, 0);
  for (let i = 3; i < 6; i++) {
    const v = axisValue(j, i, q);
    p = vec3(p.x + v * j.axes[i]!.x, p.y + v * j.axes[i]!.y, p.z + v * j.axes[i]!.z);
  }
  return p;
}

function engineJointFor(
  j: CompiledJoint,
  k: number,
  parent: number,
  child: number,
  free: FreeAxes,
  held: Uint8Array,
  q: Float64Array,
  model: AnyModel,
  limitClamped: boolean,
): MultibodyJoint | null {
  const nFree = free.coordinates.length;
  const base = {
    name: j.name,
    parent,
    child,
    treeJoint: k,
    motion: j,
    engineParent: parent,
    parentInHost: null,
  };
  const translation = (qq: ArrayLike<number>) => jointTranslation(j, qq);
  if (nFree === 0) {
    return {
      ...base,
      kind: 'fixed',
      frame1: compose(j.parentOffset, jointTransform(j, q)),
      frame2: j.childOffset,
      coordinate: -1,
      axis: -1,
      axis2: -1,
      limits: null,
      moving: false,
    };
  }
  if (parent < 0 && nFree === 6 && free.rotations.length === 3 && free.translations.length === 3) return null;
  const limitsOf = (c: number, axis: number): readonly [number, number] | null => {
    const coordinate = model.coordinates[c]!;
    if (!coordinate.clamped || !limitClamped) return null;
    const f = j.functions[axis]!;
    const a = f.value(coordinate.range[0]);
    const b = f.value(coordinate.range[1]);
    return [Math.min(a, b), Math.max(a, b)];
  };
  if (nFree === 1 && free.rotations.length === 1) {
    const axis = free.rotations[0]!;
    const c = free.coordinates[0]!;
    const before = rotations(j, 0, axis, q);
    const after = rotations(j, axis + 1, 3, q);
    const align = m3.alignX(j.axes[axis]!);
    const moving = free.translations.length > 0;
    const frame1 = compose(j.parentOffset, {
      rotation: m3.multiply(before, align),
      translation: translation(q),
    });
    const frame2 = compose(j.childOffset, {
      rotation: m3.multiply(m3.transpose(after), align),
      translation: vec3(0, 0, 0),
    });
    return {
      ...base,
      kind: 'revolute',
      frame1,
      frame2,
      coordinate: c,
      axis,
      axis2: -1,
      limits: limitsOf(c, axis),
      moving,
    };
  }
  if (nFree === 1 && free.rotations.length > 1) {
    const c = free.coordinates[0]!;
    const coordinate = model.coordinates[c]!;
    const made: MultibodyJoint = {
      ...base,
      kind: 'screw',
      frame1: IDENTITY_TRANSFORM,
      frame2: IDENTITY_TRANSFORM,
      coordinate: c,
      axis: -1,
      axis2: -1,
      limits: coordinate.clamped && limitClamped ? [coordinate.range[0], coordinate.range[1]] : null,
      moving: false,
    };
    const frames = screwFrames(j, made, q);
    if (frames === null) {
      throw new Error(
        `joint ${j.name}: it does not turn at ${coordinate.name} = ${q[c]} (its rotations' rates are all 0 ` +
          'there), so it has no screw axis to join it about',
      );
    }
    return { ...made, frame1: frames.frame1, frame2: frames.frame2 };
  }
  if (nFree === 1 && free.rotations.length === 0 && free.translations.length === 1) {
    const axis = free.translations[0]!;
    const c = free.coordinates[0]!;
    // The translation at theta = 0: the free axis's value taken out.
    const p = translation(q);
    const v = axisValue(j, axis, q);
    const p0 = vec3(p.x - v * j.axes[axis]!.x, p.y - v * j.axes[axis]!.y, p.z - v * j.axes[axis]!.z);
    const rc = rotations(j, 0, 3, q);
    const align = m3.alignX(j.axes[axis]!);
    const frame1 = compose(j.parentOffset, { rotation: align, translation: p0 });
    const frame2 = compose(j.childOffset, {
      rotation: m3.multiply(m3.transpose(rc), align),
      translation: vec3(0, 0, 0),
    });
    return {
      ...base,
      axis2: -1,
      kind: 'prismatic',
      frame1,
      frame2,
      coordinate: c,
      axis,
      limits: limitsOf(c, axis),
      moving: false,
    };
  }
  if (nFree === 3 && free.rotations.length === 3 && free.translations.length === 0) {
    return {
      ...base,
      kind: 'spherical',
      frame1: compose(j.parentOffset, { rotation: m3.IDENTITY, translation: translation(q) }),
      frame2: j.childOffset,
      coordinate: -1,
      axis: -1,
      axis2: -1,
      limits: null,
      moving: false,
    };
  }
  if (nFree === 2 && free.rotations.length === 2 && free.translations.length === 0) {
    const made: MultibodyJoint = {
      ...base,
      kind: 'universal',
      frame1: IDENTITY_TRANSFORM,
      frame2: IDENTITY_TRANSFORM,
      coordinate: -1,
      axis: free.rotations[0]!,
      axis2: free.rotations[1]!,
      limits: null,
      moving: false,
    };
    const frames = universalFrames(j, made, q);
    return { ...made, frame1: frames.frame1, frame2: frames.frame2 };
  }
  if (nFree === 3 && free.rotations.length === 1 && free.translations.length === 2) {
    const made = planarJoint(j, free, q);
    if (made !== null)
      return { ...base, ...made, coordinate: -1, axis: -1, axis2: -1, limits: null, moving: false };
  }
  if (nFree === 4 && free.rotations.length === 1 && free.translations.length === 3) {
    const made = floatingHinge(j, free, q);
    if (made !== null)
      return { ...base, ...made, coordinate: -1, axis: -1, axis2: -1, limits: null, moving: false };
  }
  if (nFree === 5 && free.rotations.length === 3 && free.translations.length === 2) {
    const made = ballInPlane(j, free, q);
    if (made !== null)
      return { ...base, ...made, coordinate: -1, axis: -1, axis2: -1, limits: null, moving: false };
  }
  const names = free.coordinates.map((c) => model.coordinates[c]!.name).join(', ');
  throw new ConstructionError(
    `joint ${j.name}: its free coordinates (${names}) move ${free.rotations.length} rotation and ` +
      `${free.translations.length} translation axes, which the Rapier construction cannot join (${SUPPORTED}); ` +
      `held: ${[...held].filter((h) => h).length} coordinates`,
  );
}

/** rad: how far from normal to the rotation axis a planar joint's translation axes may be (their cosine). */
const PLANAR_TOLERANCE = 1e-9;

/**
 * A planar joint's engine frames at q, or null when its two translation axes are not normal to its rotation axis
 * (then the motion is no plane's). frame1: on the parent at the joint's translation with the free axes' part
 * taken out, x along the first translation axis, z along the rotation axis (both in F, where the held rotations
 * before it put it); frame2: the same orientation in the child, at its joint frame's origin. The engine leaves
 * x, y and the turn about z free, so frame2's origin moves in frame1's x-y plane and its z stays frame1's.
 */
function planarJoint(
  j: CompiledJoint,
  free: FreeAxes,
  q: ArrayLike<number>,
): { kind: 'planar'; frame1: Transform; frame2: Transform } | null {
  const axis = free.rotations[0]!;
  const r = normalize(m3.apply(rotations(j, 0, axis, q), j.axes[axis]!));
  const [t1, t2] = free.translations.map((i) => normalize(j.axes[i]!)) as [Vec3, Vec3];
  const dot = (a: Vec3, b: Vec3) => a.x * b.x + a.y * b.y + a.z * b.z;
  if (Math.abs(dot(r, t1)) > PLANAR_TOLERANCE || Math.abs(dot(r, t2)) > PLANAR_TOLERANCE) return null;
  const y = cross(r, t1);
  return { kind: 'planar', ...planeFrames(j, free, q, [t1.x, y.x, r.x, t1.y, y.y, r.y, t1.z, y.z, r.z]) };
}

/**
 * The frames of a joint whose origin moves in the plane of its two translation axes (planar, ballInPlane), for
 * the plane's axes `inF` in F (x the first translation axis, z the plane's normal): frame1 on the parent at the
 * joint's translation with the free axes' part taken out, frame2 the same orientation in the child at its joint
 * frame's origin.
 */
function planeFrames(
  j: CompiledJoint,
  free: FreeAxes,
  q: ArrayLike<number>,
  inF: Mat3,
): { frame1: Transform; frame2: Transform } {
  let p0 = jointTranslation(j, q);
  for (const i of free.translations) p0 = vec3(...minusAxis(p0, j, i, q));
  const frame1 = compose(j.parentOffset, { rotation: inF, translation: p0 });
  const turned = jointTransform(j, q).rotation;
  const frame2 = compose(j.childOffset, {
    rotation: m3.multiply(m3.transpose(turned), inF),
    translation: vec3(0, 0, 0),
  });
  return { frame1, frame2 };
}

/**
 * A ball-in-a-plane joint's engine frames at q (planeFrames: x along the first translation axis, z along their
 * normal, in F, where a CustomJoint's translations are whatever its rotations), or null when its two translation
 * axes are parallel. The engine leaves every turn and x, y free, so frame2's origin moves in frame1's x-y plane.
 */
function ballInPlane(
  j: CompiledJoint,
  free: FreeAxes,
  q: ArrayLike<number>,
): { kind: 'ballInPlane'; frame1: Transform; frame2: Transform } | null {
  const [t1, t2] = free.translations.map((i) => normalize(j.axes[i]!)) as [Vec3, Vec3];
  const n = cross(t1, t2);
  if (Math.sqrt(n.x * n.x + n.y * n.y + n.z * n.z) < PLANAR_TOLERANCE) return null;
  const z = normalize(n);
  const y = cross(z, t1);
  return {
    kind: 'ballInPlane',
    ...planeFrames(j, free, q, [t1.x, y.x, z.x, t1.y, y.y, z.y, t1.z, y.z, z.z]),
  };
}

/**
 * A floating hinge's engine frames at q (planeFrames: z along the rotation axis in F, x normal to it), or null when
 * its three translation axes do not span space (then its origin cannot reach every point). The engine leaves the
 * turn about z and every translation free; its frames are fixed, as a planar joint's.
 */
function floatingHinge(
  j: CompiledJoint,
  free: FreeAxes,
  q: ArrayLike<number>,
): { kind: 'floatingHinge'; frame1: Transform; frame2: Transform } | null {
  const [t1, t2, t3] = free.translations.map((i) => normalize(j.axes[i]!)) as [Vec3, Vec3, Vec3];
  const n = cross(t1, t2);
  if (Math.abs(n.x * t3.x + n.y * t3.y + n.z * t3.z) < PLANAR_TOLERANCE) return null;
  const axis = free.rotations[0]!;
  const z = normalize(m3.apply(rotations(j, 0, axis, q), j.axes[axis]!));
  // Any direction normal to z: the unit axis least along it, its part along z taken out.
  const e =
    Math.abs(z.x) <= Math.abs(z.y) && Math.abs(z.x) <= Math.abs(z.z)
      ? vec3(1, 0, 0)
      : Math.abs(z.y) <= Math.abs(z.z)
        ? vec3(0, 1, 0)
        : vec3(0, 0, 1);
  const along = e.x * z.x + e.y * z.y + e.z * z.z;
  const x = normalize(vec3(e.x - along * z.x, e.y - along * z.y, e.z - along * z.z));
  const y = cross(z, x);
  return { kind: 'floatingHinge', ...planeFrames(j, free, q, [x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z]) };
}

/** p less translation axis i's part at q. */
function minusAxis(p: Vec3, j: CompiledJoint, i: number, q: ArrayLike<number>): [number, number, number] {
  const v = axisValue(j, i, q);
  return [p.x - v * j.axes[i]!.x, p.y - v * j.axes[i]!.y, p.z - v * j.axes[i]!.z];
}

/**
 * A universal joint's engine frames at q: x along its first free axis, z normal to both free axes at their current
 * angles (the direction the joint cannot turn about), at the joint centre; frame1 in the parent body, frame2 the
 * same frame in the child body (so the two coincide at q). Throws when the two axes line up.
 */
export function universalFrames(
  j: CompiledJoint,
  joint: MultibodyJoint,
  q: ArrayLike<number>,
): { frame1: Transform; frame2: Transform } {
  const u = m3.apply(rotations(j, 0, joint.axis, q), j.axes[joint.axis]!);
  const w = m3.apply(rotations(j, 0, joint.axis2, q), j.axes[joint.axis2]!);
  const n = cross(u, w);
  const size = Math.sqrt(n.x * n.x + n.y * n.y + n.z * n.z);
  if (size < 1e-9)
    throw new Error(`joint ${j.name}: its two rotation axes line up (a universal joint has none)`);
  const z = scale(n, 1 / size);
  const x = normalize(u);
  const y = cross(z, x);
  const inF: Mat3 = [x.x, y.x, z.x, x.y, y.y, z.y, x.z, y.z, z.z];
  const frame1 = compose(j.parentOffset, { rotation: inF, translation: jointTranslation(j, q) });
  const turned = jointTransform(j, q).rotation;
  const frame2 = compose(j.childOffset, {
    rotation: m3.multiply(m3.transpose(turned), inF),
    translation: vec3(0, 0, 0),
  });
  return { frame1, frame2 };
}

/** A screw joint's engine frames at q, its rotation rate |w| (rad per unit q) and its pitch (m per rad). */
export interface ScrewFrames {
  readonly frame1: Transform;
  readonly frame2: Transform;
  readonly rate: number;
  readonly pitch: number;
}

/** screwFramesInto's layout: frame1 and frame2 (rotation row-major, then translation), rate and pitch. */
export const SCREW_FRAME1 = 0;
export const SCREW_FRAME2 = 12;
export const SCREW_RATE = 24;
export const SCREW_PITCH = 25;
export const SCREW_SIZE = 26;

/** screwFramesInto's joint rates and transform (jointRatesInto, jointTransformInto), then its frames' parts. */
const screwScratch = new Float64Array(18 + 4 * 12);
const S_IN_F = 18;
const S_INV = 30;
const S_INNER = 42;
const S_OFFSET = 54;

/**
 * A screw joint's engine frames at q: x along the instantaneous rotation axis w (M's angular velocity in F per
 * unit rate of the joint's coordinate), the origin on that axis where it passes nearest M's origin,
 * r = (w x v) / |w|^2 from it (v: M origin's velocity per unit rate; a point there moves along w only, by the
 * pitch w.v / |w|^2); frame1 in the parent body, frame2 the same frame in the child body, so the two coincide
 * at q and the engine's angle from there is |w| dq. Null where the joint stops turning (w = 0): no axis.
 */
export function screwFrames(
  j: CompiledJoint,
  joint: MultibodyJoint,
  q: ArrayLike<number>,
): ScrewFrames | null {
  const x = new Float64Array(SCREW_SIZE);
  if (!screwFramesInto(j, joint, q, x)) return null;
  const frame = (o: number): Transform => ({
    rotation: [x[o]!, x[o + 1]!, x[o + 2]!, x[o + 3]!, x[o + 4]!, x[o + 5]!, x[o + 6]!, x[o + 7]!, x[o + 8]!],
    translation: vec3(x[o + 9]!, x[o + 10]!, x[o + 11]!),
  });
  return {
    frame1: frame(SCREW_FRAME1),
    frame2: frame(SCREW_FRAME2),
    rate: x[SCREW_RATE]!,
    pitch: x[SCREW_PITCH]!,
  };
}

/**
 * screwFrames into out (SCREW_SIZE numbers at SCREW_FRAME1 ...), without objects: the operations of
 * alignX, compose and inverse (transform.ts) in their order. False, and out untouched, where the joint stops
 * turning. The model simulation reframes its screw joints with it every step.
 */
export function screwFramesInto(
  j: CompiledJoint,
  joint: MultibodyJoint,
  q: ArrayLike<number>,
  out: Float64Array,
): boolean {
  const x = screwScratch;
  jointRatesInto(j, q, joint.coordinate, x, 0);
  const wx = x[0]!;
  const wy = x[1]!;
  const wz = x[2]!;
  const vx = x[3]!;
  const vy = x[4]!;
  const vz = x[5]!;
  const w2 = wx * wx + wy * wy + wz * wz;
  if (!(w2 > 1e-18)) return false;
  // r = scale(cross(w, v), 1 / w2).
  const k = 1 / w2;
  const rx = (wy * vz - wz * vy) * k;
  const ry = (wz * vx - wx * vz) * k;
  const rz = (wx * vy - wy * vx) * k;
  // at = jointTransform: rotation x[6..14], translation x[15..17].
  jointTransformInto(j, q, x, 6);
  // inF = { rotation: alignX(w), translation: at.translation + r }.
  alignXInto(wx, wy, wz, x, S_IN_F);
  x[S_IN_F + 9] = x[15]! + rx;
  x[S_IN_F + 10] = x[16]! + ry;
  x[S_IN_F + 11] = x[17]! + rz;
  // frame1 = compose(parentOffset, inF).
  offsetInto(j.parentOffset, x, S_OFFSET);
  composeInto(x, S_OFFSET, x, S_IN_F, out, SCREW_FRAME1);
  // inverse(at): rt = transpose, t = scale(apply(rt, at.translation), -1).
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) x[S_INV + 3 * r + c] = x[6 + 3 * c + r]!;
  const tx = x[15]!;
  const ty = x[16]!;
  const tz = x[17]!;
  for (let r = 0; r < 3; r++) {
    const o = S_INV + 3 * r;
    x[S_INV + 9 + r] = (x[o]! * tx + x[o + 1]! * ty + x[o + 2]! * tz) * -1;
  }
  // frame2 = compose(childOffset, compose(inverse(at), inF)).
  composeInto(x, S_INV, x, S_IN_F, x, S_INNER);
  offsetInto(j.childOffset, x, S_OFFSET);
  composeInto(x, S_OFFSET, x, S_INNER, out, SCREW_FRAME2);
  out[SCREW_RATE] = Math.sqrt(w2);
  out[SCREW_PITCH] = (wx * vx + wy * vy + wz * vz) / w2;
  return true;
}

/** A Transform's rotation and translation into out[o..o+11]. */
function offsetInto(t: Transform, out: Float64Array, o: number): void {
  for (let i = 0; i < 9; i++) out[o + i] = t.rotation[i]!;
  out[o + 9] = t.translation.x;
  out[o + 10] = t.translation.y;
  out[o + 11] = t.translation.z;
}

/** compose(a, b) of transforms at a[ao..ao+11] and b[bo..bo+11] into out[o..o+11] (out apart from both). */
function composeInto(
  a: Float64Array,
  ao: number,
  b: Float64Array,
  bo: number,
  out: Float64Array,
  o: number,
): void {
  m3.multiplyInto(a, ao, b, bo, out, o);
  // add(m3.apply(a.rotation, b.translation), a.translation).
  const bx = b[bo + 9]!;
  const by = b[bo + 10]!;
  const bz = b[bo + 11]!;
  for (let r = 0; r < 3; r++) {
    const k = ao + 3 * r;
    out[o + 9 + r] = a[k]! * bx + a[k + 1]! * by + a[k + 2]! * bz + a[ao + 9 + r]!;
  }
}

/** alignX((ux, uy, uz)) into out[o..o+8]: the same operations. */
function alignXInto(ux: number, uy: number, uz: number, out: Float64Array, o: number): void {
  // normalize(u): scale(u, 1 / norm(u)).
  const n = Math.sqrt(ux * ux + uy * uy + uz * uz);
  if (!(n > 0)) throw new Error('cannot normalize a zero-length vector');
  const s = 1 / n;
  const xx = ux * s;
  const xy = uy * s;
  const xz = uz * s;
  const ax = Math.abs(xx);
  const ay = Math.abs(xy);
  const az = Math.abs(xz);
  const px = ax <= ay && ax <= az ? 1 : 0;
  const py = px === 1 ? 0 : ay <= az ? 1 : 0;
  const pz = px === 1 || py === 1 ? 0 : 1;
  // y = normalize(cross(pick, x)), z = cross(x, y).
  const cx = py * xz - pz * xy;
  const cy = pz * xx - px * xz;
  const cz = px * xy - py * xx;
  const cn = Math.sqrt(cx * cx + cy * cy + cz * cz);
  if (!(cn > 0)) throw new Error('cannot normalize a zero-length vector');
  const t = 1 / cn;
  const yx = cx * t;
  const yy = cy * t;
  const yz = cz * t;
  out[o] = xx;
  out[o + 1] = yx;
  out[o + 2] = xy * yz - xz * yy;
  out[o + 3] = xy;
  out[o + 4] = yy;
  out[o + 5] = xz * yx - xx * yz;
  out[o + 6] = xz;
  out[o + 7] = yz;
  out[o + 8] = xx * yy - xy * yx;
}

/**
 * A screw joint's engine limits at q, where its frames coincide: its clamped range [lo, hi] as engine angles
 * from there, (lo - q) |w| and (hi - q) |w| (to first order in the distance to the bound), or null.
 */
export function screwLimits(
  joint: MultibodyJoint,
  q: number,
  rate: number,
): readonly [number, number] | null {
  if (joint.limits === null) return null;
  return [(joint.limits[0] - q) * rate, (joint.limits[1] - q) * rate];
}

/**
 * A moving revolute's anchors at coordinate value q (tree order, the joint's own coordinate at q[c]): the
 * instantaneous centre of the joint's motion, r = (w x p'(q)) / theta'(q) from M's origin (w the rotation
 * axis in F, p the translation), as a point in the parent body (out[0..2]) and in the child body (out[3..5]).
 */
export function movingAnchors(joint: MultibodyJoint, q: ArrayLike<number>, out: Float64Array): void {
  const j = joint.motion;
  const c = joint.coordinate;
  const axis = joint.axis;
  const before = rotations(j, 0, axis, q);
  const w = m3.apply(before, j.axes[axis]!);
  let px = 0;
  let py = 0;
  let pz = 0;
  let dx = 0;
  let dy = 0;
  let dz = 0;
  for (let i = 3; i < 6; i++) {
    const f = j.functions[i]!;
    const a = j.axes[i]!;
    const x = j.coordinates[i]! < 0 ? 0 : q[j.coordinates[i]!]!;
    const v = f.value(x);
    px += v * a.x;
    py += v * a.y;
    pz += v * a.z;
    if (j.coordinates[i] === c) {
      const d = f.derivative(x);
      dx += d * a.x;
      dy += d * a.y;
      dz += d * a.z;
    }
  }
  const rate = j.functions[axis]!.derivative(q[c]!);
  const r = scale(cross(w, vec3(dx, dy, dz)), 1 / rate);
  const centre = vec3(px + r.x, py + r.y, pz + r.z);
  const inParent = transformPoint3(j.parentOffset, centre);
  // The same point in M: X_FM^-1 (p + r) = B^T R(u, -theta) A^T r.
  const theta = j.functions[axis]!.value(q[c]!);
  const after = rotations(j, axis + 1, 3, q);
  const local = m3.apply(m3.transpose(before), r);
  const unturned = m3.apply(m3.fromAxisAngle(j.axes[axis]!, -theta), local);
  const inM = m3.apply(m3.transpose(after), unturned);
  const inChild = transformPoint3(j.childOffset, inM);
  out[0] = inParent.x;
  out[1] = inParent.y;
  out[2] = inParent.z;
  out[3] = inChild.x;
  out[4] = inChild.y;
  out[5] = inChild.z;
}

function transformPoint3(t: Transform, p: Vec3): Vec3 {
  const r = m3.apply(t.rotation, p);
  return vec3(r.x + t.translation.x, r.y + t.translation.y, r.z + t.translation.z);
}
