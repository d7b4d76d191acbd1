// The ragdoll (seed section 2.1: 13 rigid bodies, 12 joints) described from the Model, without Rapier: body
// frames, mass properties, initial poses, joints with their frames, axes, coordinates and limits.
// Model bodies keep their OpenSim frames (pelvis, femur, tibia, torso; the foot is the talus frame holding
// talus + calcaneus + toes, subtalar and mtp at 0). Head and arms are split off the torso (upperBody.ts); their
// frames are parallel to the torso's at the default pose, with origins at their proximal joint centres.
import { forwardKinematics } from '../kinematics/forward.ts';
import { type CompiledJoint, compileJoint } from '../kinematics/joint.ts';
import * as m3 from '../math/mat3.ts';
import { compose, IDENTITY_TRANSFORM, inverse, type Transform, transformPoint } from '../math/transform.ts';
import type { Vec3 } from '../math/vec3.ts';
import { distance, scale, sub, vec3 } from '../math/vec3.ts';
import type { Model } from '../schema.ts';
import type { LimitParams } from './limits.ts';
import { combine, expressIn, fromModelBody, type MassProps, scaleMass } from './massProps.ts';
import { ELBOW, LUMBAR, NECK, type Range, SHOULDER } from './ranges.ts';
import { splitUpperBody } from './upperBody.ts';

export type Side = 'r' | 'l';

export interface RagdollBodySpec {
  readonly name: string;
  /** Index of the parent body (-1 for the pelvis, the root). */
  readonly parent: number;
  /** Mass, centre of mass and inertia in the body frame. */
  readonly mass: MassProps;
  /** Pose of the body frame in ground at the default pose. */
  readonly pose: Transform;
  /** Model bodies carried rigidly by this body: X_thisBody_modelBody. */
  readonly modelBodies: readonly { readonly name: string; readonly offset: Transform }[];
}

/** 'ball': three rotations about signed unit axes (body-fixed sequence); 'hinge': one rotation. */
export type JointKind = 'ball' | 'hinge';

export interface PassiveSpec {
  /** N m / rad, toward 0 on every coordinate of the joint. */
  readonly stiffness: number;
  /** N m s / rad. */
  readonly damping: number;
}

export interface RagdollJointSpec {
  readonly name: string;
  readonly kind: JointKind;
  readonly parent: number;
  readonly child: number;
  /** The joint frame F in the parent body and M in the child body (they coincide at q = 0). */
  readonly parentFrame: Transform;
  readonly childFrame: Transform;
  /** Rotation axes in F (ball: 3, body-fixed sequence; hinge: 1). */
  readonly axes: readonly Vec3[];
  /** OpenSim coordinate names, one per axis. */
  readonly coordinates: readonly string[];
  readonly ranges: readonly Range[];
  /** Crossed by no muscle: passive stiffness and damping keep it from flailing. */
  readonly passive: PassiveSpec | null;
  /** Ball joints: the limit torque past the ranges (hinges use Rapier's own limits). */
  readonly limit: LimitParams | null;
  /** Knee: the model's joint, whose translation functions place M in F as the angle changes (knee.ts). */
  readonly translating: CompiledJoint | null;
}

export interface RagdollSpec {
  readonly bodies: readonly RagdollBodySpec[];
  readonly joints: readonly RagdollJointSpec[];
  /** Total mass (kg) after the preset's scaling. */
  readonly totalMass: number;
  /** The upper body split's length scale (model legs / de Leva's). */
  readonly lengthScale: number;
}

export interface SpecOptions {
  /** Total mass the bodies are scaled to (masses and inertias alike); the model's own if omitted. */
  readonly totalMass?: number;
  /**
   * Give each foot gait2392's subtalar joint: the talus becomes a body of its own between the ankle hinge
   * (tibia -> talus) and the subtalar hinge (talus -> calcaneus, gait2392's oblique axis), and the foot body is
   * the calcaneus frame holding calcaneus + toes. Off by default (the foot hangs on the ankle alone).
   */
  readonly subtalar?: boolean;
}

