// The bones file: a round trip at the precision its 16-bit positions give, its refusals, and the shipped
// public/bones.bin (every ragdoll body carries bones where the ragdoll's joints are).
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { inverse, transformPoint } from '../../../src/model/math/transform.ts';
import {
  BoneAssetError,
  decodeBoneAsset,
  encodeBoneAsset,
  quantisationError,
} from '../../../src/model/mesh/boneAsset.ts';
import { bounds, type TriMesh } from '../../../src/model/mesh/ops.ts';
import { parseVtp } from '../../../src/model/mesh/vtp.ts';
import { buildRagdollSpec, RAGDOLL_BODIES } from '../../../src/model/ragdoll/spec.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const ROOT = join(import.meta.dirname, '..', '..', '..');
let talus: TriMesh;
beforeAll(async () => {
  talus = await parseVtp(
    new Uint8Array(readFileSync(join(ROOT, 'tests', 'fixtures', 'vtp', 'opensim-talus.vtp'))),
  );
});

describe('encodeBoneAsset / decodeBoneAsset', () => {
  it('round-trips a real mesh: triangles exactly, positions within half a 16-bit step of its box', () => {
    const bytes = encodeBoneAsset({
      credit: 'c',
      license: 'l',
      meshes: [{ name: 'talus.vtp', body: 'foot_r', ...talus }],
    });
    const back = decodeBoneAsset(bytes);
    expect(back.credit).toBe('c');
    expect(back.license).toBe('l');
    const m = back.meshes[0]!;
    expect(m.name).toBe('talus.vtp');
    expect(m.body).toBe('foot_r');
    expect(m.triangles).toEqual(talus.triangles);
    const b = bounds(talus.positions);
    let worst = 0;
    for (let k = 0; k < talus.positions.length; k++) {
      const a = k % 3;
      const err = Math.abs(m.positions[k]! - talus.positions[k]!);
      expect(err).toBeLessThanOrEqual(quantisationError(b.max[a]! - b.min[a]!) * (1 + 1e-9));
      worst = Math.max(worst, err);
    }
    // 4.6 cm at most across: under half a micrometre.
    expect(worst).toBeLessThan(4e-7);
    // 6 bytes a vertex and 2 an index, plus the header.
    expect(bytes.length).toBeLessThan(6 * 99 + 2 * 582 + 400);
  });

  it('32-bit indices past 65536 vertices', () => {
    const n = 70_000;
    const positions = new Float64Array(3 * n).map((_, k) => k % 7);
    const triangles = Uint32Array.of(0, 1, n - 1);
    const back = decodeBoneAsset(
      encodeBoneAsset({
        credit: '',
        license: '',
        meshes: [{ name: 'big', body: 'torso', positions, triangles }],
      }),
    );
    expect(back.meshes[0]!.triangles).toEqual(triangles);
  });

  it('refuses what is not a bones file, or a broken one, saying what is wrong', () => {
    const good = encodeBoneAsset({
      credit: '',
      license: '',
      meshes: [{ name: 't', body: 'foot_r', ...talus }],
    });
    expect(() => decodeBoneAsset(new TextEncoder().encode('<html>'))).toThrow(/does not start with MPBONES1/);
    expect(() => decodeBoneAsset(good.subarray(0, 40))).toThrow(BoneAssetError);
    expect(() => decodeBoneAsset(good.subarray(0, good.length - 10))).toThrow(
      /mesh 0 \(t\): its arrays run past/,
    );
    const bad = good.slice();
    // The last index (16 bits) past the 99 vertices.
    new DataView(bad.buffer).setUint16(bad.length - 2, 500, true);
    expect(() => decodeBoneAsset(bad)).toThrow(/triangle corner 581 is vertex 500 of 99/);
  });
});

describe.each(['bones.bin', 'bones-software.bin'])('public/%s', (file) => {
  const asset = decodeBoneAsset(new Uint8Array(readFileSync(join(ROOT, 'public', file))));
  const spec = buildRagdollSpec(loadRepoModel());
  const on = (body: string) => asset.meshes.filter((m) => m.body === body);
  const box = (body: string) => bounds(Float64Array.from(on(body).flatMap((m) => [...m.positions])));

  it("carries the meshes' credit and licence", () => {
    expect(asset.credit).toContain('Bone geometry from the OpenSim models (gait2392: Delp et al. 1990');
    expect(asset.credit).toContain('arm26');
    expect(asset.license).toContain('Creative Commons Attribution 3.0');
  });

  it('has bones on every one of the 13 bodies and on no other', () => {
    expect(new Set(asset.meshes.map((m) => m.body))).toEqual(new Set(RAGDOLL_BODIES));
    expect(
      on('head')
        .map((m) => m.name)
        .sort(),
    ).toEqual(['hat_jaw.vtp', 'hat_skull.vtp']);
    expect(
      on('torso')
        .map((m) => m.name)
        .sort(),
    ).toEqual([
      ...['ground_r_clavicle.vtp', 'ground_r_clavicle.vtp', 'ground_r_scapula.vtp', 'ground_r_scapula.vtp'],
      ...['hat_ribs.vtp', 'hat_spine.vtp'],
    ]);
    expect(
      on('foot_r')
        .map((m) => m.name)
        .sort(),
    ).toEqual(['bofoot.vtp', 'foot.vtp', 'talus.vtp']);
  });

  it("each long bone spans its joint centres: the femur from hip to knee, the arms as the ragdoll's", () => {
    for (const side of ['r', 'l'] as const) {
      // In the femur's frame the hip is at the origin and the knee about 0.4 m below (gait2392's femur).
      const femurPose = spec.bodies.find((b) => b.name === `femur_${side}`)!.pose;
      const knee = transformPoint(
        inverse(femurPose),
        spec.bodies.find((b) => b.name === `tibia_${side}`)!.pose.translation,
      );
      const femur = box(`femur_${side}`);
      expect(femur.max[1]).toBeGreaterThan(0);
      expect(femur.min[1]).toBeLessThan(knee.y);
      expect(femur.min[1]).toBeGreaterThan(knee.y - 0.06);
      const elbow = spec.joints.find((j) => j.name === `elbow_${side}`)!.parentFrame.translation;
      const humerus = box(`humerus_${side}`);
      expect(humerus.min[1]).toBeLessThan(elbow.y);
      expect(humerus.min[1]).toBeGreaterThan(elbow.y - 0.05);
      expect(humerus.max[1]).toBeGreaterThan(0);
    }
  });

  it('the left arm is the right one mirrored', () => {
    for (const part of ['humerus', 'forearm']) {
      const r = box(`${part}_r`);
      const l = box(`${part}_l`);
      for (const a of [0, 1]) {
        expect(l.min[a]).toBeCloseTo(r.min[a]!, 9);
        expect(l.max[a]).toBeCloseTo(r.max[a]!, 9);
      }
      expect(l.min[2]).toBeCloseTo(-r.max[2]!, 9);
      expect(l.max[2]).toBeCloseTo(-r.min[2]!, 9);
    }
  });
});
