import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { forwardKinematics } from '../../../src/model/kinematics/forward.ts';
import { packBodyPoses, packCoordinates } from '../../../src/model/kinematics/packed.ts';
import * as m3 from '../../../src/model/math/mat3.ts';
import { compilePaths } from '../../../src/model/path/compiled.ts';
import { lengtheningSpeed, mtuLength, musclePath } from '../../../src/model/path/geometry.ts';
import { coordinatesArb as coordinatesOf, posesArb as posesOf, unit } from '../../helpers/arbitraries.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const model = loadRepoModel();
// Deliberately not the model's orders: the physics engine picks its own.
const bodies = model.bodies.map((b) => b.name).reverse();
const coordinates = model.coordinates.map((c) => c.name).sort();

/** Independent body poses, as a physics engine might report them (not from forward kinematics), a metre up. */
const posesArb = posesOf(
  bodies,
  fc.tuple(unit, unit, unit).map(([x, y, z]) => ({ x, y: y + 1, z })),
);
const coordinatesArb = coordinatesOf(model);

describe('compilePaths equals the readable path API', () => {
  const paths = compilePaths(model, bodies, coordinates);

  it('for random body poses and coordinates: points, bodies, counts and lengths', () => {
    fc.assert(
      fc.property(posesArb, coordinatesArb, (poses, q) => {
        paths.update(packBodyPoses(poses, bodies), packCoordinates(model, q, coordinates));
        model.muscles.forEach((m, k) => {
          const expected = musclePath(model, m, poses, q);
          expect(paths.count[k], m.name).toBe(expected.length);
          let length = 0;
          expected.forEach((p, i) => {
            const slot = paths.first[k]! + i;
            expect(paths.points[3 * slot]!).toBeCloseTo(p.location.x, 12);
            expect(paths.points[3 * slot + 1]!).toBeCloseTo(p.location.y, 12);
            expect(paths.points[3 * slot + 2]!).toBeCloseTo(p.location.z, 12);
            expect(bodies[paths.pointBody[slot]!]).toBe(p.body);
            expect(m.path[paths.pointIndex[slot]!]!.name).toBe(p.name);
            if (i > 0) {
              const a = expected[i - 1]!.location;
              length += Math.hypot(p.location.x - a.x, p.location.y - a.y, p.location.z - a.z);
            }
          });
          expect(paths.lengths[k]!).toBeCloseTo(length, 12);
        });
      }),
      { seed: 2392, numRuns: 40 },
    );
  });

  it('for forward-kinematics poses: lengths are mtuLength', () => {
    fc.assert(
      fc.property(coordinatesArb, (q) => {
        paths.update(
          packBodyPoses(forwardKinematics(model, q), bodies),
          packCoordinates(model, q, coordinates),
        );
        model.muscles.forEach((m, k) => {
          expect(paths.lengths[k]!, m.name).toBeCloseTo(mtuLength(model, m, q), 13);
        });
      }),
      { seed: 7, numRuns: 20 },
    );
  });
});

/** Body origin velocities and angular velocities of forward kinematics along q + t qdot (central difference). */
function bodyVelocities(q: Record<string, number>, qdot: Record<string, number>): Float64Array {
  const h = 1e-6;
  const at = (t: number) =>
    forwardKinematics(
      model,
      Object.fromEntries(Object.entries(q).map(([c, v]) => [c, v + t * (qdot[c] ?? 0)])),
    );
  const plus = at(h);
  const minus = at(-h);
  const now = at(0);
  const out = new Float64Array(6 * bodies.length);
  bodies.forEach((b, i) => {
    const p = plus[b]!;
    const n = minus[b]!;
    out[6 * i] = (p.translation.x - n.translation.x) / (2 * h);
    out[6 * i + 1] = (p.translation.y - n.translation.y) / (2 * h);
    out[6 * i + 2] = (p.translation.z - n.translation.z) / (2 * h);
    // [ω]x = dR/dt R^T
    const dR = p.rotation.map((v, j) => (v - n.rotation[j]!) / (2 * h)) as unknown as m3.Mat3;
    const W = m3.multiply(dR, m3.transpose(now[b]!.rotation));
    out[6 * i + 3] = (W[7] - W[5]) / 2;
    out[6 * i + 4] = (W[2] - W[6]) / 2;
    out[6 * i + 5] = (W[3] - W[1]) / 2;
  });
  return out;
}

