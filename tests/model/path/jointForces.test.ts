// JointForces (src/model/path/jointForces.ts): the joints' motions equal kinematics/joint.ts's, bit for bit, on
// every joint type (the synthetic model's, Rajagopal's, arm26's); a wrapped muscle's wrenches give its moment arms
// as the readable geometry gives them (OpenSim's computeMomentArm, tests/opensim/geometryModels.test.ts) at the
// fixture's poses; generalized forces put on the joints as wrenches do that work again, the same doubles whether
// or not an addGeneralizedForces at the same inputs kept its joints' motions; and no object is allocated.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../../src/model/kinematics/forward.ts';
import { jointRates, jointSpeedRates } from '../../../src/model/kinematics/joint.ts';
import { POSE_STRIDE, WRENCH_STRIDE } from '../../../src/model/kinematics/layout.ts';
import { coordinateVector, couplingVector, kinematicTree } from '../../../src/model/kinematics/tree.ts';
import { parseAnyModel } from '../../../src/model/load.ts';
import { fromMat3 } from '../../../src/model/math/quat.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import { compilePaths } from '../../../src/model/path/compiled.ts';
import { geometryAt } from '../../../src/model/path/geometry.ts';
import { JointForces } from '../../../src/model/path/jointForces.ts';
import type { AnyModel } from '../../../src/model/schema.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../../fixtures/opensim/geometry_models.json'), 'utf8')) as {
  models: { model: string; independent: string[]; poses: { coordinates: Record<string, number> }[] }[];
};
/** A fixture model by name: the synthetic one (every joint type, couplers, wraps) from its .osim. */
const load = (name: string): AnyModel =>
  name === 'geometry_synthetic'
    ? parseOsim(readFileSync(here('../../fixtures/opensim/geometry_synthetic.osim'), 'utf8'), name)
    : parseAnyModel(JSON.parse(readFileSync(here(`../../fixtures/opensim/models/${name}.json`), 'utf8')));

/** The fixture's poses of a model: coordinates (with coupled ones set) and the bodies' poses (POSE_STRIDE). */
function poses(model: AnyModel, name: string) {
  const tree = kinematicTree(model);
  const fm = fixture.models.find((m) => m.model === `${name}.osim`)!;
  return fm.poses.map((pose) => {
    const given = Object.fromEntries(fm.independent.map((c) => [c, pose.coordinates[c]!]));
    const q = coordinateVector(tree, given);
    const frames = solveTree(tree, q);
    const packed = new Float64Array(POSE_STRIDE * (tree.bodies.length - 1));
    for (let i = 1; i < tree.bodies.length; i++) {
      const f = frames.bodies[i]!;
      const r = fromMat3(f.rotation);
      packed.set(
        [f.translation.x, f.translation.y, f.translation.z, r.x, r.y, r.z, r.w],
        POSE_STRIDE * (i - 1),
      );
    }
    return { given, q, packed };
  });
}

const MODELS = [
  'geometry_synthetic',
  'arm26',
  'gait2354_simbody',
  'squatToStand_3dof9musc',
  'Rajagopal_2015',
  'subject_walk_scaled',
];

