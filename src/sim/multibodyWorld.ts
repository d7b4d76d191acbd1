// Any model's bodies and joints (src/model/multibody/description.ts) as a Rapier world: one rigid body per model
// body with its mass properties (principal moments of zero raised to a point mass's: engineInertia.ts; fixed bodies: Rapier fixed bodies; a coupler's follower and a welded body a kinematic body, posed
// by modelSimulation.ts), one impulse joint per engine joint and one per body constraint (a loop's),
// its two local frames those of the description (x the free axis; a screw joint is a revolute one whose frames
// modelSimulation.ts moves every step), its limits the clamped range. Impulse joints
// rather than Rapier's multibody (reduced-coordinate) joints: this build's multibody joint set can neither set
// limits nor move anchors after creation (RawMultibodyJointSet has only getters), so it can hold neither a
// clamped range nor the knees' instantaneous centre; the impulse joint set has both (jointSetLimits,
// jointSetLocalFrame1/2, jointSetAnchor1/2).
import type RAPIER from '@dimforge/rapier3d-compat';
import { fromMat3, fromMat3Into } from '../model/math/quat.ts';
import { compose, type Transform } from '../model/math/transform.ts';
import {
  carried,
  type MultibodyDescription,
  type MultibodyJointKind,
  type MultibodyLoop,
} from '../model/multibody/description.ts';
import { engineMoments } from '../model/multibody/engineInertia.ts';
import { principal } from '../model/ragdoll/massProps.ts';
import type { Rapier } from './rapier.ts';
import { type RawVector, stepper } from './world.ts';

export interface MultibodyWorldOptions {
  readonly dt: number;
  readonly solverIterations: number;
  readonly pgsIterations: number;
}

export interface MultibodyWorld {
  readonly world: RAPIER.World;
  /** One per description body, in its order. */
  readonly bodies: readonly RAPIER.RigidBody[];
  /** One per description joint, in its order. */
  readonly joints: readonly RAPIER.ImpulseJoint[];
  /** One per description loop (body constraint), in its order. */
  readonly loops: readonly RAPIER.ImpulseJoint[];
  readonly step: () => void;
  /** A WASM vector this world owns, for raw calls. Valid until free(). */
  readonly scratch: RawVector;
  readonly free: () => void;
}

export function buildMultibodyWorld(
  R: Rapier,
  description: MultibodyDescription,
  gravity: readonly [number, number, number],
  options: MultibodyWorldOptions,
): MultibodyWorld {
  const world = new R.World({ x: gravity[0], y: gravity[1], z: gravity[2] });
  world.timestep = options.dt;
  world.numSolverIterations = options.solverIterations;
  world.numInternalPgsIterations = options.pgsIterations;
  const bodies = description.bodies.map((b) => {
    const t = b.pose.translation;
    // A follower (a coupler's dependent body) or a welded body is posed by modelSimulation.ts: kinematic, its
    // mass on its host.
    const desc = (
      b.fixed
        ? R.RigidBodyDesc.fixed()
        : carried(b)
          ? R.RigidBodyDesc.kinematicPositionBased()
          : R.RigidBodyDesc.dynamic()
    )
      .setTranslation(t.x, t.y, t.z)
      .setRotation(fromMat3(b.pose.rotation))
      // Muscle-driven bodies must never sleep: a sleeping body ignores the forces applied to it.
      .setCanSleep(false);
    if (!b.fixed && !carried(b)) {
      const p = principal(b.mass.inertia);
      desc.setAdditionalMassProperties(
        b.mass.mass,
        b.mass.com,
        engineMoments(b.mass.mass, p.moments),
        p.frame,
      );
    }
    return world.createRigidBody(desc);
  });
  for (const b of bodies) b.recomputeMassPropertiesFromColliders();
  // Ground, for joints whose parent is ground: a fixed body at the origin.
  const ground =
    description.joints.some((j) => j.engineParent < 0) ||
    description.loops.some((l) => l.body1 < 0 || l.body2 < 0)
      ? world.createRigidBody(R.RigidBodyDesc.fixed())
      : null;
  const joints = description.joints.map((j) => {
    // A welded parent's joints hang from the host carrying it, frame1 put on the host by the weld.
    const parent = j.engineParent < 0 ? ground! : bodies[j.engineParent]!;
    const frame1 = j.parentInHost === null ? j.frame1 : compose(j.parentInHost, j.frame1);
    const joint = createJoint(R, world, j.kind, frame1, j.frame2, parent, bodies[j.child]!);
    if (j.limits !== null) (joint as RAPIER.RevoluteImpulseJoint).setLimits(j.limits[0], j.limits[1]);
    return joint;
  });
  // The body constraints: one more impulse joint each (spherical for a point, fixed for a weld, generic with
  // the translations across frame1's x locked for a line, and along it for a distance, whose frames
  // modelSimulation.ts aims along the line between its points every step), closing loops.
  const on = (b: number) => (b < 0 ? ground! : bodies[b]!);
  const loops = description.loops.map((l) =>
    createJoint(R, world, l.kind, l.frame1, l.frame2, on(l.body1), on(l.body2)),
  );
  const g = R.VectorOps.intoRaw(world.gravity);
  const step = stepper(world, g);
  const scratch = R.VectorOps.intoRaw({ x: 0, y: 0, z: 0 });
  const free = () => {
    g.free();
    scratch.free();
    world.free();
  };
  return { world, bodies, joints, loops, step, scratch, free };
}