/** Body order of the ragdoll; index = position in RagdollSpec.bodies and in every per-body array. */
export const RAGDOLL_BODIES = [
  'pelvis',
  'femur_r',
  'tibia_r',
  'foot_r',
  'femur_l',
  'tibia_l',
  'foot_l',
  'torso',
  'head',
  'humerus_r',
  'forearm_r',
  'humerus_l',
  'forearm_l',
] as const;
export type RagdollBodyName = (typeof RAGDOLL_BODIES)[number] | 'talus_r' | 'talus_l';

/** Body order with SpecOptions.subtalar: each talus between its tibia and its foot. */
export const SUBTALAR_BODIES: readonly RagdollBodyName[] = RAGDOLL_BODIES.flatMap((b): RagdollBodyName[] =>
  b === 'tibia_r' ? [b, 'talus_r'] : b === 'tibia_l' ? [b, 'talus_l'] : [b],
);

/**
 * The ragdoll's subtalar range (gait2392's own is +-90 deg, unclamped): +-0.34906585 rad (20 deg), clamped, as
 * Rajagopal et al. 2016's model as opensim-core ships it (tests/fixtures/opensim/models/Rajagopal_2015.json).
 */
export const SUBTALAR_RANGE: Range = [-0.34906585, 0.34906585];

// Passive joints (no muscle crosses them). The head is an inverted pendulum (about 6 kg, centre of mass
// 0.12 m above the neck: m g h = 7 N m/rad), so the neck needs more than that to stay up; the arms hang and
// only need enough to settle in about a second. Chosen values, not literature: the seed's arms were passive.
const NECK_PASSIVE: PassiveSpec = { stiffness: 30, damping: 2 };
const SHOULDER_PASSIVE: PassiveSpec = { stiffness: 10, damping: 2 };
const ELBOW_PASSIVE: PassiveSpec = { stiffness: 3, damping: 0.5 };

// Limit torques of the ball joints (CoordinateLimitForce-like, limits.ts; implicit, so stiffness costs no
// stability), critically damped for each coordinate's inertia. The implicit torque is about (k x + c v) /
// (1 + h (c + h k) G) with G the two bodies' mobility, which caps the effective stiffness near 1 / (h^2 G) and
// already halves it at 1e5. Chosen from deep robustness runs (tests/system/robustness.test.ts, 100 runs a seed,
// free mode): at 1e5 a falling body drove the hip 5.2-5.7 deg past its range (2 runs in 300); at 1e6 the worst
// was 4.4 deg in 600 runs, and the strongest muscle torques overshoot by about a degree. (Both on the old box
// ground, world.ts; on the half-space the worst in 500 free runs was 2.9 deg.)
const DEG = Math.PI / 180;
export const BALL_LIMIT: LimitParams = { stiffness: 1e6, dampingRatio: 1, transition: 2 * DEG };
/**
 * Shoulders: no muscle, only the body's weight pushes them to their limits, but that weight is the torso's when
 * the body lands on an arm. 2000 N m/rad let it through by 5.5-8 deg (deep runs, free mode); with the free mode's
 * third solver substep (simulation.ts) 5e4 held it within 4.5 deg in 600 runs without the light arm squeezed
 * between the limit and the ground blowing Rapier's solve up (what the softer value had been chosen against).
 * (Measured on the old box ground, whose contact manifolds were behind some of those blow-ups: world.ts.)
 * On the half-space ground, the torso landing on a pinned arm still pushed 5e4 through by 4.42-4.66 deg (300 runs
 * each on seeds 2024 and 7); 1e6, as the other ball joints, gives 3.22-3.32 deg with no new failure in 900 runs
 * (worst separation 2.9 mm, 9.1 m/s) and leaves the fixed mode unchanged.
 */
const LIGHT_LIMIT: LimitParams = { stiffness: 1e6, dampingRatio: 1, transition: 2 * DEG };
/**
 * A ball joint's three coordinates are a body-fixed sequence, which locks at +-90 deg of the second one (the
 * first and third axes line up and their angles lose meaning). The ragdoll limits the second coordinate to
 * +-78 deg so its limits stay meaningful: gait2392's hip adduction range (+-120 deg) is cut to that (anatomical
 * hip abduction is 45 deg, AAOS), and so is shoulder abduction (arm_add), 180 deg in AAOS.
 */
