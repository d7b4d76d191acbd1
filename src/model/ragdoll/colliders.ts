// Contact shapes of the ragdoll, in body frames. They carry no mass (the bodies' mass properties come from the
// model): they exist for foot-ground contact, for the two legs not passing through each other, and for the
// body landing on the ground in the free mode. Sizes are rough envelopes of the gait2392 bone geometry,
// chosen here (no literature): thigh and shank capsules, a foot box whose sole lies at the calcaneus origin,
// capsules for the trunk and arms, a ball for the head and one for the pelvis.
import type { Vec3 } from '../math/vec3.ts';
import { add, scale, sub, vec3 } from '../math/vec3.ts';
import type { RagdollSpec } from './spec.ts';

export type ColliderShape =
  | { readonly kind: 'capsule'; readonly from: Vec3; readonly to: Vec3; readonly radius: number }
  | { readonly kind: 'box'; readonly center: Vec3; readonly halfExtents: Vec3 }
  | { readonly kind: 'ball'; readonly center: Vec3; readonly radius: number };

/** Which other groups a body's shapes touch: the ground, the other leg, or nothing but the ground. */
export type ContactGroup = 'leg_r' | 'leg_l' | 'upper';

export interface BodyColliders {
  readonly body: number;
  readonly group: ContactGroup;
  readonly shapes: readonly ColliderShape[];
}

const THIGH_RADIUS = 0.06;
const SHANK_RADIUS = 0.045;
/** m: the shank capsule's end stops this far above the ankle (its radius plus a margin over the foot box). */
const ANKLE_CLEARANCE = 0.08;
const FOOT_HALF_WIDTH = 0.045;
const FOOT_HALF_HEIGHT = 0.025;
/** From the calcaneus origin (heel) to the toe tip along the foot: mtp 0.179 m ahead plus the toes. */
const FOOT_LENGTH = 0.24;
const PELVIS_RADIUS = 0.1;
const TRUNK_RADIUS = 0.13;
const HEAD_RADIUS = 0.1;
const UPPER_ARM_RADIUS = 0.04;
const FOREARM_RADIUS = 0.035;

export function ragdollColliders(spec: RagdollSpec): BodyColliders[] {
  const index = (name: string) => spec.bodies.findIndex((b) => b.name === name);
  /** Where `child`'s frame origin sits in `parent`'s frame at the default pose. */
  const originIn = (parent: number, child: number): Vec3 => {
    const p = spec.bodies[parent]!.pose;
    const c = spec.bodies[child]!.pose.translation;
    const d = sub(c, p.translation);
    const r = p.rotation;
    return vec3(
      r[0] * d.x + r[3] * d.y + r[6] * d.z,
      r[1] * d.x + r[4] * d.y + r[7] * d.z,
      r[2] * d.x + r[5] * d.y + r[8] * d.z,
    );
  };
  const out: BodyColliders[] = [];
  for (const side of ['r', 'l'] as const) {
    const group = side === 'r' ? 'leg_r' : 'leg_l';
    const femur = index(`femur_${side}`);
    const tibia = index(`tibia_${side}`);
    const foot = index(`foot_${side}`);
    out.push({
      body: femur,
      group,
      shapes: [{ kind: 'capsule', from: vec3(0, 0, 0), to: originIn(femur, tibia), radius: THIGH_RADIUS }],
    });
    // The shank's capsule stops short of the ankle, so that standing rests on the soles, not on the round end
    // of the shank (which reached the ground beside the foot and carried most of the weight).
    const ankle = originIn(tibia, foot);
    const shankLength = Math.sqrt(ankle.x * ankle.x + ankle.y * ankle.y + ankle.z * ankle.z);
    out.push({
      body: tibia,
      group,
      shapes: [
        {
          kind: 'capsule',
          from: vec3(0, 0, 0),
          to: scale(ankle, 1 - ANKLE_CLEARANCE / shankLength),
          radius: SHANK_RADIUS,
        },
      ],
    });
    const calcn = spec.bodies[foot]!.modelBodies.find((m) => m.name === `calcn_${side}`);
    if (!calcn) throw new Error(`ragdoll: foot_${side} holds no calcaneus`);
    const heel = calcn.offset.translation;
    out.push({
      body: foot,
      group,
      shapes: [
        {
          kind: 'box',
          center: add(heel, vec3(FOOT_LENGTH / 2, FOOT_HALF_HEIGHT, 0)),
          halfExtents: vec3(FOOT_LENGTH / 2, FOOT_HALF_HEIGHT, FOOT_HALF_WIDTH),
        },
      ],
    });
  }
  const pelvis = index('pelvis');
  out.push({
    body: pelvis,
    group: 'upper',
    shapes: [{ kind: 'ball', center: spec.bodies[pelvis]!.mass.com, radius: PELVIS_RADIUS }],
  });
  const torso = index('torso');
  const head = index('head');
  const neck = originIn(torso, head);
  out.push({
    body: torso,
    group: 'upper',
    shapes: [
      {
        kind: 'capsule',
        from: vec3(neck.x, TRUNK_RADIUS, 0),
        to: vec3(neck.x, neck.y - TRUNK_RADIUS, 0),
        radius: TRUNK_RADIUS,
      },
    ],
  });
  out.push({
    body: head,
    group: 'upper',
    shapes: [{ kind: 'ball', center: spec.bodies[head]!.mass.com, radius: HEAD_RADIUS }],
  });
  for (const side of ['r', 'l'] as const) {
    const humerus = index(`humerus_${side}`);
    const forearm = index(`forearm_${side}`);
    const elbow = originIn(humerus, forearm);
    out.push({
      body: humerus,
      group: 'upper',
      shapes: [{ kind: 'capsule', from: vec3(0, 0, 0), to: elbow, radius: UPPER_ARM_RADIUS }],
    });
    // Forearm and hand reach about twice as far below the elbow as their centre of mass (0.35 m vs 0.17 m).
    const tip = scale(spec.bodies[forearm]!.mass.com, 2);
    out.push({
      body: forearm,
      group: 'upper',
      shapes: [{ kind: 'capsule', from: vec3(0, 0, 0), to: tip, radius: FOREARM_RADIUS }],
    });
  }
  return out;
}

/** A foot's sole: the bottom face of its box, a rectangle in the foot body's frame (m). */
export interface Sole {
  /** The foot's ragdoll body (spec order). */
  readonly body: number;
  /** Heel and toe x, the sole's y, its centre line's z and half width. */
  readonly heel: number;
  readonly toe: number;
  readonly y: number;
  readonly z: number;
  readonly halfWidth: number;
}

/** The sole of foot_r or foot_l (throws if the ragdoll has no such foot box). */
export function soleOf(spec: RagdollSpec, side: 'r' | 'l'): Sole {
  const body = spec.bodies.findIndex((b) => b.name === `foot_${side}`);
  const box = ragdollColliders(spec)
    .find((c) => c.body === body)
    ?.shapes.find((s) => s.kind === 'box');
  if (body < 0 || !box || box.kind !== 'box') throw new Error(`ragdoll: no foot_${side} sole`);
  return {
    body,
    heel: box.center.x - box.halfExtents.x,
    toe: box.center.x + box.halfExtents.x,
    y: box.center.y - box.halfExtents.y,
    z: box.center.z,
    halfWidth: box.halfExtents.z,
  };
}
