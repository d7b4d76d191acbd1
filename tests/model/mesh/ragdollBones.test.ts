// Placing OpenSim meshes on the ragdoll: a model body's mesh rides on its ragdoll body by the spec's offset,
// the torso's meshes above the neck go to the head, arm26's arm is turned and scaled onto the ragdoll's and
// mirrored for the left side.
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import * as m3 from '../../../src/model/math/mat3.ts';
import { IDENTITY_TRANSFORM, inverse, transformPoint } from '../../../src/model/math/transform.ts';
import { norm, vec3 } from '../../../src/model/math/vec3.ts';
import type { AttachedMesh } from '../../../src/model/mesh/attached.ts';
import type { TriMesh } from '../../../src/model/mesh/ops.ts';
import { ragdollBones, rotationBetween } from '../../../src/model/mesh/ragdollBones.ts';
import { parseVtp } from '../../../src/model/mesh/vtp.ts';
import { FOREARM } from '../../../src/model/ragdoll/anthropometry.ts';
import { buildRagdollSpec } from '../../../src/model/ragdoll/spec.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const spec = buildRagdollSpec(loadRepoModel());
const body = (name: string) => spec.bodies.find((b) => b.name === name)!;
let talus: TriMesh;
beforeAll(async () => {
  const file = join(import.meta.dirname, '..', '..', 'fixtures', 'vtp', 'opensim-talus.vtp');
  talus = await parseVtp(new Uint8Array(readFileSync(file)));
});
const on = (modelBody: string, file = 'talus.vtp'): AttachedMesh => ({
  name: `${modelBody}_geom`,
  file,
  scale: [1, 1, 1],
  body: modelBody,
  offset: IDENTITY_TRANSFORM,
});
const point = (m: TriMesh, v: number) =>
  vec3(m.positions[3 * v]!, m.positions[3 * v + 1]!, m.positions[3 * v + 2]!);

