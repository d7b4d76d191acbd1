// Ground contact for a model simulated body for body (ModelSimulation with `ground`, a floating root left free):
// every moving body with mass gets one contact box, its inertia-equivalent box (the uniform box of the body's
// mass and principal moments, at its centre of mass along its principal axes: I1 = m (b^2 + c^2) / 3 for
// half-extents a, b, c), so a model of any names gets shapes of its own proportions, and a foot's box is flat
// where the foot is (no name-based soles). The ground is the ragdoll's (world.ts): a half-space normal to gravity,
// a fixed body, friction FOOT_FRICTION, placed `clearance` below the lowest box corner at the initial pose.
// Contact groups follow the ragdoll's legs: each subtree hanging from the root body (a leg, the trunk) is one
// group whose bodies do not touch one another (a leg's segments overlap at their joints), but touch the ground
// and the other subtrees; the root body touches the ground only (its children's boxes start inside it).
// No mesh is used: the colliders follow what the model file always has, its mass properties. A welded body's box
// is a collider of its weld host (weldHost), which carries it rigidly: on a light welded body (leg6dof9musc's
// toes) the contact's impulses shook the weld's engine constraint apart.

import { exp, log } from '../model/math/libm.ts';
import type { Mat3 } from '../model/math/mat3.ts';
import * as m3 from '../model/math/mat3.ts';
import { fromMat3, toMat3 } from '../model/math/quat.ts';
import { compose, inverse, transformPoint } from '../model/math/transform.ts';
import type { Vec3 } from '../model/math/vec3.ts';
import { poseOf } from '../model/multibody/coordinates.ts';
import type { MultibodyDescription } from '../model/multibody/description.ts';
import { principal } from '../model/ragdoll/massProps.ts';
import type { MultibodyWorld } from './multibodyWorld.ts';
import type { Rapier } from './rapier.ts';
import { FOOT_FRICTION } from './world.ts';

/**
 * Hz: the contacts' natural frequency (Rapier's contact softness; its default 30). Measured on gait2354 dropped
 * 3 cm, at rest after 2 s: where its collapse ended sitting on its heels (the body's weight on the calcaneus
 * boxes), 4.4 mm into the ground at 30 Hz, 3.2 at 60, 1.2 at 120; where it ends lying flat, 2.0 at 30 and 2.2 at
 * 120. Only contacts use it: a model without ground is unchanged.
 */
const CONTACT_FREQUENCY = 120;

export interface ModelGroundOptions {
  /** m: how far below the lowest box corner at the initial pose the ground lies (0, the default: touching). */
  readonly clearance?: number;
}

/** One body's contact box, in its body frame. */
export interface ContactBox {
  readonly body: number;
  readonly center: Vec3;
  /** From the box's axes to the body frame (its principal axes). */
  readonly rotation: Mat3;
  readonly halfExtents: Vec3;
}

/** m: no half-extent below this (a body of near-zero or non-physical inertia still gets a small box). */
const MIN_HALF_EXTENT = 0.005;
/**
 * kg/m^3: a box lighter than water is shrunk (proportions kept) to this density: body segments are 1000-1100
 * kg/m^3 (Dempster 1955, Space requirements of the seated operator, WADC TR 55-159); a lighter box means the
 * file's inertia is a placeholder, not the body's shape (gait2354's talus: 0.1 kg with 0.001 kg m^2, a 24 cm box).
 */
const MIN_DENSITY = 1000;

/**
 * The inertia-equivalent box of every moving body with mass (description order). A coupler's follower (the
 * patella) gets none: it is posed kinematically, so a box on it would push whatever it touches as if infinitely
 * heavy; its mass is its host's, whose box carries it.
 */
