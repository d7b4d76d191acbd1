// The ragdoll as a Rapier world: one dynamic body per ragdoll body (the pelvis fixed in the 'fixed' mode),
// impulse joints (spherical for the ball joints, revolute with Rapier's own limits for the hinges, a fixed
// joint for a locked lumbar), contact shapes, and a ground plane in the 'free' mode.
import type RAPIER from '@dimforge/rapier3d-compat';
import { acos, cos, sin } from '../model/math/libm.ts';
import * as m3 from '../model/math/mat3.ts';
import { fromMat3, type Quat } from '../model/math/quat.ts';
import type { Transform } from '../model/math/transform.ts';
import type { Vec3 } from '../model/math/vec3.ts';
import { add, norm, scale, sub } from '../model/math/vec3.ts';
import {
  type BodyColliders,
  type ColliderShape,
  type ContactGroup,
  ragdollColliders,
} from '../model/ragdoll/colliders.ts';
import { checkKneeJoint, kneeAnchors } from '../model/ragdoll/knee.ts';
import { principal } from '../model/ragdoll/massProps.ts';
import type { RagdollJointSpec, RagdollSpec } from '../model/ragdoll/spec.ts';

type Rapier = typeof RAPIER;
/** A vector in WASM memory, as Rapier's raw API takes it. */
export type RawVector = ReturnType<Rapier['VectorOps']['intoRaw']>;

export type PelvisMode = 'fixed' | 'free';

export interface WorldOptions {
  readonly mode: PelvisMode;
  /** Magnitude of gravity (m/s^2), pointing down -y as in the model. */
  readonly gravity: number;
  readonly dt: number;
  /** Hold the lumbar joint at 0 with a fixed joint (as the OpenSim reference runs lock it). */
  readonly lockLumbar: boolean;
  /** Rapier solver iterations (substeps) per step. */
  readonly solverIterations: number;
  /** Rapier PGS iterations inside each solver iteration. */
  readonly pgsIterations: number;
  /** Initial body poses (spec order); the spec's default pose if omitted. */
  readonly poses?: readonly Transform[];
}

/** Contact filter bits (Rapier InteractionGroups: membership << 16 | filter). */
const GROUND_BIT = 1;
const LEG_R_BIT = 2;
const LEG_L_BIT = 4;
const UPPER_BIT = 8;
const groups = (member: number, filter: number) => (member << 16) | filter;
const GROUP_OF: Record<ContactGroup, number> = {
  // Legs touch the ground and each other; neighbouring bodies of one leg never touch (same group, not in filter).
  leg_r: groups(LEG_R_BIT, GROUND_BIT | LEG_L_BIT),
  leg_l: groups(LEG_L_BIT, GROUND_BIT | LEG_R_BIT),
  upper: groups(UPPER_BIT, GROUND_BIT),
};
const GROUND_GROUPS = groups(GROUND_BIT, LEG_R_BIT | LEG_L_BIT | UPPER_BIT);
/** Shoe sole on a floor (no literature: a grippy contact, so standing is up to the muscles, not sliding). */
export const FOOT_FRICTION = 1.0;

export interface RagdollWorld {
  readonly world: RAPIER.World;
  readonly bodies: readonly RAPIER.RigidBody[];
  readonly joints: readonly RAPIER.ImpulseJoint[];
  /** Height of the ground plane (free mode), NaN in the fixed mode. */
  readonly groundY: number;
  /** The ground plane's collider (free mode), null in the fixed mode. */
  readonly ground: RAPIER.Collider | null;
  /** Every collider of the ragdoll with its body's index (spec order). */
  readonly colliders: readonly { readonly collider: RAPIER.Collider; readonly body: number }[];
  /** Advances the world by one time step (what world.step() does, without its per-step overhead: stepper). */
  readonly step: () => void;
  /**
   * A WASM vector this world owns, for callers of Rapier's raw API to write into (set x, y, z) instead of
   * allocating one per call as the public setters do. Valid until free().
   */
  readonly scratch: RawVector;
  /** Releases the world and the WASM vectors it owns. */
  readonly free: () => void;
}

