// The engine's principal moments: a moment of zero (which Rapier would take as infinite) or below that of a
// radius of gyration of MIN_GYRATION becomes that, the others stay as the model gives them.
import { describe, expect, it } from 'vitest';
import { engineMoments, MIN_GYRATION } from '../../../src/model/multibody/engineInertia.ts';

describe('engine principal moments', () => {
  it('raises moments of zero to the floor and keeps the others', () => {
    const floor = 0.186 * MIN_GYRATION * MIN_GYRATION;
    // leg6dof9musc's toes: 0, 0, 9.0e-4 kg m^2.
    expect(engineMoments(0.186, { x: 0, y: 0, z: 9.0462e-4 })).toEqual({ x: floor, y: floor, z: 9.0462e-4 });
    expect(engineMoments(2, { x: 0.03, y: 0.01, z: 0.025 })).toEqual({ x: 0.03, y: 0.01, z: 0.025 });
    // A moment just below the floor (4e-4 kg m^2 for 4 kg) is raised to it, one at it is kept.
    const f4 = 4 * MIN_GYRATION * MIN_GYRATION;
    expect(engineMoments(4, { x: 0.99 * f4, y: f4, z: 1 })).toEqual({ x: f4, y: f4, z: 1 });
    expect(MIN_GYRATION).toBe(0.01);
  });
});