const MAX_SECOND_ANGLE = 78 * DEG;
const clipSecond = (ranges: Range[]): Range[] =>
  ranges.map((r, i) => (i === 1 ? [Math.max(r[0], -MAX_SECOND_ANGLE), Math.min(r[1], MAX_SECOND_ANGLE)] : r));

const X = vec3(1, 0, 0);
const Y = vec3(0, 1, 0);
const Z = vec3(0, 0, 1);
const neg = (v: Vec3) => scale(v, -1);

export function buildRagdollSpec(model: Model, options: SpecOptions = {}): RagdollSpec {
  const byName = new Map(model.bodies.map((b) => [b.name, b]));
  const modelBody = (name: string) => {
    const b = byName.get(name);
    if (!b) throw new Error(`ragdoll: the model has no body ${name}`);
    return b;
  };
  const modelMass = model.bodies.reduce((s, b) => s + b.mass, 0);
  const massScale = (options.totalMass ?? modelMass) / modelMass;
  const poses = forwardKinematics(model, {});
  const poseOf = (name: string) => {
    const p = poses[name];
    if (!p) throw new Error(`ragdoll: no pose for ${name}`);
    return p;
  };
  const jointByChild = new Map(model.joints.map((j) => [j.child, j]));
  const coordinateIndex = new Map(model.coordinates.map((c, i) => [c.name, i]));
  const coordinate = (name: string) => {
    const c = model.coordinates[coordinateIndex.get(name) ?? -1];
    if (!c) throw new Error(`ragdoll: the model has no coordinate ${name}`);
    return c;
  };
  const compiled = (child: string) => {
    const j = jointByChild.get(child);
    if (!j) throw new Error(`ragdoll: no joint carries ${child}`);
    return compileJoint(j, (c) => coordinateIndex.get(c) ?? -1);
  };
  /** X_a_b from the default-pose ground poses. */
  const relative = (a: string, b: string) => compose(inverse(poseOf(a)), poseOf(b));
  const scaled = (m: MassProps) => scaleMass(m, massScale);

  // Upper body split, in the torso frame.
  const torsoPose = poseOf('torso');
  const inTorso = (ground: Vec3) => transformPoint(inverse(torsoPose), ground);
  const hipR = transformPoint(compose(poseOf('pelvis'), compiled('femur_r').parentOffset), vec3(0, 0, 0));
  const hipL = transformPoint(compose(poseOf('pelvis'), compiled('femur_l').parentOffset), vec3(0, 0, 0));
  const midHip = inTorso(scale({ x: hipR.x + hipL.x, y: hipR.y + hipL.y, z: hipR.z + hipL.z }, 0.5));
  const knee = poseOf('tibia_r').translation;
  const ankle = poseOf('talus_r').translation;
  const legLength = distance(hipR, knee) + distance(knee, ankle);
  const split = splitUpperBody(fromModelBody(modelBody('torso')), midHip, legLength);
  /** A new body whose frame is the torso's translated to `origin` (torso frame). */
  const offsetFromTorso = (origin: Vec3): Transform => ({ rotation: m3.IDENTITY, translation: origin });
  const moveCom = (m: MassProps, origin: Vec3): MassProps => ({ ...m, com: sub(m.com, origin) });

  const bodies: RagdollBodySpec[] = [];
  const order: readonly string[] = options.subtalar ? SUBTALAR_BODIES : RAGDOLL_BODIES;
  const bodyIndex = (name: RagdollBodyName) => order.indexOf(name);
  const addModelBody = (name: RagdollBodyName, parent: number, parts: readonly string[]) => {
    const root = parts[0]!;
    const modelBodies = parts.map((p) => ({ name: p, offset: relative(root, p) }));
    const mass = combine(modelBodies.map((mb) => expressIn(mb.offset, fromModelBody(modelBody(mb.name)))));
    bodies.push({ name, parent, mass: scaled(mass), pose: poseOf(root), modelBodies });
  };
  addModelBody('pelvis', -1, ['pelvis']);
  for (const side of ['r', 'l'] as const) {
    addModelBody(`femur_${side}`, bodyIndex('pelvis'), [`femur_${side}`]);
    addModelBody(`tibia_${side}`, bodyIndex(`femur_${side}`), [`tibia_${side}`]);
    if (options.subtalar) {
      addModelBody(`talus_${side}`, bodyIndex(`tibia_${side}`), [`talus_${side}`]);
      addModelBody(`foot_${side}`, bodyIndex(`talus_${side}`), [`calcn_${side}`, `toes_${side}`]);
    } else {
      addModelBody(`foot_${side}`, bodyIndex(`tibia_${side}`), [
        `talus_${side}`,
        `calcn_${side}`,
        `toes_${side}`,
      ]);
    }
  }
  bodies.push({
    name: 'torso',
    parent: bodyIndex('pelvis'),
    mass: scaled(split.trunk),
    pose: torsoPose,
    modelBodies: [{ name: 'torso', offset: IDENTITY_TRANSFORM }],
  });
  const addPart = (name: RagdollBodyName, parent: RagdollBodyName, origin: Vec3, mass: MassProps) => {
    bodies.push({
      name,
      parent: bodyIndex(parent),
      mass: scaled(moveCom(mass, origin)),
      pose: compose(torsoPose, offsetFromTorso(origin)),
      modelBodies: [],
    });
  };
  addPart('head', 'torso', split.neck, split.head);
  for (const side of ['r', 'l'] as const) {
    addPart(`humerus_${side}`, 'torso', split.shoulder[side], split.upperArm[side]);
    addPart(`forearm_${side}`, `humerus_${side}`, split.elbow[side], split.forearm[side]);
  }
  bodies.forEach((b, i) => {
    if (b.name !== order[i]) throw new Error(`ragdoll: body order broken at ${b.name}`);
  });

  const joints: RagdollJointSpec[] = [];
  /** A model joint: frames, axes and coordinates from its CompiledJoint (driven rotation axes only). */
  const addModelJoint = (
    name: string,
    kind: JointKind,
    child: RagdollBodyName,
    modelChild: string,
    ranges?: Readonly<Record<string, Range>>,
  ) => {
    const j = compiled(modelChild);
    const axes: Vec3[] = [];
    const coordinates: string[] = [];
    for (let i = 0; i < 3; i++) {
      const c = j.coordinates[i]!;
      if (c < 0) continue;
      axes.push(j.axes[i]!);
      coordinates.push(model.coordinates[c]!.name);
    }
    const translating = [3, 4, 5].some((i) => j.coordinates[i]! >= 0) ? j : null;
    joints.push({
      name,
      kind,
      parent: bodies[bodyIndex(child)]!.parent,
      child: bodyIndex(child),
      parentFrame: j.parentOffset,
      childFrame: j.childOffset,
      axes,
      coordinates,
      ranges: (kind === 'ball' ? clipSecond : (r: Range[]) => r)(
        coordinates.map((c) => ranges?.[c] ?? (coordinate(c).range as Range)),
      ),
      passive: null,
      limit: kind === 'ball' ? BALL_LIMIT : null,
      translating,
    });
  };
  const addNewJoint = (
    name: string,
    limit: LimitParams | null,
    kind: JointKind,
    child: RagdollBodyName,
    parentFrame: Transform,
    axes: readonly Vec3[],
    coordinates: readonly string[],
    ranges: readonly Range[],
    passive: PassiveSpec,
  ) => {
    joints.push({
      name,
      kind,
      parent: bodies[bodyIndex(child)]!.parent,
      child: bodyIndex(child),
      parentFrame,
      childFrame: IDENTITY_TRANSFORM,
      axes,
      coordinates,
      ranges: kind === 'ball' ? clipSecond([...ranges]) : ranges,
      passive,
      limit,
      translating: null,
    });
  };

  for (const side of ['r', 'l'] as const) {
    addModelJoint(`hip_${side}`, 'ball', `femur_${side}`, `femur_${side}`);
    addModelJoint(`knee_${side}`, 'hinge', `tibia_${side}`, `tibia_${side}`);
    if (options.subtalar) {
      addModelJoint(`ankle_${side}`, 'hinge', `talus_${side}`, `talus_${side}`);
      addModelJoint(`subtalar_${side}`, 'hinge', `foot_${side}`, `calcn_${side}`, {
        [`subtalar_angle_${side}`]: SUBTALAR_RANGE,
      });
    } else {
      addModelJoint(`ankle_${side}`, 'hinge', `foot_${side}`, `talus_${side}`);
    }
  }
  addModelJoint('back', 'ball', 'torso', 'torso', LUMBAR);
  addNewJoint(
    'neck',
    BALL_LIMIT,
    'ball',
    'head',
    offsetFromTorso(split.neck),
    [Z, X, Y],
    Object.keys(NECK),
    Object.values(NECK),
    NECK_PASSIVE,
  );
  for (const side of ['r', 'l'] as const) {
    // Mirrored like gait2392's hip_l: the left side's adduction and rotation axes point the other way.
    const mirror = side === 'l' ? neg : (v: Vec3) => v;
    addNewJoint(
      `shoulder_${side}`,
      LIGHT_LIMIT,
      'ball',
      `humerus_${side}`,
      offsetFromTorso(split.shoulder[side]),
      [Z, mirror(X), mirror(Y)],
      [`arm_flex_${side}`, `arm_add_${side}`, `arm_rot_${side}`],
      [SHOULDER.flex, SHOULDER.add, SHOULDER.rot],
      SHOULDER_PASSIVE,
    );
    addNewJoint(
      `elbow_${side}`,
      null,
      'hinge',
      `forearm_${side}`,
      { rotation: m3.IDENTITY, translation: sub(split.elbow[side], split.shoulder[side]) },
      [Z],
      [`elbow_flex_${side}`],
      [ELBOW],
      ELBOW_PASSIVE,
    );
  }

  return {
    bodies,
    joints,
    totalMass: bodies.reduce((s, b) => s + b.mass.mass, 0),
    lengthScale: split.lengthScale,
  };
}

