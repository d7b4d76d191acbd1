// Coordinates read back from body poses: every free coordinate of gait2354 recovered from the poses its own
// forward kinematics gives, from the previous values (the physics step's case) and from far off; Rajagopal's
// walker knees (fitted on their rotation) and its patellae's dependent coordinates (set by their couplers).
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../../src/model/kinematics/forward.ts';
import { packPoses } from '../../../src/model/kinematics/packed.ts';
import { applyCouplers } from '../../../src/model/kinematics/tree.ts';
import * as m3 from '../../../src/model/math/mat3.ts';
import { vec3 } from '../../../src/model/math/vec3.ts';
import { MultibodyCoordinates, rotationVector } from '../../../src/model/multibody/coordinates.ts';
import { describeMultibody } from '../../../src/model/multibody/description.ts';
import { loadFixtureModel } from '../../helpers/model.ts';

function posesAt(d: ReturnType<typeof describeMultibody>, q: Float64Array): Float64Array {
  return packPoses(solveTree(d.tree, q).bodies.slice(1));
}

/** A seeded generator (mulberry32), so the poses are the same every run. */
function random(seed: number): () => number {
  let a = seed;
  return () => {
    a = (a + 0x6d2b79f5) | 0;
    let t = Math.imul(a ^ (a >>> 15), 1 | a);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

describe('multibody coordinates', () => {
  const model = loadFixtureModel('gait2354_simbody');

  it('recovers every coordinate of a floating gait2354 within 1e-12 from poses near the last ones', () => {
    const d = describeMultibody(model);
    const reader = new MultibodyCoordinates(d);
    const next = random(2354);
    let worst = 0;
    const q = Float64Array.from(d.initial);
    for (let k = 0; k < 40; k++) {
      // A physics step's worth of motion and more: up to 0.05 rad (m) per coordinate.
      for (let i = 0; i < q.length; i++) q[i] = q[i]! + 0.1 * (next() - 0.5);
      reader.update(posesAt(d, q));
      for (let i = 0; i < q.length; i++) worst = Math.max(worst, Math.abs(reader.q[i]! - q[i]!));
    }
    expect(worst).toBeLessThan(1e-12);
  });

  it('recovers poses 0.8 rad from the start, and leaves held coordinates at their values', () => {
    const d = describeMultibody(model, {
      hold: ['pelvis_tx', 'pelvis_ty', 'pelvis_tz', 'pelvis_tilt', 'pelvis_list', 'pelvis_rotation'],
    });
    const next = random(7);
    let worst = 0;
    for (let k = 0; k < 20; k++) {
      const reader = new MultibodyCoordinates(d);
      const q = Float64Array.from(d.initial);
      for (let i = 6; i < q.length; i++) q[i] = q[i]! + 1.6 * (next() - 0.5);
      reader.update(posesAt(d, q));
      for (let i = 0; i < q.length; i++) worst = Math.max(worst, Math.abs(reader.q[i]! - q[i]!));
      for (let i = 0; i < 6; i++) expect(reader.q[i]).toBe(d.initial[i]);
    }
    expect(worst).toBeLessThan(1e-10);
  });

  it("reads subject_walk_scaled's walker knees from the poses and sets its patellae's coordinates by their couplers", () => {
    const walk = loadFixtureModel('subject_walk_scaled');
    const d = describeMultibody(walk);
    const reader = new MultibodyCoordinates(d);
    const next = random(2016);
    const knees = ['knee_angle_r', 'knee_angle_l'].map((n) => d.tree.coordinateIndex.get(n)!);
    let worst = 0;
    const q = Float64Array.from(d.initial);
    for (let k = 0; k < 30; k++) {
      for (let i = 0; i < q.length; i++) if (!d.tree.dependent[i]) q[i] = q[i]! + 0.1 * (next() - 0.5);
      // The knees within their range (0..2.44 rad), where their polynomials are made for.
      for (const c of knees) q[c] = Math.min(2.4, Math.max(0.05, q[c]!));
      applyCouplers(d.tree.couplers, q);
      // The poses the couplers give, the patellae's coordinates scrambled in the reader: it recomputes them.
      for (const c of d.tree.couplers) reader.q[c.dependent] = 5;
      reader.update(posesAt(d, q));
      for (let i = 0; i < q.length; i++) worst = Math.max(worst, Math.abs(reader.q[i]! - q[i]!));
    }
    expect(worst).toBeLessThan(1e-12);
  });

  it('takes the rotation vector of a rotation, through small angles and near a half turn', () => {
    const out = new Float64Array(3);
    for (const angle of [0, 1e-9, 0.3, 2, 3.1]) {
      const axis = vec3(0.48, -0.6, 0.64);
      rotationVector(m3.fromAxisAngle(axis, angle), out);
      expect(Math.abs(out[0]! - 0.48 * angle)).toBeLessThan(1e-14);
      expect(Math.abs(out[1]! + 0.6 * angle)).toBeLessThan(1e-14);
      expect(Math.abs(out[2]! - 0.64 * angle)).toBeLessThan(1e-14);
    }
  });

  it('reads the coordinates back without allocating (heap growth per read near zero)', () => {
    // gait2354 floating (its free pelvis fitted on six coordinates) and subject_walk_scaled (axial joints read
    // directly, walker knees fitted on their rotation, couplers), each between two poses a step apart, so every
    // read takes Gauss-Newton iterations.
    const readers = [model, loadFixtureModel('subject_walk_scaled')].map((m) => {
      const d = describeMultibody(m);
      const next = random(11);
      const q = Float64Array.from(d.initial);
      const a = posesAt(d, q);
      for (let i = 0; i < q.length; i++) if (!d.tree.dependent[i]) q[i] = q[i]! + 0.01 * (next() - 0.5);
      applyCouplers(d.tree.couplers, q);
      return { reader: new MultibodyCoordinates(d), a, b: posesAt(d, q) };
    });
    const round = () => {
      for (const { reader, a, b } of readers) {
        reader.update(a);
        reader.update(b);
      }
    };
    for (let i = 0; i < 3000; i++) round(); // optimized before measuring
    // Heap growth over a burst of rounds in which no collection ran (one that shrank the heap is taken again).
    let bytes = Number.NaN;
    for (let attempt = 0; attempt < 20 && !(bytes >= 0); attempt++) {
      const h0 = process.memoryUsage().heapUsed;
      for (let i = 0; i < 1000; i++) round();
      bytes = (process.memoryUsage().heapUsed - h0) / 1000;
    }
    expect(bytes).toBeGreaterThanOrEqual(0);
    // Before (poseOf, compose, jointTransform, jointRates per fit and iteration) a read of subject_walk_scaled
    // in a ModelSimulation step took about 170 kB; what is left (about 6 kB a round here) is doubles boxed
    // across calls V8 does not inline (libm's cos, sin and atan2, the joints' ScalarFunctions).
    expect(bytes).toBeLessThan(12 * 1024);
  });
});
