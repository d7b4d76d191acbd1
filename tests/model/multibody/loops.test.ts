// Body constraints on the tree and the assembly OpenSim runs before a simulation (Model::assemble), against
// OpenSim 4.6's assembled coordinates (tests/fixtures/opensim/loops.json, scripts/reference/loops.py).
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { solveTree } from '../../../src/model/kinematics/forward.ts';
import { type KinematicTree, kinematicTree } from '../../../src/model/kinematics/tree.ts';
import { describeMultibody } from '../../../src/model/multibody/description.ts';
import {
  assemble,
  type CompiledLoop,
  compileLoops,
  constrainedCouplingVector,
  loopErrors,
  loopRows,
} from '../../../src/model/multibody/loops.ts';
import { parseOsim } from '../../../src/model/osim/parse.ts';
import type { AnyModel } from '../../../src/model/schema.ts';
import { customAxes, syntheticModel } from '../../helpers/syntheticModel.ts';

const here = (p: string) => fileURLToPath(new URL(p, import.meta.url));
const fixture = JSON.parse(readFileSync(here('../../fixtures/opensim/loops.json'), 'utf8')) as {
  four_bar: { assembled: Record<string, number> };
  distribution: Record<string, Record<string, number>>;
};
const read = (name: string) =>
  parseOsim(readFileSync(here(`../../fixtures/opensim/loops/${name}`), 'utf8'), name);

function assembled(model: AnyModel) {
  const tree = kinematicTree(model);
  const loops = compileLoops(tree, model.bodyConstraints ?? []);
  const q = Float64Array.from(tree.defaults);
  const result = assemble(
    tree,
    loops,
    q,
    Uint8Array.from(model.coordinates, (c) => (c.locked ? 0 : 1)),
    Float64Array.from(model.coordinates, (c) => (c.freeToSatisfyConstraints ? 0 : 1)),
  );
  const e = new Float64Array(loopRows(loops));
  loopErrors(solveTree(tree, q).bodies, loops, e);
  const objective = (x: ArrayLike<number>) =>
    model.coordinates.reduce(
      (s, c, i) => s + (c.freeToSatisfyConstraints ? 0 : (x[i]! - tree.defaults[i]!) ** 2),
      0,
    );
  return { tree, loops, q, result, violation: Math.max(...e.map(Math.abs)), objective };
}

/** A 1 kg block on a FreeJoint from the ground (six coordinates at 0), for loops of the ground and the block. */
function freeBlock(bodyConstraints: AnyModel['bodyConstraints']): AnyModel {
  const names = ['rx', 'ry', 'rz', 'tx', 'ty', 'tz'];
  return {
    ...syntheticModel({
      bodies: [{ name: 'block', mass: 1, massCenter: [0, 0, 0], inertia: [0.01, 0.01, 0.01, 0, 0, 0] }],
      joints: [
        {
          name: 'free',
          type: 'CustomJoint',
          parent: 'ground',
          child: 'block',
          parentFrame: { translation: [0, 0.05, 0], orientation: [0, 0, 0] },
          childFrame: { translation: [0, 0, 0], orientation: [0, 0, 0] },
          spatialTransform: customAxes(
            names.map((n) => ({ coordinate: n, function: { type: 'linear', coefficients: [1, 0] } })),
          ),
        },
      ],
      coordinates: names.map((name, i) => ({
        name,
        joint: 'free',
        motionType: i < 3 ? ('rotational' as const) : ('translational' as const),
        defaultValue: 0,
        range: [-10, 10] as [number, number],
        clamped: false,
        locked: false,
      })),
    }),
    bodyConstraints,
  };
}

function worstAgainst(tree: ReturnType<typeof kinematicTree>, q: Float64Array, want: Record<string, number>) {
  return Math.max(...tree.coordinates.map((c, i) => Math.abs(q[i]! - want[c]!)));
}

describe('a distance between coincident points', () => {
  it("assembles along body 1's z axis, as Simbody's Rod takes it where the points meet", () => {
    // opensim-core's tug of war of 3.0: the block's origin on the ground point at its defaults, 0.2 m wanted.
    const model = freeBlock([
      {
        kind: 'distance',
        name: 'rod',
        body1: 'ground',
        point1: [0, 0.05, 0],
        body2: 'block',
        point2: [0, 0, 0],
        distance: 0.2,
      },
    ]);
    const { tree, q, violation } = assembled(model);
    // OpenSim 4.6 assembles it at tz 0.2, the rest 0 (measured on that file).
    expect(violation).toBeLessThan(1e-12);
    const at = (n: string) => q[tree.coordinateIndex.get(n)!]!;
    expect(at('tz')).toBeCloseTo(0.2, 12);
    for (const n of ['rx', 'ry', 'rz', 'tx', 'ty']) expect(Math.abs(at(n))).toBeLessThan(1e-12);
  });
});