describe('compiled speeds and wrenches', () => {
  const paths = compilePaths(model, bodies, coordinates);
  const q = {
    hip_flexion_r: 0.5,
    hip_adduction_l: -0.2,
    knee_angle_r: -1.3,
    knee_angle_l: -0.4,
    ankle_angle_r: 0.2,
  };
  const qdot = {
    hip_flexion_r: 1.2,
    hip_adduction_l: 0.7,
    knee_angle_r: -2.5,
    knee_angle_l: 1.5,
    pelvis_tilt: 0.4,
  };
  const velocities = bodyVelocities(q, qdot);
  paths.update(packBodyPoses(forwardKinematics(model, q), bodies), packCoordinates(model, q, coordinates));
  const speeds: Record<string, number> = qdot;
  paths.updateSpeeds(
    velocities,
    Float64Array.from(coordinates, (c) => speeds[c] ?? 0),
  );

  it('lengthening speeds match lengtheningSpeed, moving points included', () => {
    model.muscles.forEach((m, k) => {
      expect(paths.speeds[k]!, m.name).toBeCloseTo(lengtheningSpeed(model, m, q, qdot), 7);
    });
  });

  it('body wrenches sum the point forces and do power -T dL/dt (muscles without moving points)', () => {
    const movesInBody = (m: (typeof model.muscles)[number]) => m.path.some((p) => p.type === 'moving');
    const tensions = Float64Array.from(model.muscles, (m, k) => (movesInBody(m) ? 0 : 10 + k));
    const wrenches = new Float64Array(6 * bodies.length);
    paths.accumulateWrenches(tensions, wrenches);
    let power = 0;
    let expectedPower = 0;
    let fx = 0;
    let pointFx = 0;
    bodies.forEach((_, b) => {
      for (let j = 0; j < 6; j++) power += wrenches[6 * b + j]! * velocities[6 * b + j]!;
      fx += wrenches[6 * b]!;
    });
    model.muscles.forEach((_, k) => {
      expectedPower -= tensions[k]! * paths.speeds[k]!;
      for (let s = paths.first[k]!; s < paths.first[k]! + paths.count[k]!; s++) {
        pointFx += tensions[k]! * paths.directions[3 * s]!;
      }
    });
    expect(Math.abs(expectedPower)).toBeGreaterThan(1);
    expect(power).toBeCloseTo(expectedPower, 5);
    expect(fx).toBeCloseTo(pointFx, 10);
    // Forces inside one muscle cancel overall: a muscle pulls its ends together, so the total is zero.
    expect(Math.abs(fx)).toBeLessThan(1e-9);
  });

  it('with moving points: wrenches plus generalized forces do power -T dL/dt', () => {
    const tensions = Float64Array.from(model.muscles, (_, k) => 10 + k);
    const wrenches = new Float64Array(6 * bodies.length);
    const generalized = new Float64Array(coordinates.length);
    paths.accumulateWrenches(tensions, wrenches);
    paths.accumulateGeneralizedForces(tensions, generalized);
    let power = 0;
    for (let i = 0; i < wrenches.length; i++) power += wrenches[i]! * velocities[i]!;
    let slidingPower = 0;
    coordinates.forEach((c, i) => {
      slidingPower += generalized[i]! * (speeds[c] ?? 0);
    });
    let expectedPower = 0;
    model.muscles.forEach((_, k) => {
      expectedPower -= tensions[k]! * paths.speeds[k]!;
    });
    // The quadriceps' moving insertions do work as the knees turn.
    expect(Math.abs(slidingPower)).toBeGreaterThan(1);
    expect(power + slidingPower).toBeCloseTo(expectedPower, 5);
  });

  it('refuses bodies or coordinates it was not told about, and updates before speeds', () => {
    expect(() => compilePaths(model, bodies.slice(1), coordinates)).toThrow(/not in bodyOrder/);
    expect(() => compilePaths(model, bodies, ['hip_flexion_r'])).toThrow(/not in coordinateOrder/);
    const fresh = compilePaths(model, bodies, coordinates);
    expect(() => fresh.updateSpeeds(velocities, new Float64Array(coordinates.length))).toThrow(
      /before update/,
    );
    expect(() => fresh.update(new Float64Array(3), new Float64Array(coordinates.length))).toThrow(/needs/);
  });
});

describe('updateLengths (the physics step)', () => {
  const full = compilePaths(model, bodies, coordinates);
  const lean = compilePaths(model, bodies, coordinates);
  const tensions = Float64Array.from(model.muscles, (_, k) => 10 + k);

  it('gives the lengths, wrenches and generalized forces of update(), and its points when read', () => {
    fc.assert(
      fc.property(posesArb, coordinatesArb, (poses, q) => {
        const bodyPoses = packBodyPoses(poses, bodies);
        const qv = packCoordinates(model, q, coordinates);
        full.update(bodyPoses, qv);
        lean.updateLengths(bodyPoses, qv);
        model.muscles.forEach((m, k) => {
          // Segments within one body from their body-frame ends: the same length up to rounding.
          expect(lean.lengths[k]!, m.name).toBeCloseTo(full.lengths[k]!, 13);
        });
        const wf = new Float64Array(6 * bodies.length);
        const wl = new Float64Array(6 * bodies.length);
        full.accumulateWrenches(tensions, wf);
        lean.accumulateWrenches(tensions, wl);
        expect(Array.from(wl)).toEqual(Array.from(wf));
        const gf = new Float64Array(coordinates.length);
        const gl = new Float64Array(coordinates.length);
        full.accumulateGeneralizedForces(tensions, gf);
        lean.accumulateGeneralizedForces(tensions, gl);
        expect(Array.from(gl)).toEqual(Array.from(gf));
        expect(Array.from(lean.points)).toEqual(Array.from(full.points));
        expect(Array.from(lean.directions)).toEqual(Array.from(full.directions));
        expect(Array.from(lean.count)).toEqual(Array.from(full.count));
        // Reading the points leaves the lean lengths alone.
        model.muscles.forEach((_, k) => {
          expect(lean.lengths[k]!).toBeCloseTo(full.lengths[k]!, 13);
        });
      }),
      { seed: 92, numRuns: 30 },
    );
  });
});
