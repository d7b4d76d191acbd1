// gait2392's knee turns the tibia about the femur's z axis by q while the tibia origin slides along two
// splines of q: p(q) = (f_x(q), f_y(q), 0) in the femur's joint frame F. Rapier has no such joint. The ragdoll
// uses a revolute joint whose two anchors are moved, every step, to the motion's instantaneous centre of
// rotation: the point c with zero velocity, v = f'(q) qdot + qdot z x (c - p) = 0, i.e. c = p + z x f'(q).
// A hinge there has exactly the knee's velocity constraint at the current angle, so the joint reaction does
// no work along the true motion: muscles and gravity see gait2392's knee moment arms, translation included.
// (A hinge at the tibia origin p(q) instead lets the reaction work along f' and biased the knee by 3-13 deg
// against OpenSim; one fixed hinge fitted to the splines misses their slope.) Positions between steps drift
// by O(f'' dq^2), which Rapier's joint correction removes as the anchors are re-placed on the splines.

import { sincosInto } from '../math/libm.ts';
import type { RagdollJointSpec } from './spec.ts';

/** cos and sin of kneeAnchors' angle (sincosInto). */
const trig = new Float64Array(2);

/**
 * Instantaneous-centre anchors of a translating joint at angle q: anchor 1 in the parent body, anchor 2 in
 * the child body, written to out[0..2] and out[3..5]. F and M are parallel to their bodies (checked when the
 * world is built), the rotation is about z, the translations along x and y (checked here once, by the spec).
 */
export function kneeAnchors(j: RagdollJointSpec, q: number, out: Float64Array): void {
  const t = j.translating!;
  const fx = t.functions[3]!;
  const fy = t.functions[4]!;
  const px = fx.value(q);
  const py = fy.value(q);
  // r = z x f'(q): from the tibia origin to the instantaneous centre, in F.
  const rx = -fy.derivative(q);
  const ry = fx.derivative(q);
  const f = t.parentOffset.translation;
  const m = t.childOffset.translation;
  out[0] = f.x + px + rx;
  out[1] = f.y + py + ry;
  out[2] = f.z;
  // The same point in M: Rz(q)^T r.
  sincosInto(q, trig, 0);
  const c = trig[0]!;
  const s = trig[1]!;
  out[3] = m.x + c * rx + s * ry;
  out[4] = m.y - s * rx + c * ry;
  out[5] = m.z;
}

/** Where gait2392 puts the child (tibia) origin in the parent body at angle q (for the tests' 3 mm check). */
export function splineChildOrigin(j: RagdollJointSpec, q: number): { x: number; y: number; z: number } {
  const t = j.translating!;
  const f = t.parentOffset.translation;
  let x = f.x;
  let y = f.y;
  let z = f.z;
  for (let i = 3; i < 6; i++) {
    const v = t.functions[i]!.value(q);
    x += v * t.axes[i]!.x;
    y += v * t.axes[i]!.y;
    z += v * t.axes[i]!.z;
  }
  return { x, y, z };
}

/** Throws unless the joint is a knee this module can drive: rotation about z, translations along x and y. */
export function checkKneeJoint(j: RagdollJointSpec): void {
  const t = j.translating;
  if (!t) return;
  const near = (a: number, b: number) => Math.abs(a - b) < 1e-9;
  const ok =
    near(t.axes[0]!.z, 1) &&
    t.coordinates[1]! < 0 &&
    t.coordinates[2]! < 0 &&
    near(t.axes[3]!.x, 1) &&
    near(t.axes[4]!.y, 1) &&
    t.coordinates[5]! < 0 &&
    near(t.functions[5]!.value(0), 0);
  if (!ok) throw new Error(`ragdoll: joint ${j.name} is not a z-hinge sliding in x and y`);
}