describe('JointForces', () => {
  it("gives every joint's motions as jointRates and jointSpeedRates do, bit for bit", () => {
    let compared = 0;
    for (const name of MODELS) {
      const model = load(name);
      const tree = kinematicTree(model);
      const jf = new JointForces(tree, new Uint8Array(tree.coordinates.length));
      const jac = new Float64Array(36);
      for (const { q } of poses(model, name)) {
        tree.joints.forEach((j, k) => {
          const cs = jf.jointCoordinates(k);
          const n = cs.length;
          for (const perSpeed of [false, true]) {
            jf.motions(k, q, jac, perSpeed);
            cs.forEach((c, col) => {
              const { angular, linear } = (perSpeed ? jointSpeedRates : jointRates)(j, q, c);
              const expected = [angular.x, angular.y, angular.z, linear.x, linear.y, linear.z];
              for (let r = 0; r < 6; r++) expect(jac[r * n + col], `${j.name} ${c} ${r}`).toBe(expected[r]);
              compared++;
            });
          }
        });
      }
    }
    expect(compared).toBeGreaterThan(1000);
  });

  for (const name of ['geometry_synthetic', 'arm26', 'squatToStand_3dof9musc', 'subject_walk_scaled']) {
    it(`${name}: a wrapped muscle's wrenches do the work of its moment arms (the readable geometry's)`, () => {
      const model = load(name);
      const readable = load(name);
      const tree = kinematicTree(model);
      const nb = tree.bodies.length - 1;
      const paths = compilePaths(model, tree.bodies.slice(1), tree.coordinates);
      const jf = new JointForces(tree, new Uint8Array(tree.coordinates.length));
      const tensions = new Float64Array(model.muscles.length);
      const wrenches = new Float64Array(WRENCH_STRIDE * nb);
      const generalized = new Float64Array(tree.coordinates.length);
      let worst = 0;
      let wrapped = 0;
      for (const { given, q, packed } of poses(model, name)) {
        paths.update(packed, q);
        const ref = geometryAt(readable, given);
        model.muscles.forEach((m, k) => {
          if (!m.wraps) return;
          if (paths.count[k]! > m.path.length) wrapped++;
          tensions.fill(0);
          tensions[k] = 1;
          paths.accumulateWrenches(tensions, wrenches);
          paths.accumulateGeneralizedForces(tensions, generalized);
          jf.addGeneralizedForces(packed, q, wrenches, generalized);
          for (const [c, expected] of Object.entries(ref.momentArms(m.name))) {
            let arm = 0;
            couplingVector(tree, q, tree.coordinateIndex.get(c)!).forEach((kc, ci) => {
              if (kc !== 0) arm += kc * generalized[ci]!;
            });
            worst = Math.max(worst, Math.abs(arm - expected));
          }
        });
      }
      expect(wrapped).toBeGreaterThan(0);
      expect(worst).toBeLessThan(WORST_ARM[name]!);
    });
  }

  it('puts generalized forces on the joints as wrenches that do that work, held coordinates left out', () => {
    for (const name of MODELS) {
      const model = load(name);
      const tree = kinematicTree(model);
      const nc = tree.coordinates.length;
      // Every third coordinate held.
      const held = Uint8Array.from(tree.coordinates, (_, c) => (c % 3 === 2 ? 1 : 0));
      const jf = new JointForces(tree, held);
      const nb = tree.bodies.length - 1;
      const wrenches = new Float64Array(WRENCH_STRIDE * nb);
      const byRate = new Float64Array(nc);
      const bySpeed = new Float64Array(nc);
      const back = new Float64Array(nc);
      let seed = 7;
      const random = () => {
        seed = (seed * 16807) % 2147483647;
        return seed / 2147483647 - 0.5;
      };
      for (const { q, packed } of poses(model, name)) {
        const tau = Float64Array.from({ length: nc }, () => 100 * random());
        bySpeed.set(tau);
        wrenches.fill(0);
        jf.applyGeneralizedForces(packed, q, byRate, bySpeed, wrenches);
        expect(bySpeed.every((x) => x === 0)).toBe(true);
        back.fill(0);
        jf.addGeneralizedForces(packed, q, wrenches, back);
        for (let c = 0; c < nc; c++) {
          const expected = held[c] || !tree.joints.some((j) => j.coordinates.includes(c)) ? 0 : tau[c]!;
          expect(Math.abs(back[c]! - expected), `${name} ${tree.coordinates[c]}`).toBeLessThan(1e-11);
        }
      }
    }
  });

  it('puts the same wrenches after addGeneralizedForces at the same inputs (what it kept) as without, bit for bit', () => {
    for (const name of ['geometry_synthetic', 'subject_walk_scaled']) {
      const model = load(name);
      const tree = kinematicTree(model);
      const nc = tree.coordinates.length;
      const nb = tree.bodies.length - 1;
      const wrenches = new Float64Array(WRENCH_STRIDE * nb).map((_, i) => ((i * 7) % 11) - 5);
      for (const { q, packed } of poses(model, name)) {
        const bySpeed = new Float64Array(nc);
        new JointForces(tree, new Uint8Array(nc)).addGeneralizedForces(packed, q, wrenches, bySpeed);
        // apply after an add at `at` (or none), at the fixture's pose
        const apply = (at: Float64Array | null) => {
          const jf = new JointForces(tree, new Uint8Array(nc));
          if (at !== null) jf.addGeneralizedForces(at, q, wrenches, new Float64Array(nc));
          const out = new Float64Array(WRENCH_STRIDE * nb);
          jf.applyGeneralizedForces(
            packed,
            q,
            new Float64Array(nc).map((_, c) => (c % 3) - 1),
            bySpeed.slice(),
            out,
          );
          return Array.from(out);
        };
        const fresh = apply(null);
        expect(fresh.some((x) => x !== 0)).toBe(true);
        expect(apply(packed)).toEqual(fresh);
        // what was kept for other poses is not taken
        expect(apply(packed.map((x, i) => (i % POSE_STRIDE < 3 ? x + 0.01 : x)))).toEqual(fresh);
      }
    }
  });

  // What it allocates are the doubles V8 boxes where a call returns one (libm's cos and sin, the axis functions):
  // measured 2.8 kB a round in Node, 5.5 kB under vitest.
  it('allocates no objects: under 8 kB a round of both methods over 22 joints', () => {
    const model = load('subject_walk_scaled');
    const tree = kinematicTree(model);
    const nc = tree.coordinates.length;
    const jf = new JointForces(tree, new Uint8Array(nc));
    const wrenches = new Float64Array(WRENCH_STRIDE * (tree.bodies.length - 1)).map((_, i) => (i % 7) - 3);
    const out = new Float64Array(WRENCH_STRIDE * (tree.bodies.length - 1));
    const byRate = new Float64Array(nc);
    const bySpeed = new Float64Array(nc);
    const { q, packed } = poses(model, 'subject_walk_scaled')[3]!;
    const round = () => {
      jf.addGeneralizedForces(packed, q, wrenches, bySpeed);
      byRate[0] = 1;
      jf.applyGeneralizedForces(packed, q, byRate, bySpeed, out);
    };
    for (let i = 0; i < 5000; i++) round(); // optimized before measuring
    // Heap growth over a burst of rounds in which no collection ran (one that shrank the heap is taken again).
    let bytes = Number.NaN;
    for (let attempt = 0; attempt < 20 && !(bytes >= 0); attempt++) {
      const h0 = process.memoryUsage().heapUsed;
      for (let i = 0; i < 1000; i++) round();
      bytes = (process.memoryUsage().heapUsed - h0) / 1000;
    }
    expect(bytes).toBeGreaterThanOrEqual(0);
    expect(bytes).toBeLessThan(8192);
  });
});

/** The worst |moment arm - the readable geometry's| reached (m), with a little room. */
const WORST_ARM: Readonly<Record<string, number>> = {
  geometry_synthetic: 1e-13,
  arm26: 1e-13,
  squatToStand_3dof9musc: 1e-13,
  subject_walk_scaled: 1e-13,
};
