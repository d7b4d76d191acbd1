// The bones on subtalar feet (SimLayout with talus bodies): public/bones.bin holds each foot's meshes in the
// hinge ragdoll's foot frame, which is gait2392's talus frame (the foot there carries talus, calcaneus and toes).
// On subtalar feet the talus is a body of its own in that same frame, and the foot body is the calcaneus frame:
// the talus mesh moves to the talus body as it is, the calcaneus and toe meshes are re-expressed in the calcaneus
// frame (X_calcn_talus, from the hinge spec's foot at subtalar = 0).
import { inverse, type Transform, transformPoint } from '../model/math/transform.ts';
import type { BoneAsset, BoneMesh } from '../model/mesh/boneAsset.ts';
import { buildRagdollSpec } from '../model/ragdoll/spec.ts';
import type { Model } from '../model/schema.ts';

/** Whether a layout's bodies are those of subtalar feet (a talus body of its own). */
export function onSubtalarFeet(bodies: readonly { readonly name: string }[]): boolean {
  return bodies.some((b) => b.name === 'talus_r');
}

/** Whether a foot mesh is the talus's (gait2392's talus.vtp, l_talus.vtp). */
const isTalusMesh = (m: BoneMesh) => /(^|_)talus\.vtp$/.test(m.name);

/** The asset with each foot's meshes on the subtalar feet's bodies and frames. */
export function subtalarBones(asset: BoneAsset, model: Model): BoneAsset {
  const hinge = buildRagdollSpec(model);
  const calcnInFoot = new Map<string, Transform>();
  for (const side of ['r', 'l']) {
    const foot = hinge.bodies.find((b) => b.name === `foot_${side}`);
    const calcn = foot?.modelBodies.find((mb) => mb.name === `calcn_${side}`);
    if (!calcn) throw new Error(`subtalarBones: the ragdoll's foot_${side} carries no calcn_${side}`);
    calcnInFoot.set(`foot_${side}`, inverse(calcn.offset));
  }
  return {
    ...asset,
    meshes: asset.meshes.map((m) => {
      const toCalcn = calcnInFoot.get(m.body);
      if (!toCalcn) return m;
      if (isTalusMesh(m)) return { ...m, body: m.body.replace('foot_', 'talus_') };
      const p = m.positions;
      const positions = new Float64Array(p.length);
      for (let i = 0; i < p.length; i += 3) {
        const q = transformPoint(toCalcn, { x: p[i]!, y: p[i + 1]!, z: p[i + 2]! });
        positions[i] = q.x;
        positions[i + 1] = q.y;
        positions[i + 2] = q.z;
      }
      return { ...m, positions };
    }),
  };
}
