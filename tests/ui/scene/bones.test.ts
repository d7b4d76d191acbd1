// The bones file's meshes as the bodies' drawn geometry: grouped by the layout's bodies, normals computed,
// posed with the bodies.
import { describe, expect, it } from 'vitest';
import { BODY_STRIDE, type SimLayout } from '../../../src/host/protocol.ts';
import type { BoneAsset } from '../../../src/model/mesh/boneAsset.ts';
import { poseBodyGeometry } from '../../../src/ui/scene/bodies.ts';
import { boneGeometryOf, bonesFit } from '../../../src/ui/scene/bones.ts';

const layout: SimLayout = {
  dt: 0.002,
  config: { pelvis: 'fixed', preset: 'seed', activationDynamics: true, muscleModel: 'thelen' },
  bodies: [
    { name: 'pelvis', shapes: [] },
    { name: 'femur_r', shapes: [] },
  ],
  muscles: [],
  pointFirst: [],
  pointCapacity: [],
  coordinates: [],
  groundHeight: null,
};

// A tetrahedron (outward-wound) on each body, one on a body the layout lacks.
const tetra = (dx: number) => ({
  positions: Float64Array.of(dx, 0, 0, dx + 1, 0, 0, dx, 1, 0, dx, 0, 1),
  triangles: Uint32Array.of(0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3),
});
const asset: BoneAsset = {
  credit: '',
  license: '',
  meshes: [
    { name: 'femur.vtp', body: 'femur_r', ...tetra(5) },
    { name: 'arm.vtp', body: 'humerus_r', ...tetra(9) },
    { name: 'pelvis.vtp', body: 'pelvis', ...tetra(0) },
    { name: 'sacrum.vtp', body: 'pelvis', ...tetra(2) },
  ],
};

describe('boneGeometryOf', () => {
  const g = boneGeometryOf(asset, layout);

  it("puts each body's meshes in its vertex range, in layout order, leaving out bodies the layout lacks", () => {
    expect([...g.first]).toEqual([0, 8, 12]);
    expect(g.index.length).toBe(3 * 4 * 3);
    // The pelvis's two meshes first (their own vertices, indices shifted), then the femur's.
    expect(g.positions[0]).toBe(0);
    expect(g.positions[3 * 4]).toBe(2);
    expect(g.positions[3 * 8]).toBe(5);
    expect(g.index[12]).toBe(4);
    expect(g.index[24]).toBe(8);
  });

  it('computes unit normals facing out of each mesh', () => {
    for (let v = 0; v < 12; v++) {
      const n = g.normals.subarray(3 * v, 3 * v + 3);
      expect(Math.hypot(n[0]!, n[1]!, n[2]!)).toBeCloseTo(1, 6);
    }
    // The corner at the tetrahedron's right angle looks away from the others: along -(1, 1, 1).
    expect(g.normals[0]).toBeCloseTo(-1 / Math.sqrt(3), 6);
    expect(g.normals[1]).toBeCloseTo(-1 / Math.sqrt(3), 6);
  });

  it('moves with its body when posed', () => {
    const bodies = new Float32Array(2 * BODY_STRIDE);
    // Pelvis at rest; the femur moved up by 1 (identity quaternion w = 1).
    bodies[6] = 1;
    bodies[BODY_STRIDE + 1] = 1;
    bodies[BODY_STRIDE + 6] = 1;
    const positions = new Float32Array(g.positions.length);
    const normals = new Float32Array(g.normals.length);
    poseBodyGeometry(g, bodies, positions, normals);
    expect(positions[3 * 8]).toBe(5);
    expect(positions[3 * 8 + 1]).toBe(1);
    expect(positions[1]).toBe(0);
  });
});

describe('bonesFit', () => {
  it('fits a layout whose every body carries bones, not one with a body the file does not know', () => {
    expect(bonesFit(asset, layout)).toBe(true);
    const other = { ...layout, bodies: [...layout.bodies, { name: 'r_ulna_radius_hand', shapes: [] }] };
    expect(bonesFit(asset, other)).toBe(false);
    expect(bonesFit(asset, { ...layout, bodies: [] })).toBe(false);
  });
});
