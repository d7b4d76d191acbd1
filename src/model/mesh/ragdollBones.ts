// OpenSim bone meshes put on the ragdoll's 13 bodies. gait2392's meshes ride on their model bodies
// (RagdollBodySpec.modelBodies: X_ragdollBody_modelBody); the torso's meshes whose centre lies above the neck
// (skull, jaw) go to the head, which the ragdoll splits off the torso. gait2392 has no arms: arm26's right
// humerus and forearm-with-hand meshes are fitted to the ragdoll's upper arm and forearm (turned so arm26's
// shoulder-elbow and elbow-wrist lines lie on the ragdoll's, scaled to its lengths) and mirrored for the left;
// arm26's clavicle and scapula go on the torso, moved so arm26's shoulder centre is the ragdoll's (scaled with
// the upper arm about it).
import { atan2 } from '../math/libm.ts';
import * as m3 from '../math/mat3.ts';
import { compose, IDENTITY_TRANSFORM, inverse, type Transform, transformPoint } from '../math/transform.ts';
import { cross, dot, norm, scale, type Vec3, vec3 } from '../math/vec3.ts';
import { FOREARM } from '../ragdoll/anthropometry.ts';
import type { RagdollSpec } from '../ragdoll/spec.ts';
import type { AttachedMesh } from './attached.ts';
import type { BoneMesh } from './boneAsset.ts';
import { centroid, placeMesh, type TriMesh } from './ops.ts';

export interface SourceMesh {
  readonly attached: AttachedMesh;
  readonly mesh: TriMesh;
}

/** arm26's right arm: its meshes in their bodies' frames and the joint centres the fit uses. */
export interface ArmSource {
  /** On arm26's r_humerus (origin at the shoulder). */
  readonly humerus: readonly SourceMesh[];
  /** On arm26's r_ulna_radius_hand (origin at the elbow), hand bones included. */
  readonly forearm: readonly SourceMesh[];
  /** The elbow's centre in r_humerus (the r_elbow joint's parent frame). */
  readonly elbow: Vec3;
  /** The wrist's centre in r_ulna_radius_hand (arm26 has no wrist joint: estimated by the caller). */
  readonly wrist: Vec3;
  /** On arm26's base (the thorax): the right clavicle and scapula. */
  readonly girdle: readonly SourceMesh[];
  /** The shoulder's centre in base (the r_shoulder joint's parent frame). */
  readonly shoulder: Vec3;
}

/** The rotation taking unit direction a onto unit direction b (about a x b, the shortest way). */
export function rotationBetween(a: Vec3, b: Vec3): m3.Mat3 {
  const axis = cross(a, b);
  const s = norm(axis);
  const c = dot(a, b);
  if (s < 1e-12) {
    if (c > 0) return m3.IDENTITY;
    // Opposite: half a turn about any axis normal to a.
    const other = Math.abs(a.x) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0);
    return m3.fromAxisAngle(cross(a, other), Math.PI);
  }
  return m3.fromAxisAngle(axis, atan2(s, c));
}

/** A segment from the origin to `from` (source) fitted onto the origin to `to` (ragdoll): turn and scale. */
function fitSegment(from: Vec3, to: Vec3): { scale: number; rotation: m3.Mat3 } {
  const f = norm(from);
  const t = norm(to);
  return { scale: t / f, rotation: rotationBetween(scale(from, 1 / f), scale(to, 1 / t)) };
}

export function ragdollBones(
  spec: RagdollSpec,
  model: readonly SourceMesh[],
  arm: ArmSource | null,
): BoneMesh[] {
  const out: BoneMesh[] = [];
  const bodyIndex = (name: string) => spec.bodies.findIndex((b) => b.name === name);
  const torso = spec.bodies[bodyIndex('torso')];
  const head = spec.bodies[bodyIndex('head')];
  /** X_head_torso: the head's frame is the torso's moved to the neck. */
  const headFromTorso = torso && head ? compose(inverse(head.pose), torso.pose) : null;
  for (const { attached, mesh } of model) {
    const carrier = spec.bodies.find((b) => b.modelBodies.some((mb) => mb.name === attached.body));
    if (!carrier) continue;
    const offset = carrier.modelBodies.find((mb) => mb.name === attached.body)!.offset;
    let body = carrier.name;
    let x = compose(offset, attached.offset);
    if (carrier.name === 'torso' && headFromTorso) {
      const c = centroid(placeMesh(mesh, attached.scale, x));
      const inHead = transformPoint(headFromTorso, vec3(c[0], c[1], c[2]));
      if (inHead.y > 0) {
        body = 'head';
        x = compose(headFromTorso, x);
      }
    }
    out.push({ name: attached.file, body, ...placeMesh(mesh, attached.scale, x) });
  }
  if (arm) {
    for (const side of ['r', 'l'] as const) {
      const elbowJoint = spec.joints.find((j) => j.name === `elbow_${side}`);
      const shoulderJoint = spec.joints.find((j) => j.name === `shoulder_${side}`);
      if (!elbowJoint || !shoulderJoint) continue;
      const upper = fitSegment(arm.elbow, elbowJoint.parentFrame.translation);
      const lower = fitSegment(arm.wrist, vec3(0, -FOREARM.length * spec.lengthScale, 0));
      const parts = [
        { body: `humerus_${side}`, fitted: upper, meshes: arm.humerus },
        { body: `forearm_${side}`, fitted: lower, meshes: arm.forearm },
      ];
      for (const { body, fitted, meshes } of parts) {
        const x: Transform = { rotation: fitted.rotation, translation: IDENTITY_TRANSFORM.translation };
        for (const { attached, mesh } of meshes) {
          const s = fitted.scale;
          // The mesh in its arm26 body first (its own frame and scale), then turned and scaled onto the ragdoll.
          const inBody = placeMesh(mesh, attached.scale, attached.offset);
          const right = placeMesh(inBody, [s, s, s], x);
          const placed = side === 'r' ? right : placeMesh(right, [1, 1, 1], IDENTITY_TRANSFORM, true);
          out.push({ name: attached.file, body, ...placed });
        }
      }
      // The girdle on the torso: arm26's shoulder centre onto the right shoulder's, then mirrored for the left.
      const s = upper.scale;
      const at = spec.joints.find((j) => j.name === 'shoulder_r')?.parentFrame.translation;
      if (!at) continue;
      const x: Transform = {
        rotation: m3.IDENTITY,
        translation: vec3(at.x - s * arm.shoulder.x, at.y - s * arm.shoulder.y, at.z - s * arm.shoulder.z),
      };
      for (const { attached, mesh } of arm.girdle) {
        const right = placeMesh(placeMesh(mesh, attached.scale, attached.offset), [s, s, s], x);
        const placed = side === 'r' ? right : placeMesh(right, [1, 1, 1], IDENTITY_TRANSFORM, true);
        out.push({ name: attached.file, body: 'torso', ...placed });
      }
    }
  }
  return out;
}