export function buildWorld(R: Rapier, spec: RagdollSpec, options: WorldOptions): RagdollWorld {
  const world = new R.World({ x: 0, y: -options.gravity, z: 0 });
  world.timestep = options.dt;
  world.numSolverIterations = options.solverIterations;
  world.numInternalPgsIterations = options.pgsIterations;

  const bodies = spec.bodies.map((b, i) => {
    const fixed = i === 0 && options.mode === 'fixed';
    const pose = options.poses?.[i] ?? b.pose;
    const q = fromMat3(pose.rotation);
    const desc = (fixed ? R.RigidBodyDesc.fixed() : R.RigidBodyDesc.dynamic())
      .setTranslation(pose.translation.x, pose.translation.y, pose.translation.z)
      .setRotation(q)
      // Muscle-driven bodies must never sleep: a sleeping body ignores the forces applied to it.
      .setCanSleep(false);
    if (!fixed) {
      const p = principal(b.mass.inertia);
      desc.setAdditionalMassProperties(b.mass.mass, b.mass.com, p.moments, p.frame);
    }
    return world.createRigidBody(desc);
  });

  const colliders = ragdollColliders(spec);
  const created: { collider: RAPIER.Collider; body: number }[] = [];
  for (const c of colliders) {
    if (options.mode === 'fixed' && c.group === 'upper') continue;
    for (const collider of addColliders(R, world, bodies[c.body]!, c))
      created.push({ collider, body: c.body });
  }
  // Rapier derives mass properties lazily at the first step; do it now so the first step's impulses count.
  for (const b of bodies) b.recomputeMassPropertiesFromColliders();
  let groundY = Number.NaN;
  let groundCollider: RAPIER.Collider | null = null;
  if (options.mode === 'free') {
    groundY = lowestPoint(spec, colliders, options.poses);
    // A half-space, not a big box: parry's capsule-vs-cuboid manifold (the polygon clipping of a capsule lying
    // almost flat on a 200 m face, in f32) once put a contact point 99 m away on the box's edge with 5 mm of
    // made-up penetration, and its impulse spun an upper arm at 1200 rad/s (deep robustness run, free mode,
    // seed 92 run 41). Against a half-space the manifold is the shape's feature below the plane: no clipping.
    const ground = world.createRigidBody(R.RigidBodyDesc.fixed().setTranslation(0, groundY, 0));
    groundCollider = world.createCollider(
      new R.ColliderDesc(new R.HalfSpace({ x: 0, y: 1, z: 0 }))
        .setCollisionGroups(GROUND_GROUPS)
        .setSolverGroups(GROUND_GROUPS)
        .setFriction(FOOT_FRICTION),
      ground,
    );
  }

  const joints = spec.joints.map((j) => {
    const locked = options.lockLumbar && j.name === 'back';
    const data = jointData(R, j, locked);
    const joint = world.createImpulseJoint(data, bodies[j.parent]!, bodies[j.child]!, true);
    // JointData's limit fields only reach prismatic joints in this build: revolute limits go on the joint.
    if (!locked && j.kind === 'hinge') {
      (joint as RAPIER.RevoluteImpulseJoint).setLimits(j.ranges[0]![0], j.ranges[0]![1]);
    }
    return joint;
  });
  // WASM vectors this world owns: the step's gravity, and the scratch vector callers write into.
  const gravity = R.VectorOps.intoRaw(world.gravity);
  const step = stepper(world, gravity);
  const scratch = R.VectorOps.intoRaw({ x: 0, y: 0, z: 0 });
  const free = () => {
    gravity.free();
    scratch.free();
    world.free();
  };
  return { world, bodies, joints, groundY, ground: groundCollider, colliders: created, step, scratch, free };
}

/**
 * Rapier's physics pipeline step, called the way World.step() calls it, minus two costs World.step() adds
 * around it every step (profiled, bench setup: ~8 us, 4% of the step): a WASM vector allocated and freed for
 * the gravity, and the walk over every body, collider and joint handle (through JS callbacks) that wraps what
 * the engine created or removed on its own (soft-body tears). The ragdoll creates and removes nothing after
 * it is built, and its gravity never changes, so the step is the same, bit for bit (tests/sim/world.test.ts).
 */
export function stepper(world: RAPIER.World, gravity: RawVector): () => void {
  const pipeline = world.physicsPipeline.raw;
  const params = world.integrationParameters.raw;
  const islands = world.islands.raw;
  const broadPhase = world.broadPhase.raw;
  const narrowPhase = world.narrowPhase.raw;
  const bodies = world.bodies.raw;
  const colliders = world.colliders.raw;
  const softBodies = world.softBodies.raw;
  const impulseJoints = world.impulseJoints.raw;
  const multibodyJoints = world.multibodyJoints.raw;
  const ccd = world.ccdSolver.raw;
  const step = () =>
    pipeline.step(
      gravity,
      params,
      islands,
      broadPhase,
      narrowPhase,
      bodies,
      colliders,
      softBodies,
      impulseJoints,
      multibodyJoints,
      ccd,
    );
  return step;
}

/**
 * Moves an impulse joint's anchors to a[0..2] (in its first body) and a[3..5] (in its second), through the raw
 * joint set and the world's scratch WASM vector: the public setters allocate one a call.
 */
export function setJointAnchors(
  world: RAPIER.World,
  scratch: RawVector,
  handle: number,
  a: ArrayLike<number>,
): void {
  const raw = world.impulseJoints.raw;
  scratch.x = a[0]!;
  scratch.y = a[1]!;
  scratch.z = a[2]!;
  raw.jointSetAnchor1(handle, scratch);
  scratch.x = a[3]!;
  scratch.y = a[4]!;
  scratch.z = a[5]!;
  raw.jointSetAnchor2(handle, scratch);
}