describe('loopErrors', () => {
  it('is zero where the frames agree and the rotation vector where a weld turns', () => {
    const model = read('four_bar.osim');
    const tree = kinematicTree(model);
    const poses = solveTree(tree, tree.defaults).bodies;
    const rocker = tree.bodyIndex.get('rocker')!;
    const tip = { x: 0.3, y: 0, z: 0 };
    const tipInGround = {
      x: poses[rocker]!.translation.x + poses[rocker]!.rotation[0] * tip.x,
      y: poses[rocker]!.translation.y + poses[rocker]!.rotation[3] * tip.x,
      z: poses[rocker]!.translation.z + poses[rocker]!.rotation[6] * tip.x,
    };
    const e = new Float64Array(6);
    const identity = {
      translation: [0, 0, 0] as [number, number, number],
      orientation: [0, 0, 0] as [number, number, number],
    };
    const weld = compileLoops(tree, [
      {
        kind: 'weld',
        name: 'w',
        body1: 'ground',
        frame1: { ...identity, orientation: [0, 0, 0.3] },
        body2: 'ground',
        frame2: identity,
      },
    ]);
    loopErrors(poses, weld, e);
    expect([...e].map((x) => Number(x.toFixed(15)))).toEqual([
      0,
      0,
      0,
      0,
      0,
      Number((-Math.sin(0.3)).toFixed(15)),
    ]);
    loopErrors(poses, compileLoops(tree, model.bodyConstraints!), e);
    expect(e[0]).toBeCloseTo(0.35 - tipInGround.x, 15);
    expect(e[1]).toBeCloseTo(-tipInGround.y, 15);
  });
});

describe('assemble against OpenSim 4.6', () => {
  it('closes the four-bar where OpenSim does (its z row redundant)', () => {
    const { tree, q, result, violation } = assembled(read('four_bar.osim'));
    expect(result.relaxed).toBe(false);
    expect(violation).toBeLessThan(1e-12);
    // Measured: 5.0e-7 rad from OpenSim's (its optimizer stops there; the constraint holds to 5.6e-10 in it).
    expect(worstAgainst(tree, q, fixture.four_bar.assembled)).toBeLessThan(1e-6);
  });

  it("puts PushUpToesOnGround's hands and toes on their ground points, the pelvis free to satisfy them", () => {
    const name = 'PushUpToesOnGroundExactConstraints.osim';
    const model = read(name);
    expect(model.coordinates.filter((c) => c.freeToSatisfyConstraints).map((c) => c.name)).toEqual([
      'pelvis_tx',
      'pelvis_ty',
    ]);
    const { tree, q, result, violation, objective } = assembled(model);
    const want = fixture.distribution[name]!;
    expect(result.relaxed).toBe(false);
    expect(violation).toBeLessThan(1e-12);
    // Measured: within 4.8e-5 rad of OpenSim's (pro_sup_l); both hold the constraints (OpenSim's to 5.0e-12 m),
    // and this one changes the goals less (sum of squares 7.6457e-6 against OpenSim's 7.6557e-6).
    expect(worstAgainst(tree, q, want)).toBeLessThan(5e-5);
    expect(objective(q)).toBeLessThan(objective(Float64Array.from(tree.coordinates, (c) => want[c]!)));
  });

  it('refuses a loop out of reach, naming it, once relaxed as OpenSim relaxes it', () => {
    const model = read('four_bar.osim');
    const far: AnyModel = {
      ...model,
      bodyConstraints: model.bodyConstraints!.map((c) =>
        c.kind === 'point' ? { ...c, point2: [1.5, 0, 0] as [number, number, number] } : c,
      ),
    };
    expect(() => assembled(far)).toThrow(
      "cannot assemble the model: PointConstraint 'close' stays 1.04e+0 apart",
    );
  });
});

