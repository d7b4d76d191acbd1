// WrappedPath's warm start (WrappedPathOptions.warmStart, cylinder.ts CylinderWarmStart) against OpenSim's cold
// start, which tests/opensim/wrap.test.ts matches to 6e-15: Rajagopal 2016 (Moco's subject_walk_scaled) swung
// through a step-like motion of both legs in 2 ms steps, every wrapping muscle compiled twice. The first pose
// has nothing to start from, so it is the cold start's; afterwards the lengths and the unit-tension forces stay
// within the refinement's tolerance of the cold start's (measured worst: 1.11e-4 m, unit force components
// 3.5e-3), the same wraps engaged.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../../../src/model/kinematics/forward.ts';
import { POSE_STRIDE } from '../../../../src/model/kinematics/layout.ts';
import { coordinateVector, kinematicTree } from '../../../../src/model/kinematics/tree.ts';
import { parseAnyModel } from '../../../../src/model/load.ts';
import { sin } from '../../../../src/model/math/libm.ts';
import { fromMat3 } from '../../../../src/model/math/quat.ts';
import { compilePaths } from '../../../../src/model/path/compiled.ts';

const file = fileURLToPath(
  new URL('../../../fixtures/opensim/models/subject_walk_scaled.json', import.meta.url),
);
const load = () => parseAnyModel(JSON.parse(readFileSync(file, 'utf8')));

describe('WrappedPath warm start', () => {
  it('keeps a walk-like motion within 0.15 mm and 4e-3 of the cold start, and starts as it', () => {
    const model = load();
    const tree = kinematicTree(model);
    const bodies = tree.bodies.slice(1);
    const cold = compilePaths(load(), bodies, tree.coordinates);
    const warm = compilePaths(model, bodies, tree.coordinates, { warmStart: true });
    const packed = new Float64Array(POSE_STRIDE * bodies.length);
    const worst = { length: 0, direction: 0, differing: 0, first: 0, counts: 0 };
    const wrapping = model.muscles.flatMap((m, k) => (m.wraps?.length ? [k] : []));
    for (let step = 0; step < 300; step++) {
      const t = step * 0.002;
      // One leg swings forward as the other goes back, knees and ankles flexing: 0.6 s of a 1.2 s stride.
      const phase = sin(2 * Math.PI * (t / 1.2));
      const q = coordinateVector(tree, {
        hip_flexion_r: 0.4 * phase,
        hip_flexion_l: -0.4 * phase,
        knee_angle_r: -0.6 - 0.5 * phase,
        knee_angle_l: -0.6 + 0.5 * phase,
        ankle_angle_r: 0.2 * phase,
        ankle_angle_l: -0.2 * phase,
      });
      const frames = solveTree(tree, q);
      bodies.forEach((_, i) => {
        const f = frames.bodies[i + 1]!;
        const r = fromMat3(f.rotation);
        packed.set([f.translation.x, f.translation.y, f.translation.z, r.x, r.y, r.z, r.w], POSE_STRIDE * i);
      });
      cold.update(packed, q);
      warm.update(packed, q);
      for (const k of wrapping) {
        const dl = Math.abs(warm.lengths[k]! - cold.lengths[k]!);
        if (step === 0) worst.first = Math.max(worst.first, dl);
        worst.length = Math.max(worst.length, dl);
        if (dl > 0) worst.differing++;
        if (warm.count[k] !== cold.count[k]) worst.counts++;
        // Tangent points may lie centimetres apart along a nearly straight segment, where tangency hardly
        // constrains them; the force directions they give stay close.
        for (let i = 3 * warm.first[k]!, end = i + 3 * warm.count[k]!; i < end; i++)
          worst.direction = Math.max(worst.direction, Math.abs(warm.directions[i]! - cold.directions[i]!));
      }
    }
    expect(worst.first).toBe(0);
    expect(worst.counts).toBe(0);
    // It does start elsewhere (the gastrocnemii's two refined wraps), within the refinement's tolerance.
    expect(worst.differing).toBeGreaterThan(0);
    expect(worst.length).toBeLessThan(1.5e-4);
    expect(worst.direction).toBeLessThan(4e-3);
  });
});
