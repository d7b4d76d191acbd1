import * as THREE from 'three';
import { describe, expect, it } from 'vitest';
import { BODY_STRIDE, type SimLayout } from '../../../src/host/protocol.ts';
import { capsuleGeometry, poseBodyGeometry } from '../../../src/ui/scene/bodies.ts';

const layout: SimLayout = {
  dt: 0.002,
  config: { pelvis: 'fixed', preset: 'seed', activationDynamics: true, muscleModel: 'thelen' },
  bodies: [
    { name: 'a', shapes: [{ kind: 'capsule', from: [0, 0, 0], to: [0, -0.4, 0.1], radius: 0.05 }] },
    {
      name: 'b',
      shapes: [
        { kind: 'box', center: [0.05, 0, 0], halfExtents: [0.1, 0.02, 0.05] },
        { kind: 'ball', center: [0, 0.1, 0], radius: 0.08 },
      ],
    },
  ],
  muscles: [],
  pointFirst: [],
  pointCapacity: [],
  coordinates: [],
  groundHeight: null,
};

describe('bones in one mesh', () => {
  const bones = capsuleGeometry(layout);

  it('keeps each body a contiguous vertex range and indexes only its own vertices', () => {
    expect(bones.first[0]).toBe(0);
    expect(bones.first[2]).toBe(bones.positions.length / 3);
    expect(bones.first[1]).toBeGreaterThan(0);
    expect(bones.first[1]).toBeLessThan(bones.first[2]!);
    expect(Math.max(...bones.index)).toBe(bones.first[2]! - 1);
    // Every triangle lies within one body.
    for (let t = 0; t < bones.index.length; t += 3) {
      const body = (v: number) => (v < bones.first[1]! ? 0 : 1);
      expect(body(bones.index[t + 1]!)).toBe(body(bones.index[t]!));
      expect(body(bones.index[t + 2]!)).toBe(body(bones.index[t]!));
    }
  });

  it('poses vertices and normals as three.js applies each body transform', () => {
    const frame = new Float32Array(BODY_STRIDE * 2);
    const qa = new THREE.Quaternion().setFromEuler(new THREE.Euler(0.3, -1.1, 0.7));
    const qb = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(1, 2, -0.5).normalize(), 2.4);
    frame.set([0.1, 0.9, -0.2, qa.x, qa.y, qa.z, qa.w], 0);
    frame.set([-0.3, 0.2, 0.5, qb.x, qb.y, qb.z, qb.w], BODY_STRIDE);
    const positions = new Float32Array(bones.positions.length);
    const normals = new Float32Array(bones.normals.length);
    poseBodyGeometry(bones, frame, positions, normals);
    const v = new THREE.Vector3();
    for (let k = 0; k < positions.length / 3; k++) {
      const b = k < bones.first[1]! ? 0 : 1;
      const q = b === 0 ? qa : qb;
      const o = BODY_STRIDE * b;
      v.fromArray(bones.positions, 3 * k)
        .applyQuaternion(q)
        .add(new THREE.Vector3(frame[o]!, frame[o + 1]!, frame[o + 2]!));
      expect(positions[3 * k]).toBeCloseTo(v.x, 5);
      expect(positions[3 * k + 1]).toBeCloseTo(v.y, 5);
      expect(positions[3 * k + 2]).toBeCloseTo(v.z, 5);
      v.fromArray(bones.normals, 3 * k).applyQuaternion(q);
      expect(normals[3 * k]).toBeCloseTo(v.x, 5);
      expect(normals[3 * k + 1]).toBeCloseTo(v.y, 5);
      expect(normals[3 * k + 2]).toBeCloseTo(v.z, 5);
    }
  });

  it('draws the capsule along its contact axis, thinner than the contact shape', () => {
    // Body a's vertices (body frame) span the axis from (0, 0, 0) to (0, -0.4, 0.1) plus the bone's radius.
    const n = bones.first[1]!;
    let minY = Number.POSITIVE_INFINITY;
    let maxR = 0;
    const axis = new THREE.Vector3(0, -0.4, 0.1).normalize();
    const p = new THREE.Vector3();
    for (let k = 0; k < n; k++) {
      p.fromArray(bones.positions, 3 * k);
      minY = Math.min(minY, p.y);
      const along = p.dot(axis);
      maxR = Math.max(maxR, p.clone().sub(axis.clone().multiplyScalar(along)).length());
    }
    expect(minY).toBeLessThan(-0.4);
    expect(maxR).toBeLessThan(0.05);
    expect(maxR).toBeGreaterThan(0.01);
  });
});

describe('shadow casters', () => {
  it('cut balls 8 x 4 (48 triangles, 100 drawn), the other shapes as drawn, every vertex on its surface', () => {
    const ball: SimLayout = {
      ...layout,
      bodies: [{ name: 'b', shapes: [{ kind: 'ball', center: [0, 0.1, 0], radius: 0.08 }] }],
    };
    expect(capsuleGeometry(ball).index.length / 3).toBe(100);
    const caster = capsuleGeometry(ball, true);
    expect(caster.index.length / 3).toBe(48);
    const p = caster.positions;
    // Drawn at 0.45 of the contact radius.
    for (let k = 0; k < p.length; k += 3)
      expect(Math.hypot(p[k]!, p[k + 1]! - 0.1, p[k + 2]!)).toBeCloseTo(0.45 * 0.08, 6);
    expect(capsuleGeometry(layout, true).index.length - capsuleGeometry(layout).index.length).toBe(
      3 * (48 - 100),
    );
  });
});
