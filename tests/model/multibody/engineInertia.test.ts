// The engine's principal moments: a moment of zero (which Rapier would take as infinite) becomes a point mass's
// of MIN_GYRATION, the others stay as the model gives them.
import { describe, expect, it } from 'vitest';
import { engineMoments, MIN_GYRATION } from '../../../src/model/multibody/engineInertia.ts';

describe('engine principal moments', () => {
  it("raises moments of zero to a point mass's and keeps the others", () => {
    const floor = 0.186 * MIN_GYRATION * MIN_GYRATION;
    // leg6dof9musc's toes: 0, 0, 9.0e-4 kg m^2.
    expect(engineMoments(0.186, { x: 0, y: 0, z: 9.0462e-4 })).toEqual({ x: floor, y: floor, z: 9.0462e-4 });
    expect(engineMoments(2, { x: 0.03, y: 0.01, z: 0.025 })).toEqual({ x: 0.03, y: 0.01, z: 0.025 });
    // A moment just below the floor is raised to it; the floor scales with the mass.
    expect(engineMoments(4, { x: 3.9e-6, y: 4e-6, z: 1 })).toEqual({ x: 4e-6, y: 4e-6, z: 1 });
  });
});