describe('describeMultibody with body constraints', () => {
  it('starts assembled and makes one engine joint per constraint', () => {
    const d = describeMultibody(read('four_bar.osim'));
    expect(d.loops).toEqual([
      expect.objectContaining({ name: 'close', kind: 'spherical', body1: 2, body2: -1 }),
    ]);
    expect(worstAgainst(d.tree, d.initial, fixture.four_bar.assembled)).toBeLessThan(1e-6);
  });

  it("refuses a constraint on a coupler's follower, and one between bodies that do not move", () => {
    expect(() => describeMultibody(read('CoupledCoordinatesMPPsMomentArmTest.osim'))).toThrow(
      "WeldConstraint 'weldconstraint': body tibia_2 follows a CoordinateCouplerConstraint (a kinematic body)",
    );
    const model = read('four_bar.osim');
    const held = {
      ...model,
      bodyConstraints: model.bodyConstraints!.map((c) => ({
        ...c,
        body1: 'ground',
        point1: [0.35, 0, 0] as [number, number, number],
      })),
    };
    expect(() => describeMultibody(held)).toThrow("PointConstraint 'close': neither of its bodies moves");
  });
});

/** The loops' error rows' rates along the speeds u at q: (e(q + h u) - e(q)) / h. */
function errorRates(
  tree: KinematicTree,
  loops: readonly CompiledLoop[],
  q: Float64Array,
  u: ArrayLike<number>,
  h: number,
): number[] {
  const rows = loopRows(loops);
  const e0 = new Float64Array(rows);
  const e1 = new Float64Array(rows);
  loopErrors(solveTree(tree, q).bodies, loops, e0);
  loopErrors(
    solveTree(
      tree,
      q.map((x, i) => x + h * u[i]!),
    ).bodies,
    loops,
    e1,
  );
  return Array.from(e1, (e, i) => (e - e0[i]!) / h);
}

describe('constrainedCouplingVector', () => {
  it('keeps the loop shut at unit speed, chooses the least speeds, and gives null for a coordinate it holds still', () => {
    const model = read('four_bar.osim');
    const { tree, loops, q } = assembled(model);
    const none = new Uint8Array(q.length);
    const u = constrainedCouplingVector(tree, loops, none, q, 0)!;
    expect(u[0]).toBe(1);
    // The loop's closing point does not move: the relative velocity along the speeds is zero.
    for (const rate of errorRates(tree, loops, q, u, 1e-6)) expect(Math.abs(rate)).toBeLessThan(1e-6);
    // One degree of freedom: the same direction from any coordinate, scaled to its own unit speed.
    const v = constrainedCouplingVector(tree, loops, none, q, 1)!;
    for (let i = 0; i < 3; i++) expect(v[i]! * u[1]!).toBeCloseTo(u[i]!, 12);
    // Locking the crank holds the linkage still.
    const locked = Uint8Array.from([1, 0, 0]);
    expect(constrainedCouplingVector(tree, loops, locked, q, 1)).toBeNull();
  });
});

describe('a point on a line', () => {
  it('assembles onto the line, and its unit speeds keep it there, the line on the ground or on the moving body', () => {
    const model = read('bead_on_line.osim');
    const line = model.bodyConstraints![0]!;
    if (line.kind !== 'pointOnLine') throw new Error('expected a point on a line');
    // The same bodies the other way round: a ground point on a line fixed in the bead, which turns with it.
    const onBead = {
      ...line,
      name: 'on_bead',
      body1: line.body2,
      body2: line.body1,
      direction: [0.2, 1, -0.7],
    };
    // Poses with the point on the line and the bead unturned (where the FreeJoint's angular speeds are its
    // coordinates' rates, so q + h u moves along the speeds): the bead's origin at point_on_line minus
    // point_on_follower, or at the ground point minus the bead's line point.
    const poses = [
      [0, 0, 0, 0.05 - 0.1, 0.1 - 0.05, 0 + 0.04],
      [0, 0, 0, 0.1 - 0.05, 0.05 - 0.1, -0.04 - 0],
    ];
    [[line], [onBead]].forEach((constraints, which) => {
      const m: AnyModel = { ...model, bodyConstraints: constraints as AnyModel['bodyConstraints'] };
      const { tree, loops, result, violation } = assembled(m);
      expect(result.relaxed).toBe(false);
      expect(violation).toBeLessThan(1e-9);
      const q = Float64Array.from(poses[which]!);
      const none = new Uint8Array(q.length);
      const e0 = new Float64Array(2);
      loopErrors(solveTree(tree, q).bodies, loops, e0);
      expect(Math.max(...e0.map(Math.abs))).toBeLessThan(1e-15);
      for (let c = 0; c < q.length; c++) {
        const u = constrainedCouplingVector(tree, loops, none, q, c)!;
        expect(u[c]).toBe(1);
        // Measured: at most 1.04e-6 of a unit speed, the finite difference's own (1.04e-5 at h = 1e-6).
        const rates = errorRates(tree, loops, q, u, 1e-7);
        expect(rates.length).toBe(2);
        for (const rate of rates) expect(Math.abs(rate)).toBeLessThan(2e-6);
      }
    });
  });
});