export function contactBoxes(description: MultibodyDescription): ContactBox[] {
  const out: ContactBox[] = [];
  description.bodies.forEach((b, i) => {
    if (b.fixed || b.follows >= 0 || b.floor > 0 || !(b.mass.mass > 0)) return;
    const p = principal(b.mass.inertia);
    const { x: i1, y: i2, z: i3 } = p.moments;
    const k = 3 / (2 * b.mass.mass);
    const half = (a: number, c: number, d: number) => Math.sqrt(Math.max(0, k * (c + d - a)));
    let hx = half(i1, i2, i3);
    let hy = half(i2, i3, i1);
    let hz = half(i3, i1, i2);
    const density = b.mass.mass / (8 * hx * hy * hz);
    if (density < MIN_DENSITY) {
      // Cube root through libm (exp, log): the same double in every engine.
      const s = exp(log(density / MIN_DENSITY) / 3);
      hx *= s;
      hy *= s;
      hz *= s;
    }
    out.push({
      body: i,
      center: b.mass.com,
      rotation: toMat3(p.frame),
      halfExtents: {
        x: Math.max(MIN_HALF_EXTENT, hx),
        y: Math.max(MIN_HALF_EXTENT, hy),
        z: Math.max(MIN_HALF_EXTENT, hz),
      },
    });
  });
  return out;
}

/** Contact filter bits (Rapier InteractionGroups: membership << 16 | filter): ground, root, 14 subtrees. */
const GROUND_BIT = 1;
const ROOT_BIT = 2;
const SUBTREE_BITS = 14;
const groups = (member: number, filter: number) => (member << 16) | filter;

/**
 * Each body's contact group: the root body (parent ground) its own, every other body its root subtree's (the
 * 15th and later subtrees share the last bit, so do not touch one another).
 */
export function contactGroups(description: MultibodyDescription): Int32Array {
  const bodies = description.bodies;
  const subtree = new Int32Array(bodies.length).fill(-1);
  const tops: number[] = [];
  bodies.forEach((b, i) => {
    if (b.parent < 0) return;
    let k = i;
    while (bodies[k]!.parent >= 0 && bodies[bodies[k]!.parent]!.parent >= 0) k = bodies[k]!.parent;
    if (!tops.includes(k)) tops.push(k);
    subtree[i] = Math.min(tops.indexOf(k), SUBTREE_BITS - 1);
  });
  const all = ((1 << SUBTREE_BITS) - 1) << 2;
  return Int32Array.from(subtree, (s) => {
    if (s < 0) return groups(ROOT_BIT, GROUND_BIT);
    const own = 1 << (2 + s);
    return groups(own, GROUND_BIT | (all & ~own));
  });
}

export interface ModelGround {
  /** The ground plane's height along the up direction (m; up: against gravity). */
  readonly height: number;
  readonly up: Vec3;
  readonly boxes: readonly ContactBox[];
  /** The lowest box corner along `up` (m) at the body poses (POSE_STRIDE a body, description order). */
  lowest(poses: Float64Array): number;
}

/**
 * Adds the contact boxes and the ground half-space to a model's world (rw from buildMultibodyWorld), the ground
 * `clearance` below the lowest corner at the bodies' initial poses; turns contacts off between the two bodies
 * of every engine joint.
 */