/**
 * Inertia tensors of joint j's parent and child bodies about the joint centre, each in its own body frame
 * (row-major 3x3): I_com + m (|d|^2 E - d d^T), d from the joint centre to the centre of mass. The joint
 * torques' implicit form uses them, projected on the joint's current axes every step (jointState.ts).
 */
export function jointTensors(spec: RagdollSpec, j: number): { parent: Float64Array; child: Float64Array } {
  const joint = spec.joints[j]!;
  const about = (body: number, centre: Vec3) => {
    const m = spec.bodies[body]!.mass;
    const d = [m.com.x - centre.x, m.com.y - centre.y, m.com.z - centre.z];
    const d2 = d[0]! * d[0]! + d[1]! * d[1]! + d[2]! * d[2]!;
    const t = new Float64Array(9);
    for (let r = 0; r < 3; r++) {
      for (let k = 0; k < 3; k++)
        t[3 * r + k] = m.inertia[3 * r + k]! + m.mass * ((r === k ? d2 : 0) - d[r]! * d[k]!);
    }
    return t;
  };
  return {
    parent: about(joint.parent, joint.parentFrame.translation),
    child: about(joint.child, joint.childFrame.translation),
  };
}

/**
 * Body frame poses in ground for model coordinate values `q` (others at their defaults; coordinates the
 * ragdoll does not have, subtalar and mtp, stay at their defaults). Head and arms keep their place on the torso.
 */