/**
 * One impulse joint of a kind between two bodies, on their frames: fixed and spherical from the anchors (and a
 * fixed joint's rotations), the others x their free axis, their two frames set whole after creation.
 */
function createJoint(
  R: Rapier,
  world: RAPIER.World,
  kind: MultibodyJointKind | MultibodyLoop['kind'],
  frame1: Transform,
  frame2: Transform,
  body1: RAPIER.RigidBody,
  body2: RAPIER.RigidBody,
): RAPIER.ImpulseJoint {
  const x = { x: 1, y: 0, z: 0 };
  const a1 = frame1.translation;
  const a2 = frame2.translation;
  const generic = (locks: number) => R.JointData.generic(a1, a2, x, locks);
  const data =
    kind === 'fixed'
      ? R.JointData.fixed(a1, fromMat3(frame1.rotation), a2, fromMat3(frame2.rotation))
      : kind === 'spherical'
        ? R.JointData.spherical(a1, a2)
        : kind === 'revolute' || kind === 'screw'
          ? R.JointData.revolute(a1, a2, x)
          : kind === 'prismatic'
            ? R.JointData.prismatic(a1, a2, x)
            : generic(
                kind === 'universal'
                  ? UNIVERSAL_LOCKS(R)
                  : kind === 'planar'
                    ? PLANAR_LOCKS(R)
                    : kind === 'ballInPlane'
                      ? R.JointAxesMask.LinZ
                      : kind === 'floatingHinge'
                        ? R.JointAxesMask.AngX | R.JointAxesMask.AngY
                        : kind === 'distance'
                          ? R.JointAxesMask.LinX
                          : LINE_LOCKS(R),
              );
  const joint = world.createImpulseJoint(data, body1, body2, true);
  if (kind !== 'fixed' && kind !== 'spherical') {
    const raw = world.impulseJoints.raw;
    setFrame(R, raw, joint.handle, 1, frame1);
    setFrame(R, raw, joint.handle, 2, frame2);
  }
  return joint;
}

/** A universal joint's locked axes: every translation, and the turn about z (normal to its two axes). */
const UNIVERSAL_LOCKS = (R: Rapier) =>
  R.JointAxesMask.LinX | R.JointAxesMask.LinY | R.JointAxesMask.LinZ | R.JointAxesMask.AngZ;

/** A planar joint's locked axes: the translation along z (normal to its plane) and the turns about x and y. */
const PLANAR_LOCKS = (R: Rapier) => R.JointAxesMask.LinZ | R.JointAxesMask.AngX | R.JointAxesMask.AngY;

/** A point on a line's locked axes: the translations along y and z (normal to the line, frame1's x). */
const LINE_LOCKS = (R: Rapier) => R.JointAxesMask.LinY | R.JointAxesMask.LinZ;

/** fromMat3Into's quaternion and the object RotationOps.intoRaw reads it from (setFrameFrom). */
const frameQuat = new Float64Array(4);
const frameRotation = { x: 0, y: 0, z: 0, w: 1 };

/**
 * setFrame of a frame at m[o..o+11] (rotation row-major, then translation), its anchor through a WASM vector the
 * caller owns (the same values as setFrame's: fromMat3 is fromMat3Into's), one WASM rotation made and freed.
 */
export function setFrameFrom(
  R: Rapier,
  raw: RAPIER.World['impulseJoints']['raw'],
  handle: number,
  which: 1 | 2,
  m: Float64Array,
  o: number,
  anchor: RawVector,
): void {
  fromMat3Into(m, o, frameQuat, 0);
  frameRotation.x = frameQuat[0]!;
  frameRotation.y = frameQuat[1]!;
  frameRotation.z = frameQuat[2]!;
  frameRotation.w = frameQuat[3]!;
  anchor.x = m[o + 9]!;
  anchor.y = m[o + 10]!;
  anchor.z = m[o + 11]!;
  const rotation = R.RotationOps.intoRaw(frameRotation);
  if (which === 1) raw.jointSetLocalFrame1(handle, anchor, rotation);
  else raw.jointSetLocalFrame2(handle, anchor, rotation);
  rotation.free();
}

/** Sets an impulse joint's local frame on its first (1) or second (2) body. */
export function setFrame(
  R: Rapier,
  raw: RAPIER.World['impulseJoints']['raw'],
  handle: number,
  which: 1 | 2,
  frame: Transform,
): void {
  const anchor = R.VectorOps.intoRaw(frame.translation);
  const rotation = R.RotationOps.intoRaw(fromMat3(frame.rotation));
  if (which === 1) raw.jointSetLocalFrame1(handle, anchor, rotation);
  else raw.jointSetLocalFrame2(handle, anchor, rotation);
  anchor.free();
  rotation.free();
}