function isIdentity(r: m3.Mat3): boolean {
  return r.every((v, i) => Math.abs(v - m3.IDENTITY[i]!) < 1e-12);
}

function jointData(R: Rapier, j: RagdollJointSpec, lock: boolean): RAPIER.JointData {
  // Rapier's revolute limits measure the angle from the pose where the two anchor frames coincide; the ragdoll
  // keeps that pose at q = 0 by taking F and M parallel to their bodies (true for gait2392 and the new joints).
  if (!isIdentity(j.parentFrame.rotation) || !isIdentity(j.childFrame.rotation)) {
    throw new Error(
      `ragdoll: joint ${j.name} has rotated joint frames, which the Rapier joints do not support`,
    );
  }
  let a1 = j.parentFrame.translation;
  let a2 = j.childFrame.translation;
  if (j.translating) {
    checkKneeJoint(j);
    const anchors = new Float64Array(6);
    kneeAnchors(j, 0, anchors);
    a1 = { x: anchors[0]!, y: anchors[1]!, z: anchors[2]! };
    a2 = { x: anchors[3]!, y: anchors[4]!, z: anchors[5]! };
  }
  const identity: Quat = { x: 0, y: 0, z: 0, w: 1 };
  if (lock) return R.JointData.fixed(a1, identity, a2, identity);
  if (j.kind === 'ball') return R.JointData.spherical(a1, a2);
  return R.JointData.revolute(a1, a2, j.axes[0]!);
}

const IDENTITY_Q: Quat = { x: 0, y: 0, z: 0, w: 1 };

/** The rotation taking +y onto `dir` (unit), for Rapier capsules (which lie along y). */
function yTo(dir: Vec3): Quat {
  const d = scale(dir, 1 / norm(dir));
  const dot = d.y;
  if (dot > 1 - 1e-12) return IDENTITY_Q;
  if (dot < -1 + 1e-12) return { x: 1, y: 0, z: 0, w: 0 };
  // axis = y x d
  const ax = { x: d.z, y: 0, z: -d.x };
  const n = norm(ax);
  const angle = acos(dot);
  const s = sin(angle / 2) / n;
  return { x: ax.x * s, y: ax.y * s, z: ax.z * s, w: cos(angle / 2) };
}

function shapeDesc(R: Rapier, s: ColliderShape): RAPIER.ColliderDesc {
  switch (s.kind) {
    case 'ball':
      return R.ColliderDesc.ball(s.radius).setTranslation(s.center.x, s.center.y, s.center.z);
    case 'box':
      return R.ColliderDesc.cuboid(s.halfExtents.x, s.halfExtents.y, s.halfExtents.z).setTranslation(
        s.center.x,
        s.center.y,
        s.center.z,
      );
    case 'capsule': {
      const d = sub(s.to, s.from);
      const mid = scale(add(s.from, s.to), 0.5);
      return R.ColliderDesc.capsule(norm(d) / 2, s.radius)
        .setTranslation(mid.x, mid.y, mid.z)
        .setRotation(yTo(d));
    }
  }
}

function addColliders(
  R: Rapier,
  world: RAPIER.World,
  body: RAPIER.RigidBody,
  c: BodyColliders,
): RAPIER.Collider[] {
  return c.shapes.map((s) => {
    const desc = shapeDesc(R, s)
      // Massless: the body's mass properties are the model's (setAdditionalMassProperties).
      .setDensity(0)
      .setCollisionGroups(GROUP_OF[c.group])
      .setSolverGroups(GROUP_OF[c.group])
      .setFriction(FOOT_FRICTION);
    return world.createCollider(desc, body);
  });
}

/** The lowest point of the feet at the initial pose: the ground plane goes there, so the body starts standing. */
function lowestPoint(
  spec: RagdollSpec,
  colliders: readonly BodyColliders[],
  poses: readonly Transform[] | undefined,
): number {
  let lowest = Number.POSITIVE_INFINITY;
  for (const c of colliders) {
    if (c.group === 'upper') continue;
    const pose = poses?.[c.body] ?? spec.bodies[c.body]!.pose;
    for (const s of c.shapes) {
      if (s.kind !== 'box') continue;
      for (const sx of [-1, 1]) {
        for (const sy of [-1, 1]) {
          for (const sz of [-1, 1]) {
            const p = {
              x: s.center.x + sx * s.halfExtents.x,
              y: s.center.y + sy * s.halfExtents.y,
              z: s.center.z + sz * s.halfExtents.z,
            };
            const g = m3.apply(pose.rotation, p).y + pose.translation.y;
            lowest = Math.min(lowest, g);
          }
        }
      }
    }
  }
  return lowest;
}
