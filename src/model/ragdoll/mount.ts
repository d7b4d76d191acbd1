// Model bodies mounted on the ragdoll's bodies: where each sits, its pose from its ragdoll body's, and its
// wrenches moved onto the ragdoll body.
import { POSE_STRIDE, WRENCH_STRIDE } from '../kinematics/layout.ts';
import { kinematicTree } from '../kinematics/tree.ts';
import { fromMat3 } from '../math/quat.ts';
import type { Transform } from '../math/transform.ts';
import type { Model } from '../schema.ts';

/**
 * What mounting needs of a set of engine bodies: per body its parent (-1: none) and the model bodies it carries
 * (X_thisBody_modelBody); per joint its child body. The ragdoll's RagdollSpec is one; a model simulated body for
 * body (src/model/multibody) is another, each model body on its own with the identity offset.
 */
export interface MountedBodies {
  readonly bodies: readonly {
    readonly parent: number;
    readonly modelBodies: readonly { readonly name: string; readonly offset: Transform }[];
  }[];
  readonly joints: readonly { readonly child: number }[];
}

/** Where each model body sits on the ragdoll: its ragdoll body index and X_ragdollBody_modelBody. */
export interface ModelBodyMount {
  readonly body: number;
  /** Offset translation (x, y, z) and rotation (qx, qy, qz, qw) in the ragdoll body's frame. */
  readonly offset: Float64Array;
}

/** Every model body (in kinematic-tree order, ground excluded) with the ragdoll body it is mounted on. */
export function modelBodyMounts(model: Model, spec: MountedBodies): ModelBodyMount[] {
  return kinematicTree(model)
    .bodies.slice(1)
    .map((name) => {
      const body = spec.bodies.findIndex((b) => b.modelBodies.some((m) => m.name === name));
      if (body < 0) throw new Error(`ragdoll: model body ${name} is on no ragdoll body`);
      const offset = spec.bodies[body]!.modelBodies.find((m) => m.name === name)!.offset;
      const q = fromMat3(offset.rotation);
      return {
        body,
        offset: Float64Array.of(
          offset.translation.x,
          offset.translation.y,
          offset.translation.z,
          q.x,
          q.y,
          q.z,
          q.w,
        ),
      };
    });
}

/** Poses (POSE_STRIDE) of the model bodies from the ragdoll bodies' poses. */
export function mountPoses(
  mounts: readonly ModelBodyMount[],
  ragdoll: Float64Array,
  out: Float64Array,
): void {
  for (let i = 0; i < mounts.length; i++) {
    const mt = mounts[i]!;
    const r = POSE_STRIDE * mt.body;
    const o = POSE_STRIDE * i;
    const px = ragdoll[r]!;
    const py = ragdoll[r + 1]!;
    const pz = ragdoll[r + 2]!;
    const qx = ragdoll[r + 3]!;
    const qy = ragdoll[r + 4]!;
    const qz = ragdoll[r + 5]!;
    const qw = ragdoll[r + 6]!;
    const f = mt.offset;
    const vx = f[0]!;
    const vy = f[1]!;
    const vz = f[2]!;
    const tx = 2 * (qy * vz - qz * vy);
    const ty = 2 * (qz * vx - qx * vz);
    const tz = 2 * (qx * vy - qy * vx);
    out[o] = px + vx + qw * tx + (qy * tz - qz * ty);
    out[o + 1] = py + vy + qw * ty + (qz * tx - qx * tz);
    out[o + 2] = pz + vz + qw * tz + (qx * ty - qy * tx);
    const bx = f[3]!;
    const by = f[4]!;
    const bz = f[5]!;
    const bw = f[6]!;
    out[o + 3] = qw * bx + qx * bw + qy * bz - qz * by;
    out[o + 4] = qw * by - qx * bz + qy * bw + qz * bx;
    out[o + 5] = qw * bz + qx * by - qy * bx + qz * bw;
    out[o + 6] = qw * bw - qx * bx - qy * by - qz * bz;
  }
}

/**
 * Adds model-body wrenches (force, torque about the model body's origin) to the ragdoll bodies' wrenches
 * (torque about the ragdoll body's origin): tau += (o_model - o_ragdoll) x F.
 */
export function addMountedWrenches(
  mounts: readonly ModelBodyMount[],
  modelPoses: Float64Array,
  modelWrenches: Float64Array,
  ragdollPoses: Float64Array,
  out: Float64Array,
): void {
  for (let i = 0; i < mounts.length; i++) {
    const b = mounts[i]!.body;
    const w = WRENCH_STRIDE * i;
    const fx = modelWrenches[w]!;
    const fy = modelWrenches[w + 1]!;
    const fz = modelWrenches[w + 2]!;
    const dx = modelPoses[POSE_STRIDE * i]! - ragdollPoses[POSE_STRIDE * b]!;
    const dy = modelPoses[POSE_STRIDE * i + 1]! - ragdollPoses[POSE_STRIDE * b + 1]!;
    const dz = modelPoses[POSE_STRIDE * i + 2]! - ragdollPoses[POSE_STRIDE * b + 2]!;
    const o = WRENCH_STRIDE * b;
    out[o] = out[o]! + fx;
    out[o + 1] = out[o + 1]! + fy;
    out[o + 2] = out[o + 2]! + fz;
    out[o + 3] = out[o + 3]! + modelWrenches[w + 3]! + (dy * fz - dz * fy);
    out[o + 4] = out[o + 4]! + modelWrenches[w + 4]! + (dz * fx - dx * fz);
    out[o + 5] = out[o + 5]! + modelWrenches[w + 5]! + (dx * fy - dy * fx);
  }
}