export function posesAt(model: Model, spec: RagdollSpec, q: Readonly<Record<string, number>>): Transform[] {
  const free = new Set([...ragdollCoordinates(model, spec)]);
  const held: Record<string, number> = {};
  for (const c of model.coordinates)
    held[c.name] = free.has(c.name) ? (q[c.name] ?? c.defaultValue) : c.defaultValue;
  const poses = forwardKinematics(model, held);
  const torso = spec.bodies.find((b) => b.name === 'torso')!;
  const torsoNow = poses.torso!;
  return spec.bodies.map((b) => {
    const root = b.modelBodies[0];
    if (root) return poses[root.name]!;
    // X_ground_b = X_ground_torso(now) * X_torso_b(default)
    return compose(torsoNow, compose(inverse(torso.pose), b.pose));
  });
}

/** Every coordinate the ragdoll reports, in order: the pelvis's six, then each joint's. */
export function ragdollCoordinates(model: Model, spec: RagdollSpec): string[] {
  const pelvis = model.joints.find((j) => j.child === 'pelvis');
  if (!pelvis) throw new Error('ragdoll: no joint carries the pelvis');
  const pelvisCoordinates = pelvis.spatialTransform.flatMap((a) => a.coordinates);
  return [...pelvisCoordinates, ...spec.joints.flatMap((j) => j.coordinates)];
}
