import { readFileSync } from 'node:fs';
import { describe, expect, it } from 'vitest';
import type { SimLayout } from '../../src/host/protocol.ts';
import { transformPoint } from '../../src/model/math/transform.ts';
import { decodeBoneAsset } from '../../src/model/mesh/boneAsset.ts';
import { buildRagdollSpec, SUBTALAR_BODIES } from '../../src/model/ragdoll/spec.ts';
import { onSubtalarFeet, subtalarBones } from '../../src/ui/feet.ts';
import { bonesFit } from '../../src/ui/scene/bones.ts';
import { loadRepoModel } from '../helpers/model.ts';

const model = loadRepoModel();
const asset = decodeBoneAsset(
  new Uint8Array(readFileSync(new URL('../../public/bones-software.bin', import.meta.url))),
);

describe('bones on subtalar feet', () => {
  const hinge = buildRagdollSpec(model);
  const subtalar = buildRagdollSpec(model, { subtalar: true });
  const moved = subtalarBones(asset, model);

  it('puts every mesh where the hinge feet had it in ground at the default pose, each talus on its own body', () => {
    const poseOf = (spec: typeof hinge, body: string) => spec.bodies.find((b) => b.name === body)!.pose;
    let worst = 0;
    let feet = 0;
    asset.meshes.forEach((m, k) => {
      const n = moved.meshes[k]!;
      expect(n.name).toBe(m.name);
      if (!m.body.startsWith('foot_')) {
        expect(n).toBe(m);
        return;
      }
      feet++;
      expect(n.body).toBe(m.name.endsWith('talus.vtp') ? m.body.replace('foot_', 'talus_') : m.body);
      const before = poseOf(hinge, m.body);
      const after = poseOf(subtalar, n.body);
      for (let i = 0; i < m.positions.length; i += 3) {
        const p = transformPoint(before, {
          x: m.positions[i]!,
          y: m.positions[i + 1]!,
          z: m.positions[i + 2]!,
        });
        const q = transformPoint(after, {
          x: n.positions[i]!,
          y: n.positions[i + 1]!,
          z: n.positions[i + 2]!,
        });
        worst = Math.max(worst, Math.abs(p.x - q.x), Math.abs(p.y - q.y), Math.abs(p.z - q.z));
      }
    });
    expect(feet).toBe(6);
    expect(worst).toBeLessThan(1e-15);
  });

  it("fits the subtalar ragdoll's bodies (so the bones, not the capsules, are drawn there)", () => {
    const subtalarLayout: SimLayout = {
      dt: 0.002,
      config: {
        pelvis: 'free',
        preset: 'seed',
        activationDynamics: true,
        muscleModel: 'thelen',
        feet: 'subtalar',
      },
      bodies: SUBTALAR_BODIES.map((name) => ({ name, shapes: [] })),
      muscles: [],
      pointFirst: [],
      pointCapacity: [],
      coordinates: [],
      groundHeight: 0,
    };
    expect(onSubtalarFeet(subtalarLayout.bodies)).toBe(true);
    expect(bonesFit(asset, subtalarLayout)).toBe(false);
    expect(bonesFit(moved, subtalarLayout)).toBe(true);
    expect(onSubtalarFeet(hinge.bodies)).toBe(false);
  });
});