export function addModelGround(
  R: Rapier,
  rw: MultibodyWorld,
  description: MultibodyDescription,
  gravity: readonly [number, number, number],
  options: ModelGroundOptions = {},
): ModelGround {
  const g = Math.sqrt(gravity[0] * gravity[0] + gravity[1] * gravity[1] + gravity[2] * gravity[2]);
  if (!(g > 0)) throw new Error('ground contact needs gravity to say which way is down');
  const up = { x: -gravity[0] / g, y: -gravity[1] / g, z: -gravity[2] / g };
  const boxes = contactBoxes(description);
  if (boxes.length === 0) throw new Error('ground contact: no moving body has mass');
  const group = contactGroups(description);
  rw.world.integrationParameters.contact_natural_frequency = CONTACT_FREQUENCY;
  const hostOf = weldHost(description);
  for (const box of boxes) {
    const h = box.halfExtents;
    const host = hostOf(box.body);
    // The box in its host's frame, where the weld holds the body at its initial pose.
    const inHost = compose(inverse(description.bodies[host]!.pose), description.bodies[box.body]!.pose);
    const center = transformPoint(inHost, box.center);
    const desc = R.ColliderDesc.cuboid(h.x, h.y, h.z)
      .setTranslation(center.x, center.y, center.z)
      .setRotation(fromMat3(m3.multiply(inHost.rotation, box.rotation)))
      // Massless: the body's mass properties are the model's (setAdditionalMassProperties).
      .setDensity(0)
      .setCollisionGroups(group[box.body]!)
      .setSolverGroups(group[box.body]!)
      .setFriction(FOOT_FRICTION);
    const body = rw.bodies[host]!;
    rw.world.createCollider(desc, body);
    body.recomputeMassPropertiesFromColliders();
  }
  for (const j of rw.joints) j.setContactsEnabled(false);
  const initial = new Float64Array(7 * description.bodies.length);
  description.bodies.forEach((b, i) => {
    const q = fromMat3(b.pose.rotation);
    initial.set(
      [b.pose.translation.x, b.pose.translation.y, b.pose.translation.z, q.x, q.y, q.z, q.w],
      7 * i,
    );
  });
  const lowest = (poses: Float64Array) => lowestOf(boxes, poses, up);
  const height = lowest(initial) - (options.clearance ?? 0);
  const ground = rw.world.createRigidBody(
    R.RigidBodyDesc.fixed().setTranslation(up.x * height, up.y * height, up.z * height),
  );
  const groundGroups = groups(GROUND_BIT, ROOT_BIT | (((1 << SUBTREE_BITS) - 1) << 2));
  rw.world.createCollider(
    new R.ColliderDesc(new R.HalfSpace(up))
      .setCollisionGroups(groundGroups)
      .setSolverGroups(groundGroups)
      .setFriction(FOOT_FRICTION),
    ground,
  );
  return { height, up, boxes, lowest };
}

/**
 * The body a body's contact acts on: a welded body's host, and up a chain of engine-fixed joints (a weld with a
 * moving body below it) to the first body that moves of itself, which carries it rigidly.
 */
export function weldHost(description: MultibodyDescription): (body: number) => number {
  const jointOf = new Map(description.joints.map((j) => [j.child, j]));
  return (body) => {
    let b = body;
    for (;;) {
      const d = description.bodies[b]!;
      if (d.welded) {
        b = d.host;
        continue;
      }
      const j = jointOf.get(b);
      if (j === undefined || j.kind !== 'fixed' || j.parent < 0) return b;
      b = j.parent;
    }
  };
}

/** The lowest corner of the boxes along `up` (m) at the given body poses (POSE_STRIDE a body). */
export function lowestOf(boxes: readonly ContactBox[], poses: Float64Array, up: Vec3): number {
  let lowest = Number.POSITIVE_INFINITY;
  for (const box of boxes) {
    const pose = poseOf(poses, box.body);
    const r = m3.multiply(pose.rotation, box.rotation);
    const c = m3.apply(pose.rotation, box.center);
    const centre = c.x * up.x + c.y * up.y + c.z * up.z;
    const origin = pose.translation.x * up.x + pose.translation.y * up.y + pose.translation.z * up.z;
    // The box's reach along up: the sum over its axes of |axis . up| times the half-extent.
    const h = box.halfExtents;
    let reach = 0;
    for (let k = 0; k < 3; k++) {
      const along = Math.abs(r[k]! * up.x + r[3 + k]! * up.y + r[6 + k]! * up.z);
      reach += along * (k === 0 ? h.x : k === 1 ? h.y : h.z);
    }
    lowest = Math.min(lowest, origin + centre - reach);
  }
  return lowest;
}
