// The compiled paths of wrapping muscles (wrapPass.ts) against the readable geometry, which matches OpenSim 4.6
// (tests/opensim/geometryModels.test.ts): lengths, the slots' unit-tension forces as moment arms, and the wrenches
// and moving points' generalized forces that carry those forces to the bodies; arm26 and Rajagopal's
// squatToStand_3dof9musc at the fixture's poses, in its order (a wrap keeps what it found at the pose before).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../../src/model/kinematics/forward.ts';
import { coordinateMotions, pointRate } from '../../../src/model/kinematics/jacobian.ts';
import { POSE_STRIDE, WRENCH_STRIDE } from '../../../src/model/kinematics/layout.ts';
import { coordinateVector, couplingVector, kinematicTree } from '../../../src/model/kinematics/tree.ts';
import { parseAnyModel } from '../../../src/model/load.ts';
import { fromMat3 } from '../../../src/model/math/quat.ts';
import { vec3 } from '../../../src/model/math/vec3.ts';
import { compilePaths } from '../../../src/model/path/compiled.ts';
import { geometryAt } from '../../../src/model/path/geometry.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../../fixtures/opensim/geometry_models.json'), 'utf8')) as {
  models: { model: string; independent: string[]; poses: { coordinates: Record<string, number> }[] }[];
};

function check(name: string) {
  const fm = fixture.models.find((m) => m.model === `${name}.osim`)!;
  const load = () =>
    parseAnyModel(JSON.parse(readFileSync(here(`../../fixtures/opensim/models/${name}.json`), 'utf8')));
  // Two copies: the readable API and the compiled paths each keep their own wraps' memory.
  const readable = load();
  const model = load();
  const tree = kinematicTree(model);
  const bodies = tree.bodies.slice(1);
  const paths = compilePaths(model, bodies, tree.coordinates);
  // The physics step's update, on a third copy: the same lengths and wrenches.
  const leanModel = load();
  const lean = compilePaths(leanModel, bodies, tree.coordinates);
  const nm = model.muscles.length;
  const worst = { length: 0, arm: 0, wrench: 0, wrapped: 0, lean: 0 };
  const leanWrenches = new Float64Array(WRENCH_STRIDE * bodies.length);
  const tensions = new Float64Array(nm);
  const wrenches = new Float64Array(WRENCH_STRIDE * bodies.length);
  const generalized = new Float64Array(tree.coordinates.length);
  for (const pose of fm.poses) {
    const given = Object.fromEntries(fm.independent.map((c) => [c, pose.coordinates[c]!]));
    const q = coordinateVector(tree, given);
    const frames = solveTree(tree, q);
    const packed = new Float64Array(POSE_STRIDE * bodies.length);
    bodies.forEach((_, i) => {
      const f = frames.bodies[i + 1]!;
      const r = fromMat3(f.rotation);
      packed.set([f.translation.x, f.translation.y, f.translation.z, r.x, r.y, r.z, r.w], POSE_STRIDE * i);
    });
    paths.update(packed, q);
    lean.updateLengths(packed, q);
    const ref = geometryAt(readable, given);
    model.muscles.forEach((m, k) => {
      if (!m.wraps) return;
      worst.length = Math.max(worst.length, Math.abs(paths.lengths[k]! - ref.length(m.name)));
      if (paths.count[k]! > m.path.length) worst.wrapped++;
      tensions.fill(0);
      tensions[k] = 1;
      paths.accumulateWrenches(tensions, wrenches);
      lean.accumulateWrenches(tensions, leanWrenches);
      worst.lean = Math.max(worst.lean, Math.abs(lean.lengths[k]! - paths.lengths[k]!));
      leanWrenches.forEach((x, i) => {
        worst.lean = Math.max(worst.lean, Math.abs(x - wrenches[i]!));
      });
      paths.accumulateGeneralizedForces(tensions, generalized);
      const arms = ref.momentArms(m.name);
      for (const [c, expected] of Object.entries(arms)) {
        const coupling = couplingVector(tree, q, tree.coordinateIndex.get(c)!);
        let fromSlots = 0;
        let fromWrenches = 0;
        coupling.forEach((kc, ci) => {
          if (kc === 0) return;
          const motions = coordinateMotions(tree, frames, q, ci, true);
          let g = generalized[ci]!;
          let h = generalized[ci]!;
          for (let s = paths.first[k]!, end = s + paths.count[k]!; s < end; s++) {
            const b = paths.pointBody[s]!;
            if (b < 0) continue;
            const p = vec3(paths.points[3 * s]!, paths.points[3 * s + 1]!, paths.points[3 * s + 2]!);
            const v = pointRate(tree, motions, b + 1, p);
            g +=
              v.x * paths.directions[3 * s]! +
              v.y * paths.directions[3 * s + 1]! +
              v.z * paths.directions[3 * s + 2]!;
          }
          bodies.forEach((_, b) => {
            const o = frames.bodies[b + 1]!.translation;
            const v = pointRate(tree, motions, b + 1, o);
            // The body's angular velocity: the rate of a point one unit away along each axis, less the origin's.
            const wx = pointRate(tree, motions, b + 1, vec3(o.x, o.y + 1, o.z)).z - v.z;
            const wy = pointRate(tree, motions, b + 1, vec3(o.x, o.y, o.z + 1)).x - v.x;
            const wz = pointRate(tree, motions, b + 1, vec3(o.x + 1, o.y, o.z)).y - v.y;
            const w = WRENCH_STRIDE * b;
            h += wrenches[w]! * v.x + wrenches[w + 1]! * v.y + wrenches[w + 2]! * v.z;
            h += wrenches[w + 3]! * wx + wrenches[w + 4]! * wy + wrenches[w + 5]! * wz;
          });
          fromSlots += kc * g;
          fromWrenches += kc * h;
        });
        worst.arm = Math.max(worst.arm, Math.abs(fromSlots - expected));
        worst.wrench = Math.max(worst.wrench, Math.abs(fromWrenches - expected));
      }
    });
  }
  return worst;
}

describe('compiled paths of wrapping muscles', () => {
  for (const name of ['arm26', 'squatToStand_3dof9musc']) {
    it(`${name}: lengths, slot forces and wrenches equal the readable geometry's`, () => {
      const w = check(name);
      expect(w.wrapped).toBeGreaterThan(0);
      expect(w.length).toBeLessThan(1e-14);
      expect(w.arm).toBeLessThan(1e-13);
      expect(w.wrench).toBeLessThan(1e-13);
      expect(w.lean).toBe(0);
    });
  }
});