describe('ragdollBones', () => {
  it("a mesh on the foot's root (talus) keeps its points; on the calcaneus it moves by the spec's offset", () => {
    const [a, b] = ragdollBones(
      spec,
      [
        { attached: on('talus_r'), mesh: talus },
        { attached: on('calcn_r'), mesh: talus },
      ],
      null,
    );
    expect(a!.body).toBe('foot_r');
    expect(a!.positions).toEqual(talus.positions);
    expect(a!.triangles).toEqual(talus.triangles);
    expect(b!.body).toBe('foot_r');
    const offset = body('foot_r').modelBodies.find((mb) => mb.name === 'calcn_r')!.offset;
    expect(norm(offset.translation)).toBeGreaterThan(0.01);
    for (const v of [0, 50, 98]) {
      const want = transformPoint(offset, point(talus, v));
      const got = point(b!, v);
      expect(got.x).toBeCloseTo(want.x, 15);
      expect(got.y).toBeCloseTo(want.y, 15);
      expect(got.z).toBeCloseTo(want.z, 15);
    }
  });

  it('a scale factor scales the mesh in its frame', () => {
    const [m] = ragdollBones(spec, [{ attached: { ...on('femur_r'), scale: [2, 1, 1] }, mesh: talus }], null);
    expect(m!.positions[0]).toBeCloseTo(2 * talus.positions[0]!, 15);
    expect(m!.positions[1]).toBeCloseTo(talus.positions[1]!, 15);
  });

  it('a torso mesh whose centre is above the neck goes to the head, in the head frame', () => {
    const neck = inverse(body('torso').pose);
    const headOrigin = transformPoint(neck, body('head').pose.translation);
    const high = {
      ...on('torso'),
      offset: { rotation: m3.IDENTITY, translation: vec3(0, headOrigin.y + 0.1, 0) },
    };
    const [low, up] = ragdollBones(
      spec,
      [
        { attached: on('torso'), mesh: talus },
        { attached: high, mesh: talus },
      ],
      null,
    );
    expect(low!.body).toBe('torso');
    expect(up!.body).toBe('head');
    // In the head's frame (the torso's moved to the neck) the mesh sits 0.1 m up, x and z as in the torso.
    expect(up!.positions[1]).toBeCloseTo(talus.positions[1]! + 0.1, 12);
    expect(up!.positions[0]).toBeCloseTo(talus.positions[0]! - headOrigin.x, 12);
  });

  it("arm26's joint centres land on the ragdoll's: shoulder-elbow and elbow-wrist, the left arm mirrored", () => {
    const elbow = vec3(0.0061, -0.2904, -0.0123);
    const wrist = vec3(0.015, -0.24, 0.03);
    // A 'mesh' whose vertices are the joint centres (and one off the line), so their images can be read off.
    const segment = (end: ReturnType<typeof vec3>): TriMesh => ({
      positions: Float64Array.of(0, 0, 0, end.x, end.y, end.z, 0.01, -0.1, 0.02),
      triangles: Uint32Array.of(0, 1, 2),
    });
    const meshes = ragdollBones(spec, [], {
      humerus: [{ attached: on('r_humerus', 'h'), mesh: segment(elbow) }],
      forearm: [{ attached: on('r_ulna_radius_hand', 'f'), mesh: segment(wrist) }],
      elbow,
      wrist,
      girdle: [{ attached: on('base', 'g'), mesh: segment(vec3(0.05, 0, 0.1)) }],
      shoulder: vec3(0.06, 0.01, 0.15),
    });
    expect(meshes.map((m) => m.body)).toEqual([
      ...['humerus_r', 'forearm_r', 'torso'],
      ...['humerus_l', 'forearm_l', 'torso'],
    ]);
    const ragdollElbow = spec.joints.find((j) => j.name === 'elbow_r')!.parentFrame.translation;
    const [hr, fr, gr, hl, fl, gl] = meshes;
    const e = point(hr!, 1);
    expect(e.x).toBeCloseTo(ragdollElbow.x, 14);
    expect(e.y).toBeCloseTo(ragdollElbow.y, 14);
    expect(e.z).toBeCloseTo(ragdollElbow.z, 14);
    const w = point(fr!, 1);
    expect(w.x).toBeCloseTo(0, 14);
    expect(w.y).toBeCloseTo(-FOREARM.length * spec.lengthScale, 14);
    expect(w.z).toBeCloseTo(0, 14);
    // Left = right with z negated, wound the other way.
    // The girdle on the torso: arm26's shoulder centre (scaled with the upper arm about it) on the ragdoll's.
    const shoulder = spec.joints.find((j) => j.name === 'shoulder_r')!.parentFrame.translation;
    const scale = norm(ragdollElbow) / norm(elbow);
    const g = point(gr!, 1);
    expect(g.x).toBeCloseTo(shoulder.x + scale * (0.05 - 0.06), 14);
    expect(g.y).toBeCloseTo(shoulder.y + scale * (0 - 0.01), 14);
    expect(g.z).toBeCloseTo(shoulder.z + scale * (0.1 - 0.15), 14);
    const pairs: [TriMesh, TriMesh][] = [
      [hr!, hl!],
      [fr!, fl!],
      [gr!, gl!],
    ];
    for (const [r, l] of pairs) {
      for (let k = 0; k < 9; k++)
        expect(l.positions[k]! + 0).toBe((k % 3 === 2 ? -r.positions[k]! : r.positions[k]!) + 0);
      expect([...l.triangles]).toEqual([0, 2, 1]);
    }
  });

  it('rotationBetween takes one direction onto another, also the opposite one', () => {
    const a = vec3(0.6, 0.8, 0);
    for (const b of [vec3(0, 0, 1), vec3(-0.6, -0.8, 0), vec3(0.6, 0.8, 0)]) {
      const r = m3.apply(rotationBetween(a, b), a);
      expect(r.x).toBeCloseTo(b.x, 14);
      expect(r.y).toBeCloseTo(b.y, 14);
      expect(r.z).toBeCloseTo(b.z, 14);
    }
  });
});
