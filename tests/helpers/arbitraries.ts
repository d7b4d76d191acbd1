// fast-check arbitraries the path tests share: random unit rotations, independent body poses (as a physics engine
// might report them, not from forward kinematics) and coordinates within their ranges.
import fc from 'fast-check';
import * as quat from '../../src/model/math/quat.ts';
import type { Transform } from '../../src/model/math/transform.ts';
import type { Vec3 } from '../../src/model/math/vec3.ts';
import type { Model } from '../../src/model/schema.ts';

export const unit = fc.double({ min: -1, max: 1, noNaN: true });

/** A unit quaternion, away from the zero vector before it is normalised. */
export const rotationArb = fc
  .tuple(unit, unit, unit, unit)
  .filter((v) => Math.hypot(...v) > 0.1)
  .map(([x, y, z, w]) => quat.normalize({ x, y, z, w }));

/** A translation in the unit cube. */
export const translationArb: fc.Arbitrary<Vec3> = fc
  .tuple(unit, unit, unit)
  .map(([x, y, z]) => ({ x, y, z }));

/** One independent pose per named body. */
export function posesArb(
  bodies: readonly string[],
  translation: fc.Arbitrary<Vec3> = translationArb,
): fc.Arbitrary<Record<string, Transform>> {
  return fc.tuple(...bodies.map(() => fc.tuple(rotationArb, translation))).map((list) => {
    const poses: Record<string, Transform> = {};
    list.forEach(([r, t], i) => {
      poses[bodies[i]!] = { rotation: quat.toMat3(r), translation: t };
    });
    return poses;
  });
}

/** Every coordinate of the model within its range. */
export function coordinatesArb(model: Model): fc.Arbitrary<Record<string, number>> {
  return fc.record(
    Object.fromEntries(
      model.coordinates.map((c) => [c.name, fc.double({ min: c.range[0], max: c.range[1], noNaN: true })]),
    ) as Record<string, fc.Arbitrary<number>>,
  );
}
