import { describe, expect, it } from 'vitest';
import { forwardKinematics } from '../../../src/model/kinematics/forward.ts';
import { packBodyPoses, packCoordinates } from '../../../src/model/kinematics/packed.ts';
import { compilePaths } from '../../../src/model/path/compiled.ts';
import { mtuLength } from '../../../src/model/path/geometry.ts';
import { pathTables } from '../../../src/model/path/tables.ts';
import type { Model, PathPoint } from '../../../src/model/schema.ts';
import { loadRepoModel } from '../../helpers/model.ts';

const repo = loadRepoModel();

/**
 * The repository model with semimem_r on a made-up path: a conditional point between two femur points (out of
 * the path for knee angles below -1, when the femur segment skips it), then a conditional tibia point.
 */
function modelWithFemurDetour(): Model {
  const model = structuredClone(repo) as Model;
  const path: PathPoint[] = [
    { type: 'fixed', name: 'A', body: 'femur_r', location: [0.01, -0.1, 0.02] },
    {
      type: 'conditional',
      name: 'B',
      body: 'femur_r',
      location: [0.03, -0.2, 0.01],
      coordinate: 'knee_angle_r',
      range: [-1, 0],
    },
    { type: 'fixed', name: 'C', body: 'femur_r', location: [0, -0.35, 0] },
    {
      type: 'conditional',
      name: 'D',
      body: 'tibia_r',
      location: [0.01, -0.05, 0],
      coordinate: 'knee_angle_r',
      range: [-0.5, 0.2],
    },
    { type: 'fixed', name: 'E', body: 'tibia_r', location: [0, -0.1, 0.01] },
  ];
  const m = model.muscles.find((x) => x.name === 'semimem_r')!;
  (m as { path: PathPoint[] }).path = path;
  return model;
}

describe('the lean pass (updateLengths)', () => {
  const model = modelWithFemurDetour();
  const bodies = model.bodies.map((b) => b.name);
  const coordinates = model.coordinates.map((c) => c.name);
  const k = model.muscles.findIndex((m) => m.name === 'semimem_r');

  it('places only the points that end a segment across bodies', () => {
    const tables = pathTables(model, bodies, coordinates);
    expect(Array.from(tables.placeable.subarray(tables.first[k]!, tables.first[k]! + 5))).toEqual([
      0, 0, 1, 1, 1,
    ]);
  });

  it('measures segments within one body by their rest lengths, also past a point out of the path', () => {
    const full = compilePaths(model, bodies, coordinates);
    const lean = compilePaths(model, bodies, coordinates);
    const tensions = Float64Array.from(model.muscles, (_, i) => 10 + i);
    for (const [knee, count] of [
      [-1.5, 3],
      [-1.000011, 3],
      [-0.99, 4],
      [-0.6, 4],
      [-0.3, 5],
      [0.1, 4],
    ] as const) {
      const q = { knee_angle_r: knee, hip_flexion_r: 0.3 };
      const poses = packBodyPoses(forwardKinematics(model, q), bodies);
      const qv = packCoordinates(model, q, coordinates);
      full.update(poses, qv);
      lean.updateLengths(poses, qv);
      expect(full.count[k], `knee ${knee}`).toBe(count);
      expect(lean.lengths[k], `knee ${knee}`).toBeCloseTo(full.lengths[k]!, 15);
      expect(lean.lengths[k], `knee ${knee}`).toBeCloseTo(mtuLength(model, 'semimem_r', q), 14);
      const [wf, wl] = [new Float64Array(6 * bodies.length), new Float64Array(6 * bodies.length)];
      full.accumulateWrenches(tensions, wf);
      lean.accumulateWrenches(tensions, wl);
      expect(Array.from(wl)).toEqual(Array.from(wf));
      // Its points, computed on first read, are the full pass's.
      expect(Array.from(lean.points)).toEqual(Array.from(full.points));
    }
  });
});
